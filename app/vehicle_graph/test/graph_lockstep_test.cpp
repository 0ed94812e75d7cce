// The vehicle graph as hitch run's deployment lays it out (the vehicle's component types with
// telemetry, DDS and operator components), run by the runtime in lockstep against the HIL's PXI
// devices and rich plant: it drives along the path, publishes its telemetry through the DDS
// bridge, its components' steps do not allocate after start, and an operator command accepted
// by the gateway reaches the supervisor.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <thread>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "contracts/dbc/dbc_parser.hpp"
#include "components/operator/command_auth.hpp"
#include "app/vehicle_components/vehicle_components.hpp"
#include "app/vehicle_graph/graph_vehicle.hpp"
#include "app/vehicle_graph/operator_gateway.hpp"
#include "app/vehicle_graph/telemetry_components.hpp"
#include "framework/dds/dds_port_components.hpp"
#include "framework/dds/topics.hpp"
#include "framework/runtime/runtime.hpp"
#include "hil/pxi/pxi_hil.hpp"
#include "contracts/supervisor/mode.hpp"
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
  explicit GraphRig(std::optional<operator_io::CommandKey> key = std::nullopt) {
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
    vehicle_ = GraphVehicle::create(deployment_, source_dir() + "/schemas/hitch.dbc", &hil_->vehicle_transport(), error);
    EXPECT_NE(vehicle_, nullptr) << error;
    telemetry_.bridge = bridge_.get();
    telemetry_.dds = &deployment_.dds;
    gateway_ = OperatorGateway::open(*participant_, deployment_.dds, std::move(key), {}, error);
    EXPECT_NE(gateway_, nullptr) << error;
    app::register_vehicle_components(registry_, vehicle_->setup(), vehicle_->devices());
    register_telemetry_components(registry_, vehicle_->setup(), telemetry_);
    dds::register_dds_components(registry_, *bridge_, deployment_.dds);
    register_operator_component(registry_, *gateway_);
    auto built = rt::Runtime::build(deployment_.runtime, registry_);
    EXPECT_NE(built.runtime, nullptr) << (built.errors.empty() ? "" : built.errors.front().to_string());
    runtime_ = std::move(built.runtime);
    if (runtime_ && vehicle_) vehicle_->attach(*runtime_);
    telemetry_.component_names = runtime_->component_names();
    EXPECT_TRUE(bridge_->start(error)) << error;
    EXPECT_TRUE(runtime_->activate());
  }
  supervisor::Mode mode() const { return telemetry_.mode.load(); }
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
  std::unique_ptr<GraphVehicle> vehicle_;
  TelemetryContext telemetry_;
  std::unique_ptr<OperatorGateway> gateway_;
  rt::ComponentRegistry registry_;
  std::unique_ptr<rt::Runtime> runtime_;
  std::int64_t k_ = 0;
  std::size_t allocations_ = 0;
};

// The newest sample a component published on one of its output ports.
template <typename T>
T latest(rt::Runtime& runtime, const std::string& component, const std::string& port) {
  T out{};
  for (const rt::OutputPortBase* p : runtime.component(*runtime.index_of(component)).outputs()) {
    if (p->name() != port) continue;
    const auto* typed = dynamic_cast<const rt::OutputPort<T>*>(p);
    EXPECT_NE(typed, nullptr) << component << "." << port;
    if (typed != nullptr) typed->read_latest(out);
  }
  return out;
}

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
  EXPECT_EQ(rig.mode(), supervisor::Mode::kCooperative);
  EXPECT_GE(rig.telemetry_.control_samples.load(), 20u);  // 5 Hz from 0.06 s
  const auto command = latest<hitch_msg_ControlCommand>(*rig.runtime_, "telemetry", "command");
  EXPECT_LT(command.tractor_tracking_error_m, 0.1);
  EXPECT_LT(command.trailer_tracking_error_m, 0.1);
  EXPECT_GT(command.speed_mps, 0.5);
}

TEST(VehicleGraphLockstepTest, PublishesCommandStatePlanHealthAndEventsThroughTheBridge) {
  GraphRig rig;
  ASSERT_NE(rig.runtime_, nullptr);
  // Lockstep runs far faster than the 10 ms ticks of real time: after each tick the test waits
  // (at most 1 s) for the bridge thread to write what the command publisher queued, as it has
  // time to on the vehicle, so a starved bridge thread on a loaded machine is not a lost sample.
  const auto& command_counts = publisher<hitch_msg_ControlCommand>(*rig.runtime_, "command_out").publisher()->counts();
  for (int k = 0; k < 300; ++k) {
    rig.tick();
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    while (command_counts.transferred.load() < command_counts.queued.load() && std::chrono::steady_clock::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  EXPECT_EQ(command_counts.transferred.load(), command_counts.queued.load());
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
  ASSERT_TRUE(rig.telemetry_.estimator_started.load());
  for (int k = 0; k < 300; ++k) rig.tick(true);  // 3 s: 15 control samples on the worker, 60 estimator updates
  EXPECT_EQ(rig.allocations_, 0u);
}

// The operator's request reaches the supervisor in the tick it is taken, and the telemetry
// reports what the actuators sent in that same tick, before the DDS components take it.
// hitch run restarts a crashed controller as the HIL does (controller_restarter applies the
// supervisor's restart): the stopped cooperative trailer controller is found by its missing
// samples, restarted within its crash budget (one control period + 0.2 s after it went
// quiet, plus the tick the request takes), with a component_restart event that names it and
// the cause; the vehicle keeps tracking meanwhile and returns to COOPERATIVE.
TEST(VehicleGraphLockstepTest, ACrashedControllerIsRestartedWithItsCauseAsAnEvent) {
  GraphRig rig;
  ASSERT_NE(rig.runtime_, nullptr);
  for (int k = 0; k < 300; ++k) rig.tick();
  ASSERT_EQ(rig.mode(), supervisor::Mode::kCooperative);
  const auto trailer = rig.runtime_->index_of("cooperative_trailer");
  ASSERT_TRUE(trailer.has_value());
  rig.runtime_->request_deactivate(*trailer);
  rig.tick();
  ASSERT_EQ(rig.runtime_->health(*trailer).state, rt::LifecycleState::inactive);
  int restart_events = 0;
  int active_again_tick = -1;
  for (int k = 1; k <= 300; ++k) {
    rig.tick();
    const auto events = latest<vehicle_ports::SupervisorEventsSample>(*rig.runtime_, "supervisor", "events");
    for (int i = 0; i < events.count; ++i) {
      const auto& e = events.events[static_cast<std::size_t>(i)];
      if (e.kind != supervisor::SupervisorEventKind::kComponentRestart) continue;
      ++restart_events;
      EXPECT_STREQ(e.subject, "cooperative_trailer");
      EXPECT_STREQ(e.reason, "watchdog");
    }
    if (active_again_tick < 0 && rig.runtime_->health(*trailer).state == rt::LifecycleState::active) {
      active_again_tick = k;
    }
  }
  EXPECT_EQ(restart_events, 1);
  ASSERT_GT(active_again_tick, 0);
  EXPECT_LE(active_again_tick, 20 + 20 + 20 + 2);  // the period it missed, 0.2 s, a period's phase, the request
  EXPECT_EQ(rig.mode(), supervisor::Mode::kCooperative);
  EXPECT_LT(std::abs(rig.plant_->state().y_t_m), 0.1);
}

TEST(VehicleGraphLockstepTest, ExecutionOrderRunsOperatorThenSupervisorThenTelemetryThenDds) {
  GraphRig rig;
  ASSERT_NE(rig.runtime_, nullptr);
  const auto& order = rig.runtime_->execution_order();
  auto position = [&](const char* name) {
    const auto index = rig.runtime_->index_of(name);
    EXPECT_TRUE(index.has_value()) << name;
    return std::find(order.begin(), order.end(), index.value_or(0)) - order.begin();
  };
  EXPECT_LT(position("operator"), position("supervisor"));
  EXPECT_LT(position("supervisor"), position("actuators"));
  EXPECT_LT(position("actuators"), position("telemetry"));
  EXPECT_LT(position("telemetry"), position("command_out"));
  EXPECT_LT(position("tractor_plan"), position("tractor_plan_out"));
}

TEST(VehicleGraphLockstepTest, ControlCommandCarriesTheMeasuredSolveTimes) {
  GraphRig rig;
  ASSERT_NE(rig.runtime_, nullptr);
  for (int k = 0; k < 100; ++k) rig.tick();
  const auto command = latest<hitch_msg_ControlCommand>(*rig.runtime_, "telemetry", "command");
  // The cooperative set: the tractor's and the trailer's NMPC each took some microseconds.
  EXPECT_GT(command.tractor_solve_us, 0u);
  EXPECT_GT(command.trailer_solve_us, 0u);
  EXPECT_LT(command.tractor_solve_us, 100'000u);  // inside the worker's 100 ms budget
  EXPECT_GE(command.sample, 4u);
}

TEST(VehicleGraphLockstepTest, PlanSamplesCarryTheWholePlannedHorizonOfEachBody) {
  GraphRig rig;
  ASSERT_NE(rig.runtime_, nullptr);
  for (int k = 0; k < 300; ++k) rig.tick();
  const int horizon = 15;  // 3 s in 15 intervals of 0.2 s (paper section 4)
  const auto tractor = latest<hitch_msg_Plan>(*rig.runtime_, "tractor_plan", "out");
  const auto trailer = latest<hitch_msg_Plan>(*rig.runtime_, "trailer_plan", "out");
  EXPECT_EQ(tractor.steps, horizon);
  EXPECT_EQ(trailer.steps, horizon);
  EXPECT_DOUBLE_EQ(tractor.step_s, 0.2);
  // The first input is the one the cooperative controller sent with this plan.
  const auto references = latest<vehicle_ports::ReferencesSample>(*rig.runtime_, "cooperative_tractor", "references");
  EXPECT_DOUBLE_EQ(tractor.steer_rad[0], references.tractor_rad);
  bool tractor_varies = false;
  for (int i = 0; i < horizon; ++i) {
    EXPECT_TRUE(std::isfinite(tractor.steer_rad[i]) && std::isfinite(trailer.steer_rad[i])) << i;
    EXPECT_LE(std::abs(tractor.steer_rad[i]), 35.0 * M_PI / 180.0 + 1e-9) << i;
    tractor_varies = tractor_varies || tractor.steer_rad[i] != tractor.steer_rad[0];
  }
  EXPECT_TRUE(tractor_varies);
  EXPECT_EQ(tractor.steer_rad[horizon], 0.0);  // nothing written past the horizon
}

operator_io::CommandKey test_key(std::uint8_t fill) {
  return operator_io::CommandKey{std::vector<std::uint8_t>(operator_io::kMinKeyBytes, fill)};
}

// An operator tool in the test process: signed commands on the graph's command topic.
class CommandWriter {
 public:
  explicit CommandWriter(GraphRig& rig) {
    std::string error;
    const auto* binding = rig.deployment_.dds.find_subscribe("graph.operator_command");
    EXPECT_NE(binding, nullptr);
    const dds_entity_t topic =
        rig.participant_->topic(dds::TopicType<hitch_msg_OperatorCommand>::descriptor(), binding->topic, error);
    writer_ = rig.participant_->writer(topic, rig.deployment_.dds.profile(*binding), error);
    EXPECT_GT(writer_, 0) << error;
    dds_set_status_mask(writer_, DDS_PUBLICATION_MATCHED_STATUS);
    dds_publication_matched_status_t matched{};
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (dds_get_publication_matched_status(writer_, &matched) == DDS_RETCODE_OK && matched.current_count == 0 &&
           std::chrono::steady_clock::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_GT(matched.current_count, 0) << "the gateway's reader did not match";
  }
  void send(const operator_io::CommandKey& key, hitch_msg_OperatorCommandKind kind, const char* mode = "") {
    hitch_msg_OperatorCommand c{};
    dds::copy_bounded(c.operator_id, "test");
    c.issued_unix_ns = operator_io::unix_time_ns();
    c.sequence_number = ++sequence_;
    c.kind = kind;
    dds::copy_bounded(c.mode, mode);
    operator_io::sign_command(key, c);
    EXPECT_EQ(dds_write(writer_, &c), DDS_RETCODE_OK);
  }

 private:
  dds_entity_t writer_ = 0;
  std::uint64_t sequence_ = 0;
};

// Waits (at most 20 s) until the gateway has given `total` verdicts.
bool wait_for_verdicts(const OperatorGateway& gateway, std::uint64_t total) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (gateway.counts().accepted.load() + gateway.counts().refused.load() < total) {
    if (std::chrono::steady_clock::now() > give_up) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

TEST(VehicleGraphLockstepTest, AcceptedOperatorCommandsChangeTheModeAtTheNextTickAndARefusedOneDoesNot) {
  const auto key = test_key(0x5a);
  GraphRig rig(key);
  ASSERT_NE(rig.runtime_, nullptr);
  rig.gateway_->start();
  CommandWriter tool(rig);
  for (int k = 0; k < 100; ++k) rig.tick();
  ASSERT_EQ(rig.mode(), supervisor::Mode::kCooperative);

  tool.send(test_key(0x33), hitch_msg_COMMAND_REQUEST_MODE, "DECENTRALIZED");  // another key: bad tag
  ASSERT_TRUE(wait_for_verdicts(*rig.gateway_, 1));
  EXPECT_EQ(rig.gateway_->counts().refused.load(), 1u);
  for (int k = 0; k < 5; ++k) rig.tick();
  EXPECT_EQ(rig.mode(), supervisor::Mode::kCooperative);

  tool.send(key, hitch_msg_COMMAND_REQUEST_MODE, "DECENTRALIZED");
  ASSERT_TRUE(wait_for_verdicts(*rig.gateway_, 2));
  EXPECT_EQ(rig.gateway_->counts().accepted.load(), 1u);
  rig.tick();  // operator_commands and vehicle_supervisor run in the same tick
  EXPECT_EQ(rig.mode(), supervisor::Mode::kDecentralized);
  for (int k = 0; k < 50; ++k) rig.tick();
  EXPECT_EQ(rig.mode(), supervisor::Mode::kDecentralized);

  tool.send(key, hitch_msg_COMMAND_STOP);
  ASSERT_TRUE(wait_for_verdicts(*rig.gateway_, 3));
  rig.tick();
  EXPECT_EQ(rig.mode(), supervisor::Mode::kSafeStop);
  rig.gateway_->stop();
}

}  // namespace
}  // namespace hitch::vehicle_graph
