// The vehicle loop against the HIL's PXI devices and rich plant in lockstep: the start
// condition, the commands disabled until then, no allocation per tick, the hooks.
#include "components/vehicle/vehicle_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include "components/can_bus/dbc_parser.hpp"
#include "components/reference/paper_path.hpp"
#include "hil/pxi/pxi_hil.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::vehicle {
namespace {

using hil::pxi::GpsAntenna;
constexpr std::int64_t kTick_ns = 10'000'000;

std::string source_dir() {
  const char* dir = std::getenv("HITCH_SOURCE_DIR");
  return dir != nullptr ? dir : ".";
}

class ScriptedHooks final : public LoopHooks {
 public:
  double extra_solve_ms(LoopComponent c) const noexcept override { return c == overrun ? extra_ms : 0.0; }
  bool crashed(LoopComponent c) const noexcept override { return c == crash; }
  LoopComponent overrun = LoopComponent::kLowlevel;
  double extra_ms = 0.0;
  std::optional<LoopComponent> crash;
};

class Rig {
 public:
  Rig() : path_(reference::paper_path()) {
    std::string error;
    EXPECT_TRUE(can_bus::load_dbc_file(source_dir() + "/schemas/hitch.dbc", database_, error)) << error;
    plant_config_ = hil::rich_plant_config_from(hil::PlantSpec{}, 1);
    // The trailer's axle at the path's start, the tractor's rear axle 2.4 m ahead (beta = 0).
    plant_ = std::make_unique<hil::TractorTrailerPlant>(plant_config_, 2.4, 0.0, 0.0);
    const auto pxi = hil::pxi::pxi_config_from(plant_config_, hil::pxi::PxiTransport::kLockstep, "");
    hil_ = hil::pxi::PxiHil::create(database_, pxi, error);
    EXPECT_NE(hil_, nullptr) << error;
    VehicleLoopConfig config;
    config.supervisor = default_supervisor_config(supervisor::Mode::kCooperative, 1.0, 1.0);
    config.gps.tractor.device_path = hil_->serial_path(GpsAntenna::kTractor);
    config.gps.trailer.device_path = hil_->serial_path(GpsAntenna::kTrailer);
    config.gps.datum = pxi.tractor_gps.datum;
    loop_ = VehicleLoop::create(path_, config, database_, hil_->vehicle_transport(), error);
    EXPECT_NE(loop_, nullptr) << error;
  }

  void tick(bool count_allocations = false) {
    const std::int64_t now = k_ * kTick_ns;
    hil_->sense(now, *plant_);
    {
      testing::AllocationCounter counter;
      loop_->tick_lockstep(now, hil_->gps_lines_written(GpsAntenna::kTractor),
                           hil_->gps_lines_written(GpsAntenna::kTrailer));
      if (count_allocations) allocations_ += counter.allocations();
    }
    const hil::PlantInputs inputs = hil_->actuate(now, *plant_);
    plant_->advance(inputs, 0.01);
    ++k_;
  }

  reference::Path path_;
  can_bus::CanDatabase database_;
  hil::RichPlantConfig plant_config_;
  std::unique_ptr<hil::TractorTrailerPlant> plant_;
  std::unique_ptr<hil::pxi::PxiHil> hil_;
  std::unique_ptr<VehicleLoop> loop_;
  std::int64_t k_ = 0;
  std::size_t allocations_ = 0;
};

TEST(VehicleLoopTest, StartsOnTheFirstFixesOfBothAntennasWithAValidHitchAngle) {
  Rig rig;
  // The receivers' first epoch is at 0 with 30 ms latency: the fixes arrive in tick 3.
  for (int k = 0; k < 3; ++k) {
    rig.tick();
    EXPECT_FALSE(rig.loop_->started()) << "tick " << k;
  }
  rig.tick();
  EXPECT_TRUE(rig.loop_->started());
  EXPECT_EQ(rig.loop_->output().mode, supervisor::Mode::kCooperative);
}

TEST(VehicleLoopTest, CommandsAreDisabledUntilStarted) {
  Rig rig;
  for (int k = 0; k < 3; ++k) {
    rig.tick();
    EXPECT_FALSE(rig.loop_->report().sent.enable);
    EXPECT_EQ(rig.loop_->report().sent.valve_percent, 0.0);
  }
  EXPECT_NE(rig.hil_->actuator_nodes().state(hil::pxi::ActuatorNode::kSpeedValve), hil::pxi::ActuatorState::kActive);
  rig.tick();
  EXPECT_TRUE(rig.loop_->report().sent.enable);
  EXPECT_NEAR(rig.loop_->report().sent.valve_percent, 100.0 * 1.0 / 2.5, 1e-9);
}

TEST(VehicleLoopTest, DoesNotStartWhileTheHitchAngleIsInvalid) {
  Rig rig;
  hil::pxi::SensorFault invalid;
  invalid.invalid = true;
  rig.hil_->sensor_nodes().set_fault(hil::pxi::SensorChannel::kHitchAngle, invalid);
  for (int k = 0; k < 50; ++k) rig.tick();
  EXPECT_FALSE(rig.loop_->started());
  EXPECT_FALSE(rig.loop_->report().sent.enable);
  EXPECT_TRUE(std::isnan(rig.loop_->supervisor_inputs().measured.hitch_angle_rad));
  rig.hil_->sensor_nodes().set_fault(hil::pxi::SensorChannel::kHitchAngle, {});
  for (int k = 0; k < 10; ++k) rig.tick();
  EXPECT_TRUE(rig.loop_->started());
}

TEST(VehicleLoopTest, DrivesAlongThePathStart) {
  Rig rig;
  for (int k = 0; k < 500; ++k) rig.tick();  // 5 s on the first straight
  const auto& s = rig.plant_->state();
  EXPECT_GT(s.x_t_m, 2.4 + 3.0);
  EXPECT_LT(std::abs(s.y_t_m), 0.1);
  EXPECT_TRUE(supervisor::is_tracking(rig.loop_->output().mode));
}

TEST(VehicleLoopTest, TicksDoNotAllocateAfterStart) {
  Rig rig;
  for (int k = 0; k < 100; ++k) rig.tick();
  for (int k = 0; k < 300; ++k) rig.tick(true);  // 3 s: 15 control samples, 60 estimator steps
  EXPECT_EQ(rig.allocations_, 0u);
}

TEST(VehicleLoopTest, AnOverrunHookOverTheBudgetDiscardsTheSolve) {
  Rig rig;
  ScriptedHooks hooks;
  rig.loop_->set_hooks(&hooks);
  for (int k = 0; k < 100; ++k) rig.tick();
  hooks.overrun = LoopComponent::kTractor;
  hooks.extra_ms = 300.0;
  for (int k = 0; k < 20; ++k) rig.tick();  // tick 120 is a control tick; run to it
  rig.tick();
  const auto& r = rig.loop_->report();
  ASSERT_TRUE(r.control_ran);
  EXPECT_TRUE(r.missed_deadline[static_cast<std::size_t>(LoopComponent::kTractor)]);
  EXPECT_EQ(r.control.source, control_stack::SteeringSource::kShiftedPlan);
  EXPECT_TRUE(rig.loop_->supervisor_inputs().solvers[static_cast<std::size_t>(supervisor::SolverSlot::kTractor)].overrun);
}

TEST(VehicleLoopTest, ACrashedEstimatorStopsItsHeartbeat) {
  Rig rig;
  ScriptedHooks hooks;
  rig.loop_->set_hooks(&hooks);
  for (int k = 0; k < 100; ++k) rig.tick();
  const auto before = rig.loop_->supervisor_inputs().components[0].health.steps;
  EXPECT_GT(before, 0u);
  hooks.crash = LoopComponent::kEstimator;
  for (int k = 0; k < 20; ++k) rig.tick();
  EXPECT_EQ(rig.loop_->supervisor_inputs().components[0].health.steps, before);
}

supervisor::OperatorInput mode_request(supervisor::Mode mode) {
  supervisor::OperatorInput r;
  r.nominal_mode = mode;
  return r;
}

TEST(VehicleLoopTest, ARequestedModeTakesEffectAtTheNextSupervisePhaseAndStays) {
  Rig rig;
  for (int k = 0; k < 100; ++k) rig.tick();
  ASSERT_EQ(rig.loop_->output().mode, supervisor::Mode::kCooperative);
  rig.loop_->request(mode_request(supervisor::Mode::kDecentralized));
  EXPECT_EQ(rig.loop_->output().mode, supervisor::Mode::kCooperative);  // nothing before the phase
  rig.tick();
  EXPECT_EQ(rig.loop_->output().mode, supervisor::Mode::kDecentralized);
  EXPECT_EQ(rig.loop_->output().controllers, supervisor::ControllerSet::kDecentralized);
  for (int k = 0; k < 100; ++k) rig.tick();  // the loop's own input does not put the old mode back
  EXPECT_EQ(rig.loop_->output().mode, supervisor::Mode::kDecentralized);
  EXPECT_EQ(rig.loop_->stack().active_controller(), control_stack::ControllerSetKind::kDecentralized);
  rig.loop_->request(mode_request(supervisor::Mode::kCentralized));
  rig.tick();
  EXPECT_EQ(rig.loop_->output().mode, supervisor::Mode::kCentralized);
}

TEST(VehicleLoopTest, AStopRequestSafeStopsToStandstillAndResumeReturnsToTheNominalMode) {
  Rig rig;
  for (int k = 0; k < 100; ++k) rig.tick();
  supervisor::OperatorInput stop;
  stop.stop = true;
  rig.loop_->request(stop);
  rig.tick();
  EXPECT_EQ(rig.loop_->output().mode, supervisor::Mode::kSafeStop);
  for (int k = 0; k < 600 && rig.loop_->output().mode != supervisor::Mode::kStopped; ++k) rig.tick();
  ASSERT_EQ(rig.loop_->output().mode, supervisor::Mode::kStopped);  // 1 m/s at 0.5 m/s^2: about 2.5 s
  EXPECT_FALSE(rig.loop_->report().sent.enable);
  EXPECT_LT(std::abs(rig.plant_->state().wheel_speed_mps), 0.05);
  supervisor::OperatorInput resume;
  resume.resume = true;
  rig.loop_->request(resume);
  rig.tick();
  EXPECT_EQ(rig.loop_->output().mode, supervisor::Mode::kCooperative);
  EXPECT_TRUE(rig.loop_->report().sent.enable);
}

TEST(VehicleLoopTest, ARequestReachesTheSupervisorOnceAndRequestsBeforeOnePhaseAreMerged) {
  Rig rig;
  for (int k = 0; k < 100; ++k) rig.tick();
  supervisor::OperatorInput ack;
  ack.acknowledge = true;
  rig.loop_->request(ack);
  rig.loop_->request(mode_request(supervisor::Mode::kCentralized));
  rig.tick();
  const auto& given = rig.loop_->supervisor_inputs().operator_input;
  EXPECT_TRUE(given.acknowledge);
  EXPECT_EQ(given.nominal_mode, supervisor::Mode::kCentralized);
  EXPECT_FALSE(given.stop);
  EXPECT_FALSE(given.engage);  // engaged on the first tick, not again
  rig.tick();
  EXPECT_FALSE(rig.loop_->supervisor_inputs().operator_input.acknowledge);
  EXPECT_EQ(rig.loop_->supervisor_inputs().operator_input.nominal_mode, supervisor::Mode::kIdle);  // kIdle: keep
  EXPECT_EQ(rig.loop_->output().mode, supervisor::Mode::kCentralized);
}

TEST(VehicleLoopTest, MergeRequestAddsFlagsAndKeepsTheLaterMode) {
  supervisor::OperatorInput pending = mode_request(supervisor::Mode::kDecentralized);
  pending.stop = true;
  supervisor::OperatorInput later;
  later.resume = true;
  merge_request(pending, later);
  EXPECT_TRUE(pending.stop);
  EXPECT_TRUE(pending.resume);
  EXPECT_EQ(pending.nominal_mode, supervisor::Mode::kDecentralized);  // kIdle in the later one keeps it
  merge_request(pending, mode_request(supervisor::Mode::kCooperative));
  EXPECT_EQ(pending.nominal_mode, supervisor::Mode::kCooperative);
}

TEST(VehicleLoopTest, RequestsAndTheirTicksDoNotAllocate) {
  Rig rig;
  for (int k = 0; k < 100; ++k) rig.tick();
  std::size_t allocations = 0;
  {
    testing::AllocationCounter counter;
    rig.loop_->request(mode_request(supervisor::Mode::kDecentralized));
    supervisor::OperatorInput stop;
    stop.stop = true;
    rig.loop_->request(stop);
    allocations = counter.allocations();
  }
  for (int k = 0; k < 50; ++k) rig.tick(true);
  EXPECT_EQ(allocations + rig.allocations_, 0u);
  EXPECT_EQ(rig.loop_->output().mode, supervisor::Mode::kSafeStop);
}

}  // namespace
}  // namespace hitch::vehicle
