#include "framework/dds/dds_port_components.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <thread>

#include "framework/runtime/runtime.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::dds {
namespace {

using namespace std::chrono_literals;

// Writes a ControlCommand whose sample counts its steps.
class CommandSource final : public rt::Component {
 public:
  rt::OutputPort<hitch_msg_ControlCommand> out{*this, "out"};

 protected:
  rt::ReturnCode step(const rt::StepContext&) noexcept override {
    hitch_msg_ControlCommand command{};
    command.sample = ++steps_;
    command.trailer_steer_rad = -0.0625;
    out.write(command);
    return rt::ReturnCode::ok;
  }

 private:
  std::uint32_t steps_ = 0;
};

constexpr const char* kDeployment = R"(
base_rate_hz: 100
clock: simulated
rate_groups: [{name: control, divisor: 1}]
components:
  - {name: source, type: command_source, rate_group: control, budget_ms: 5}
  - {name: command_out, type: dds_publish_control_command, rate_group: control, budget_ms: 5,
     parameters: {port: controller.command}}
  - {name: command_in, type: dds_subscribe_control_command, rate_group: control, budget_ms: 5,
     parameters: {port: monitor.command}}
connections:
  - {from: source.out, to: command_out.in}
)";

DdsSettings settings_for_test() {
  std::string error;
  const auto settings = parse_dds_settings(YAML::Load("{domain_id: " + std::to_string(1 + ::getpid() % 200) +
                                                      ", partition: ports-" + std::to_string(::getpid()) + R"(,
      qos: {command: {reliability: reliable, depth: 8}},
      publish: [{port: controller.command, topic: port_command, qos: command}],
      subscribe: [{port: monitor.command, topic: port_command, qos: command}]})"),
                                           error);
  EXPECT_TRUE(settings) << error;
  return settings ? *settings : DdsSettings{};
}

TEST(DdsPortComponentsTest, DeploymentChosenPortCrossesDdsAndComesBackOnAnOutputPort) {
  const DdsSettings settings = settings_for_test();
  auto opened = Participant::open(settings.domain_id, settings.partition);
  ASSERT_TRUE(opened.participant) << opened.error;
  DdsBridge bridge(*opened.participant, 10ms);
  rt::ComponentRegistry registry;
  registry.add<CommandSource>("command_source");
  register_dds_components(registry, bridge, settings);
  const auto parsed = rt::parse_deployment(kDeployment, "dds-ports.yaml");
  ASSERT_TRUE(parsed.deployment) << config::join_errors(parsed.errors);
  auto built = rt::Runtime::build(*parsed.deployment, registry);
  ASSERT_TRUE(built.runtime) << config::join_errors(built.errors);
  std::string error;
  ASSERT_TRUE(bridge.start(error)) << error;
  ASSERT_TRUE(built.runtime->activate());
  std::this_thread::sleep_for(50ms);  // writer and reader match

  const auto command_in = built.runtime->index_of("command_in");
  ASSERT_TRUE(command_in);
  auto& received = static_cast<DdsSubscribeComponent<hitch_msg_ControlCommand>&>(built.runtime->component(*command_in));
  hitch_msg_ControlCommand latest{};
  std::size_t allocations = 0;
  for (int i = 0; i < 200 && latest.sample < 3; ++i) {
    {
      testing::AllocationCounter counter;
      built.runtime->run_lockstep(1);
      allocations += counter.allocations();
    }
    received.out.read_latest(latest);
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_GE(latest.sample, 3u);
  EXPECT_EQ(latest.trailer_steer_rad, -0.0625);
  EXPECT_EQ(allocations, 0u);
  built.runtime->deactivate();
}

TEST(DdsPortComponentsTest, UnboundPortIsAConfigureError) {
  const DdsSettings settings = settings_for_test();
  auto opened = Participant::open(settings.domain_id, settings.partition);
  ASSERT_TRUE(opened.participant) << opened.error;
  DdsBridge bridge(*opened.participant, 10ms);
  DdsPublishComponent<hitch_msg_Event> component(bridge, settings);
  component.set_name("events_out");
  EXPECT_EQ(component.configure(YAML::Load("{port: nowhere.events}"), 0), rt::ReturnCode::error);
  EXPECT_EQ(component.configure_error(), "events_out: parameters.port must name a publish binding of the dds section");
}

}  // namespace
}  // namespace hitch::dds
