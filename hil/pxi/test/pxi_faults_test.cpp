#include "hil/pxi/pxi_faults.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "contracts/dbc/dbc_parser.hpp"
#include "components/vehicle_io/can_actuator_link.hpp"
#include "components/vehicle_io/can_sensor_link.hpp"
#include "components/vehicle_io/gps_link.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::hil::pxi {
namespace {

using vehicle_io::Antenna;
using vehicle_io::MeasuredSignal;

class PxiFaultsTest : public ::testing::Test {
 protected:
  void start(std::vector<FaultSpec> faults) {
    const char* dir = std::getenv("HITCH_SOURCE_DIR");
    std::string error;
    ASSERT_TRUE(can_bus::load_dbc_file(std::string(dir ? dir : ".") + "/schemas/hitch.dbc", db_, error)) << error;
    plant_config_ = rich_plant_config_from(PlantSpec{}, 5);
    plant_ = std::make_unique<TractorTrailerPlant>(plant_config_, 0.0, 0.0, 0.3);
    hil_ = PxiHil::create(db_, pxi_config_from(plant_config_, PxiTransport::kLockstep, ""), error);
    ASSERT_NE(hil_, nullptr) << error;
    vehicle_io::GpsLinkConfig g;
    g.tractor.device_path = hil_->serial_path(GpsAntenna::kTractor);
    g.trailer.device_path = hil_->serial_path(GpsAntenna::kTrailer);
    g.datum = pxi_config_from(plant_config_, PxiTransport::kLockstep, "").tractor_gps.datum;
    ASSERT_EQ(gps_.configure(g), "");
    ASSERT_EQ(sensors_.configure(db_, hil_->vehicle_transport()), "");
    ASSERT_EQ(commands_.configure(db_, hil_->vehicle_transport()), "");
    ASSERT_EQ(faults_.configure(faults, db_), "");
  }

  void run_until(double t_end_s) {
    for (; static_cast<double>(k_) * 0.01 < t_end_s - 1e-9; ++k_) {
      now_ = k_ * 10'000'000LL;
      faults_.apply(static_cast<double>(k_) * 0.01, now_, *hil_, *plant_);
      hil_->sense(now_, *plant_);
      gps_.poll_lockstep(now_, hil_->gps_lines_written(GpsAntenna::kTractor), hil_->gps_lines_written(GpsAntenna::kTrailer));
      sensors_.poll(now_);
      commands_.step(now_, vehicle_io::ActuatorCommands{0.0, 0.0, 40.0, true}, vehicle_io::ControllerNodeState::kOperational);
      plant_->advance(hil_->actuate(now_, *plant_), 0.01);
    }
  }

  static FaultSpec fault(FaultKind kind, double at_s, double duration_s) {
    FaultSpec f;
    f.kind = kind;
    f.at_s = at_s;
    f.duration_s = duration_s;
    return f;
  }

  can_bus::CanDatabase db_;
  RichPlantConfig plant_config_;
  std::unique_ptr<TractorTrailerPlant> plant_;
  std::unique_ptr<PxiHil> hil_;
  vehicle_io::GpsLink gps_;
  vehicle_io::CanSensorLink sensors_;
  vehicle_io::CanActuatorLink commands_;
  PxiFaults faults_;
  int k_ = 0;
  std::int64_t now_ = 0;
};

TEST_F(PxiFaultsTest, GpsDropoutSilencesOnlyTheNamedAntennaForItsDuration) {
  FaultSpec f = fault(FaultKind::kGpsDropout, 1.0, 1.0);
  f.antenna = hil::Antenna::kTractor;
  start({f});
  run_until(1.9);
  EXPECT_GT(gps_.fix(Antenna::kTractor).fix_age_s(now_), 0.8);
  EXPECT_LT(gps_.fix(Antenna::kTrailer).fix_age_s(now_), 0.06);
  run_until(2.2);
  EXPECT_LT(gps_.fix(Antenna::kTractor).fix_age_s(now_), 0.11);  // back on its 50 ms grid
  EXPECT_EQ(faults_.started(), 1u);
}

TEST_F(PxiFaultsTest, GpsJumpMovesTheFixToTheLeftOfTheHeading) {
  FaultSpec f = fault(FaultKind::kGpsJump, 1.0, 1.0);
  f.antenna = hil::Antenna::kTractor;
  f.offset_m = 5.0;
  start({f});
  run_until(1.5);
  const double heading = plant_->state().theta_rad;  // driving straight: unchanged since 1.0 s
  const auto& fix = gps_.fix(Antenna::kTractor);
  const double left = -std::sin(heading) * (fix.east_m - plant_->tractor_antenna().x_m) +
                      std::cos(heading) * (fix.north_m - plant_->tractor_antenna().y_m);
  EXPECT_NEAR(left, 5.0, 0.15);
}

TEST_F(PxiFaultsTest, GpsDegradedReportsTheFixQualityAndTypicalSigma) {
  FaultSpec f = fault(FaultKind::kGpsDegraded, 0.5, 1.0);
  f.antenna = hil::Antenna::kBoth;
  f.fix = contracts::FixRank::kDgps;
  start({f});
  run_until(1.0);
  EXPECT_EQ(gps_.fix(Antenna::kTrailer).quality, gps::FixQuality::kDgps);
  EXPECT_DOUBLE_EQ(gps_.fix(Antenna::kTrailer).sigma_m, typical_sigma_m(contracts::FixRank::kDgps));
  run_until(2.0);
  EXPECT_EQ(gps_.fix(Antenna::kTrailer).quality, gps::FixQuality::kRtkFixed);
}

TEST_F(PxiFaultsTest, CanLossOfOneMessageMakesOnlyItStale) {
  FaultSpec f = fault(FaultKind::kCanLoss, 0.5, 1.0);
  f.message = "HitchAngle";
  f.rate = 1.0;
  start({f});
  run_until(1.0);
  EXPECT_TRUE(sensors_.measurement(MeasuredSignal::kHitchAngle, now_).stale);
  EXPECT_TRUE(sensors_.measurement(MeasuredSignal::kSpeed, now_).valid);
  run_until(1.7);
  EXPECT_TRUE(sensors_.measurement(MeasuredSignal::kHitchAngle, now_).valid);
}

TEST_F(PxiFaultsTest, CanCorruptionIsCaughtByTheChecksums) {
  FaultSpec f = fault(FaultKind::kCanCorrupt, 0.5, 0.5);
  f.rate = 1.0;
  start({f});
  run_until(1.0);
  EXPECT_GT(sensors_.counts().rejected_frames, 50u);
  EXPECT_FALSE(sensors_.measurement(MeasuredSignal::kTractorSteering, now_).valid);
}

TEST_F(PxiFaultsTest, BusOffTakesTheControllerOffTheBusForItsDuration) {
  start({fault(FaultKind::kCanBusOff, 0.5, 0.3)});
  run_until(0.6);
  EXPECT_EQ(sensors_.bus_state(), can::CanBusState::kBusOff);
  run_until(1.0);
  EXPECT_EQ(sensors_.bus_state(), can::CanBusState::kErrorActive);
  // Restarted every 20 ms + 2.816 ms while the 0.3 s disturbance lasts: bus-off again each
  // time its first frame fails, 14 times, as a real controller would.
  EXPECT_EQ(sensors_.counts().bus_off_events, 14u);
  EXPECT_EQ(sensors_.counts().error_passive_events, 14u);
}

TEST_F(PxiFaultsTest, NanOnASensorFlagsItInvalidAndOnAnAntennaLosesTheFix) {
  FaultSpec speed = fault(FaultKind::kNan, 0.5, 1.0);
  speed.signal = hil::MeasuredSignal::kSpeed;
  FaultSpec antenna = fault(FaultKind::kNan, 0.5, 1.0);
  antenna.signal = hil::MeasuredSignal::kGpsTrailer;
  start({speed, antenna});
  run_until(1.0);
  EXPECT_TRUE(sensors_.measurement(MeasuredSignal::kSpeed, now_).node_reports_fault);
  EXPECT_EQ(gps_.fix(Antenna::kTrailer).quality, gps::FixQuality::kInvalid);
  EXPECT_EQ(gps_.fix(Antenna::kTractor).quality, gps::FixQuality::kRtkFixed);
}

TEST_F(PxiFaultsTest, SensorStuckAndActuatorStuckReachTheirNodes) {
  FaultSpec sensor = fault(FaultKind::kSensorStuck, 0.5, 1.0);
  sensor.sensor = SensorSignal::kHitchAngle;
  FaultSpec actuator = fault(FaultKind::kActuatorStuck, 0.5, 1.0);
  actuator.actuator = ActuatorName::kTrailerSteering;
  start({sensor, actuator});
  run_until(1.0);
  EXPECT_TRUE(hil_->sensor_nodes().fault(SensorChannel::kHitchAngle).stuck);
  EXPECT_EQ(hil_->actuator_nodes().state(ActuatorNode::kTrailerSteer), ActuatorState::kFault);
  run_until(2.0);
  EXPECT_FALSE(hil_->sensor_nodes().fault(SensorChannel::kHitchAngle).stuck);
  EXPECT_EQ(hil_->actuator_nodes().state(ActuatorNode::kTrailerSteer), ActuatorState::kActive);
}

TEST_F(PxiFaultsTest, ApplyingFaultsDoesNotAllocate) {
  FaultSpec loss = fault(FaultKind::kCanLoss, 0.3, 0.2);
  loss.message = "WheelEncoders";
  FaultSpec jump = fault(FaultKind::kGpsJump, 0.3, 0.2);
  jump.offset_m = 2.0;
  FaultSpec noise = fault(FaultKind::kSensorNoise, 0.3, 0.2);
  noise.sigma = 0.1;
  start({loss, jump, noise, fault(FaultKind::kCanBusOff, 0.4, 0.1), fault(FaultKind::kGpsDegraded, 0.3, 0.3)});
  run_until(0.2);
  testing::AllocationCounter counter;
  run_until(0.8);  // every fault starts and ends in here
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(faults_.started(), 5u);
}

TEST_F(PxiFaultsTest, RefusesACanMessageTheDbcLacks) {
  const char* dir = std::getenv("HITCH_SOURCE_DIR");
  std::string error;
  ASSERT_TRUE(can_bus::load_dbc_file(std::string(dir ? dir : ".") + "/schemas/hitch.dbc", db_, error));
  FaultSpec f = fault(FaultKind::kCanLoss, 0.5, 1.0);
  f.message = "NoSuchMessage";
  f.line = 12;
  PxiFaults faults;
  EXPECT_EQ(faults.configure({f}, db_), "fault at line 12: the DBC has no message NoSuchMessage");
}

}  // namespace
}  // namespace hitch::hil::pxi
