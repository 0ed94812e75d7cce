// The vehicle graph as the shipped deployment lays it out, run by the runtime in lockstep
// against the HIL's PXI devices and rich plant: it drives along the path, publishes its
// telemetry through the DDS bridge, and its components' steps do not allocate after start.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "components/can_bus/dbc_parser.hpp"
#include "components/vehicle_graph/loop_components.hpp"
#include "components/vehicle_graph/operator_gateway.hpp"
#include "framework/dds/dds_port_components.hpp"
#include "framework/runtime/runtime.hpp"
#include "hil/pxi/pxi_hil.hpp"
#include "supervisor/mode.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::vehicle_graph {
namespace {

using hil::pxi::GpsAntenna;
constexpr std::int64_t kTick_ns = 10'000'000;

std::string source_dir() {
  const char* dir = std::getenv("HITCH_SOURCE_DIR");
  return dir != nullptr ? dir : ".";
}

std::string lockstep_deployment_text() {
  std::ifstream in(std::string(HITCH_DEPLOYMENTS_DIR) + "/hil-realtime.yaml");
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  text.replace(text.find("clock: monotonic"), 16, "clock: simulated");
  // A partition of its own, so parallel test runs on the machine do not hear each other.
  text.replace(text.find("partition: hitch"), 16, "partition: hitch-graph-lockstep-" + std::to_string(::getpid()));
  return text;
}

class GraphRig {
 public:
  GraphRig() {
    std::string error;
    EXPECT_TRUE(can_bus::load_dbc_file(source_dir() + "/schemas/hitch.dbc", database_, error)) << error;
    plant_config_ = hil::rich_plant_config_from(hil::PlantSpec{}, 1);
    plant_ = std::make_unique<hil::TractorTrailerPlant>(plant_config_, 2.4, 0.0, 0.0);
    const auto pxi = hil::pxi::pxi_config_from(plant_config_, hil::pxi::PxiTransport::kLockstep, "");
    hil_ = hil::pxi::PxiHil::create(database_, pxi, error);
    EXPECT_NE(hil_, nullptr) << error;
    auto load = parse_graph_deployment(lockstep_deployment_text(), "hil-lockstep.yaml", "");
    EXPECT_TRUE(load.ok()) << (load.errors.empty() ? "" : load.errors.front().to_string());
    deployment_ = std::move(*load.deployment);
    deployment_.io.gps.tractor.device_path = hil_->serial_path(GpsAntenna::kTractor);
    deployment_.io.gps.trailer.device_path = hil_->serial_path(GpsAntenna::kTrailer);
    auto opened = dds::Participant::open(deployment_.dds.domain_id, deployment_.dds.partition);
    EXPECT_NE(opened.participant, nullptr) << opened.error;
    participant_ = std::move(opened.participant);
    bridge_ = std::make_unique<dds::DdsBridge>(*participant_, std::chrono::microseconds(20000));
    context_ = GraphContext::create(deployment_, source_dir() + "/schemas/hitch.dbc", &hil_->vehicle_transport(),
                                    bridge_.get(), error);
    EXPECT_NE(context_, nullptr) << error;
    gateway_ = OperatorGateway::open(*participant_, deployment_.dds, std::nullopt, {}, error);
    EXPECT_NE(gateway_, nullptr) << error;
    register_vehicle_graph_components(registry_, *context_);
    dds::register_dds_components(registry_, *bridge_, deployment_.dds);
    register_operator_component(registry_, *gateway_);
    auto built = rt::Runtime::build(deployment_.runtime, registry_);
    EXPECT_NE(built.runtime, nullptr) << (built.errors.empty() ? "" : built.errors.front().to_string());
    runtime_ = std::move(built.runtime);
    context_->set_component_names(runtime_->component_names());
    EXPECT_TRUE(bridge_->start(error)) << error;
    EXPECT_TRUE(runtime_->activate());
  }
  ~GraphRig() {
    if (runtime_) runtime_->deactivate();
    runtime_.reset();
    if (bridge_) bridge_->stop();
  }

  void tick(bool count_allocations = false) {
    const std::int64_t now = k_ * kTick_ns;
    hil_->sense(now, *plant_);
    {
      testing::AllocationCounter counter;
      runtime_->run_lockstep(1);
      if (count_allocations) allocations_ += counter.allocations();
    }
    const hil::PlantInputs inputs = hil_->actuate(now, *plant_);
    plant_->advance(inputs, 0.01);
    ++k_;
  }

  can_bus::CanDatabase database_;
  hil::RichPlantConfig plant_config_;
  std::unique_ptr<hil::TractorTrailerPlant> plant_;
  std::unique_ptr<hil::pxi::PxiHil> hil_;
  GraphDeployment deployment_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::DdsBridge> bridge_;
  std::unique_ptr<GraphContext> context_;
  std::unique_ptr<OperatorGateway> gateway_;
  rt::ComponentRegistry registry_;
  std::unique_ptr<rt::Runtime> runtime_;
  std::int64_t k_ = 0;
  std::size_t allocations_ = 0;
};

template <typename T>
const dds::DdsPublishComponent<T>& publisher(rt::Runtime& runtime, const std::string& name) {
  return dynamic_cast<const dds::DdsPublishComponent<T>&>(runtime.component(*runtime.index_of(name)));
}

TEST(VehicleGraphLockstepTest, DrivesAlongThePathStartInATrackingMode) {
  GraphRig rig;
  ASSERT_NE(rig.runtime_, nullptr);
  for (int k = 0; k < 500; ++k) rig.tick();  // 5 s on the first straight at 1 m/s
  const auto& s = rig.plant_->state();
  EXPECT_GT(s.x_t_m, 2.4 + 3.0);
  EXPECT_LT(std::abs(s.y_t_m), 0.1);
  EXPECT_EQ(rig.context_->loop().output().mode, supervisor::Mode::kCooperative);
  EXPECT_GE(rig.context_->control_sample(), 20u);  // 5 Hz from the start, 0.03 s after t = 0
  EXPECT_EQ(rig.context_->deferred_ticks(), 0u);   // lockstep waits for the worker before the next tick
}

TEST(VehicleGraphLockstepTest, PublishesCommandStatePlanHealthAndEventsThroughTheBridge) {
  GraphRig rig;
  ASSERT_NE(rig.runtime_, nullptr);
  for (int k = 0; k < 300; ++k) rig.tick();
  auto queued = [&](const auto& component) { return component.publisher()->counts().queued.load(); };
  EXPECT_NEAR(static_cast<double>(queued(publisher<hitch_msg_ControlCommand>(*rig.runtime_, "command_out"))), 150.0, 1.0);
  EXPECT_GE(queued(publisher<hitch_msg_VehicleState>(*rig.runtime_, "state_out")), 50u);   // 20 Hz estimator updates
  EXPECT_GE(queued(publisher<hitch_msg_Plan>(*rig.runtime_, "tractor_plan_out")), 13u);     // 5 Hz
  EXPECT_GE(queued(publisher<hitch_msg_SupervisorStatus>(*rig.runtime_, "status_out")), 29u);
  EXPECT_GE(queued(publisher<hitch_msg_HealthReport>(*rig.runtime_, "controller_health_out")), 29u);
  EXPECT_EQ(publisher<hitch_msg_ControlCommand>(*rig.runtime_, "command_out").publisher()->counts().queue_full.load(), 0u);
}

TEST(VehicleGraphLockstepTest, ComponentStepsDoNotAllocateAfterStart) {
  GraphRig rig;
  ASSERT_NE(rig.runtime_, nullptr);
  for (int k = 0; k < 100; ++k) rig.tick();
  ASSERT_TRUE(rig.context_->loop().started());
  for (int k = 0; k < 300; ++k) rig.tick(true);  // 3 s: 15 control samples on the worker, 60 estimator updates
  EXPECT_EQ(rig.allocations_, 0u);
}

}  // namespace
}  // namespace hitch::vehicle_graph
