// Plant + PXI devices + vehicle_io links in lockstep, no controllers: a scripted steering and
// valve sequence for 10 s of simulated time (docs/pxi.md, the per-tick call sequence).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "contracts/dbc/dbc_parser.hpp"
#include "components/vehicle_io/can_actuator_link.hpp"
#include "components/vehicle_io/can_sensor_link.hpp"
#include "components/vehicle_io/gps_link.hpp"
#include "hil/pxi/pxi_hil.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::hil::pxi {
namespace {

constexpr std::int64_t kTick_ns = 10'000'000;
constexpr int kTicks = 1000;           // 10 s
constexpr int kCommandsStopTick = 800;  // the controller falls silent at 8 s

std::string source_dir() {
  const char* dir = std::getenv("HITCH_SOURCE_DIR");
  return dir != nullptr ? dir : ".";
}

std::uint64_t fnv1a_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  std::uint64_t h = 1469598103934665603ull;
  char buffer[4096];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) h = (h ^ static_cast<unsigned char>(buffer[i])) * 1099511628211ull;
  }
  return h;
}

vehicle_io::ActuatorCommands scripted(int tick) {
  const double t = static_cast<double>(tick) * 0.01;
  vehicle_io::ActuatorCommands c;
  c.valve_percent = 40.0;  // 1 m/s at the default drive
  c.tractor_steer_rad = 0.25 * std::sin(0.6 * t);
  c.trailer_steer_rad = t > 3.0 ? 0.15 : 0.0;
  return c;
}

struct RunResult {
  std::uint64_t nmea_tractor_hash = 0, nmea_trailer_hash = 0, can_hash = 0;
  std::uint64_t tractor_fixes = 0, trailer_fixes = 0;
  double max_fix_error_m = 0.0, rms_fix_error_m = 0.0;
  double max_delta_t_error_rad = 0.0, max_delta_i_error_rad = 0.0, max_beta_error_rad = 0.0;
  double max_speed_error_mps = 0.0;
  int invalid_measurements = 0;
  std::uint64_t gps_shortfalls = 0, gps_extra_polls = 0, can_rejected = 0, command_rejected = 0;
  std::int64_t last_command_ns = -1, hold_since_ns = -1, valve_hold_since_ns = -1;
  bool braking_at_end = false;
  double speed_at_end = -1.0, delta_t_at_hold = 0.0, delta_t_at_end = 0.0;
  std::size_t allocations_in_ticks = 0;
  std::uint64_t can_frames_logged = 0;
};

class Rig {
 public:
  Rig(std::uint64_t seed, const std::string& out_dir) {
    std::string error;
    EXPECT_TRUE(can_bus::load_dbc_file(source_dir() + "/schemas/hitch.dbc", database_, error)) << error;
    plant_config_ = rich_plant_config_from(PlantSpec{}, seed);
    plant_ = std::make_unique<TractorTrailerPlant>(plant_config_, 0.0, 0.0, 0.0);
    hil_ = PxiHil::create(database_, pxi_config_from(plant_config_, PxiTransport::kLockstep, out_dir), error);
    EXPECT_NE(hil_, nullptr) << error;
    vehicle_io::GpsLinkConfig gps;
    gps.tractor.device_path = hil_->serial_path(GpsAntenna::kTractor);
    gps.trailer.device_path = hil_->serial_path(GpsAntenna::kTrailer);
    gps.datum = pxi_config_from(plant_config_, PxiTransport::kLockstep, "").tractor_gps.datum;
    EXPECT_EQ(gps_.configure(gps), "");
    EXPECT_EQ(sensors_.configure(database_, hil_->vehicle_transport()), "");
    EXPECT_EQ(actuators_.configure(database_, hil_->vehicle_transport()), "");
    truth_.reserve(kTicks + 1);
  }

  // One tick in the documented order; `record` off for the allocation-counted ticks' checks.
  void tick(int k, RunResult& r) {
    const std::int64_t now = k * kTick_ns;
    truth_.push_back({plant_->tractor_antenna(), plant_->trailer_antenna()});
    hil_->sense(now, *plant_);
    gps_.poll_lockstep(now, hil_->gps_lines_written(GpsAntenna::kTractor), hil_->gps_lines_written(GpsAntenna::kTrailer));
    sensors_.poll(now);
    if (k < kCommandsStopTick) {
      const auto sent_before = actuators_.tractor().counts().sent;
      actuators_.step(now, scripted(k), vehicle_io::ControllerNodeState::kOperational);
      if (actuators_.tractor().counts().sent != sent_before) r.last_command_ns = now;
    }
    const PlantInputs inputs = hil_->actuate(now, *plant_);
    observe(k, now, r);
    plant_->advance(inputs, 0.01);
  }

  void observe(int k, std::int64_t now, RunResult& r) {
    using vehicle_io::Antenna;
    using vehicle_io::MeasuredSignal;
    // Fixes: measured at the epoch latency ago (30 ms = 3 ticks), compared with the truth then.
    const int epoch_tick = k - 3;
    for (auto [antenna, count] : {std::pair{Antenna::kTractor, &r.tractor_fixes}, std::pair{Antenna::kTrailer, &r.trailer_fixes}}) {
      const auto& fix = gps_.fix(antenna);
      if (fix.fixes == *count) continue;
      *count = fix.fixes;
      EXPECT_EQ(fix.received_at_ns, now);
      if (epoch_tick < 0) continue;
      const auto& truth = antenna == Antenna::kTractor ? truth_[static_cast<std::size_t>(epoch_tick)].tractor
                                                       : truth_[static_cast<std::size_t>(epoch_tick)].trailer;
      const double e = std::hypot(fix.east_m - truth.x_m, fix.north_m - truth.y_m);
      r.max_fix_error_m = std::max(r.max_fix_error_m, e);
      sum_sq_ += e * e;
      ++fix_samples_;
      r.rms_fix_error_m = std::sqrt(sum_sq_ / static_cast<double>(fix_samples_));
    }
    if (k < 100 || k >= kCommandsStopTick) return;  // after the first second, while commanded
    const auto& s = plant_->state();
    const auto dt = sensors_.measurement(MeasuredSignal::kTractorSteering, now);
    const auto di = sensors_.measurement(MeasuredSignal::kTrailerSteering, now);
    const auto beta = sensors_.measurement(MeasuredSignal::kHitchAngle, now);
    const auto v = sensors_.measurement(MeasuredSignal::kSpeed, now);
    if (!dt.valid || !di.valid || !beta.valid || !v.valid) ++r.invalid_measurements;
    // Frames are 20 ms apart: compare with the truth within what changes in 20 ms.
    r.max_delta_t_error_rad = std::max(r.max_delta_t_error_rad, std::abs(dt.value - s.delta_t_rad));
    r.max_delta_i_error_rad = std::max(r.max_delta_i_error_rad, std::abs(di.value - s.delta_i_rad));
    r.max_beta_error_rad = std::max(r.max_beta_error_rad, std::abs(beta.value - s.beta_rad));
    if (k > 300) r.max_speed_error_mps = std::max(r.max_speed_error_mps, std::abs(v.value - s.wheel_speed_mps));
  }

  RunResult run(bool count_allocations) {
    RunResult r;
    for (int k = 0; k < kTicks; ++k) {
      if (count_allocations && k >= 500 && k < 600) {
        testing::AllocationCounter counter;
        tick(k, r);
        r.allocations_in_ticks += counter.allocations();
      } else {
        tick(k, r);
      }
      if (k == kCommandsStopTick + 25) r.delta_t_at_hold = plant_->state().delta_t_rad;
    }
    auto& nodes = hil_->actuator_nodes();
    r.hold_since_ns = nodes.counts(ActuatorNode::kTractorSteer).hold_since_ns;
    r.valve_hold_since_ns = nodes.counts(ActuatorNode::kSpeedValve).hold_since_ns;
    r.command_rejected = nodes.counts(ActuatorNode::kTractorSteer).commands_rejected +
                         nodes.counts(ActuatorNode::kSpeedValve).commands_rejected;
    r.braking_at_end = plant_->state().braking;
    r.speed_at_end = plant_->state().wheel_speed_mps;
    r.delta_t_at_end = plant_->state().delta_t_rad;
    r.gps_shortfalls = gps_.lockstep_counts().shortfalls;
    r.gps_extra_polls = gps_.lockstep_counts().extra_polls;
    r.can_rejected = sensors_.counts().rejected_frames;
    r.can_frames_logged = hil_->can_frames_logged();
    std::string error;
    EXPECT_TRUE(hil_->close(error)) << error;
    return r;
  }

 private:
  struct Truth {
    PlantPoint tractor, trailer;
  };
  can_bus::CanDatabase database_;
  RichPlantConfig plant_config_;
  std::unique_ptr<TractorTrailerPlant> plant_;
  std::unique_ptr<PxiHil> hil_;
  vehicle_io::GpsLink gps_;
  vehicle_io::CanSensorLink sensors_;
  vehicle_io::CanActuatorLink actuators_;
  std::vector<Truth> truth_;
  double sum_sq_ = 0.0;
  std::size_t fix_samples_ = 0;
};

std::string out_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("hitch_pxi_test_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

RunResult run_to(const std::string& name, std::uint64_t seed, bool count_allocations = false) {
  const std::string dir = out_dir(name);
  Rig rig(seed, dir);
  RunResult r = rig.run(count_allocations);
  r.nmea_tractor_hash = fnv1a_file(dir + "/gps_tractor.nmea");
  r.nmea_trailer_hash = fnv1a_file(dir + "/gps_trailer.nmea");
  r.can_hash = fnv1a_file(dir + "/can.log");
  return r;
}

TEST(PxiLockstepTest, LinksDeliverFixesMatchingThePlantWithinRtkNoise) {
  const RunResult r = run_to("fixes", 1);
  // 20 Hz for 10 s, the first after 30 ms of latency: 200 epochs, all delivered but the last
  // (measured at 9.95 s, due at 9.98 s: delivered) -> 200 per antenna.
  EXPECT_EQ(r.tractor_fixes, 200u);
  EXPECT_EQ(r.trailer_fixes, 200u);
  EXPECT_EQ(r.gps_shortfalls, 0u);
  // sigma 2 cm per axis: the horizontal error's RMS is sigma * sqrt(2) = 2.8 cm.
  EXPECT_NEAR(r.rms_fix_error_m, 0.02 * std::sqrt(2.0), 0.005);
  EXPECT_LT(r.max_fix_error_m, 0.12);
}

TEST(PxiLockstepTest, LinksDeliverSensorValuesMatchingThePlant) {
  const RunResult r = run_to("sensors", 1);
  EXPECT_EQ(r.invalid_measurements, 0);
  EXPECT_EQ(r.can_rejected, 0u);
  EXPECT_EQ(r.command_rejected, 0u);
  // Half a degree of quantisation, 3 sigma of noise, and 20 ms of motion at most.
  const double angle_bound = 0.5 * kDegToRad + 3.0 * 0.005 + 0.02 * 0.3;
  EXPECT_LT(r.max_delta_t_error_rad, angle_bound);
  EXPECT_LT(r.max_delta_i_error_rad, angle_bound);
  EXPECT_LT(r.max_beta_error_rad, angle_bound);
  // Ticks over 100 ms: one tick (2.8 mm) in 0.1 s is 0.028 m/s, plus the window's lag.
  EXPECT_LT(r.max_speed_error_mps, 0.05);
}

TEST(PxiLockstepTest, StoppingCommandsMakesTheNodesHoldAndBrakeWithin200ms) {
  const RunResult r = run_to("hold", 1);
  ASSERT_GE(r.last_command_ns, 0);
  ASSERT_GE(r.hold_since_ns, 0);
  EXPECT_LE(r.hold_since_ns - r.last_command_ns, 200'000'000);
  EXPECT_GE(r.hold_since_ns - r.last_command_ns, 190'000'000);  // not before the timeout
  EXPECT_EQ(r.valve_hold_since_ns, r.hold_since_ns);
  EXPECT_TRUE(r.braking_at_end);
  EXPECT_EQ(r.speed_at_end, 0.0);  // 1 m/s at 1.5 m/s^2 stops in 0.67 s of the 1.8 s left
  EXPECT_NEAR(r.delta_t_at_end, r.delta_t_at_hold, 0.01);  // the steering holds its angle
}

TEST(PxiLockstepTest, TwoRunsWithTheSameSeedGiveIdenticalBytes) {
  const RunResult a = run_to("same_a", 7);
  const RunResult b = run_to("same_b", 7);
  EXPECT_EQ(a.nmea_tractor_hash, b.nmea_tractor_hash);
  EXPECT_EQ(a.nmea_trailer_hash, b.nmea_trailer_hash);
  EXPECT_EQ(a.can_hash, b.can_hash);
  EXPECT_EQ(a.rms_fix_error_m, b.rms_fix_error_m);  // and the vehicle side read the same
  EXPECT_EQ(a.max_beta_error_rad, b.max_beta_error_rad);
  const RunResult c = run_to("other_seed", 8);
  EXPECT_NE(a.nmea_tractor_hash, c.nmea_tractor_hash);
  EXPECT_NE(a.can_hash, c.can_hash);
}

TEST(PxiLockstepTest, PerTickCallsDoNotAllocate) {
  const RunResult r = run_to("alloc", 1, true);
  EXPECT_EQ(r.allocations_in_ticks, 0u);
  EXPECT_GT(r.can_frames_logged, 3000u);
}

}  // namespace
}  // namespace hitch::hil::pxi
