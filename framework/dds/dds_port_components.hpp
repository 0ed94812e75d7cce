#pragma once
// The bridge as components of the runtime, so a deployment chooses which ports cross to DDS:
//
//   - {name: command_out, type: dds_publish_control_command, rate_group: control,
//      parameters: {port: controller.command}}
//   connections: [{from: controller.command, to: command_out.in}]
//
// "port" names a binding of the deployment's dds section (topic and QoS profile). A publish
// component pushes each updated input sample into the bridge; a subscribe component writes the
// newest received sample to its output "out". Both never block or allocate in step(); the
// caller starts the bridge after the runtime is built (endpoints are added in configure).
#include <memory>
#include <string>

#include "framework/dds/dds_bridge.hpp"
#include "framework/dds/dds_settings.hpp"
#include "framework/runtime/component.hpp"
#include "framework/runtime/registry.hpp"

namespace hitch::dds {

inline constexpr std::size_t kDefaultPortQueue = 16;

template <typename T>
class DdsPublishComponent final : public rt::Component {
 public:
  DdsPublishComponent(DdsBridge& bridge, const DdsSettings& settings) : bridge_(bridge), settings_(settings) {}
  rt::InputPort<T> in{*this, "in"};
  const std::string& configure_error() const noexcept { return error_; }
  const BridgePublisher<T>* publisher() const noexcept { return publisher_; }

 protected:
  rt::ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t) override {
    const PortBinding* binding = parameters["port"] ? settings_.find_publish(parameters["port"].as<std::string>()) : nullptr;
    if (binding == nullptr) {
      error_ = name() + ": parameters.port must name a publish binding of the dds section";
      return rt::ReturnCode::error;
    }
    publisher_ = bridge_.add_publisher<T>(binding->topic, settings_.profile(*binding), kDefaultPortQueue, error_);
    return publisher_ != nullptr ? rt::ReturnCode::ok : rt::ReturnCode::error;
  }
  rt::ReturnCode step(const rt::StepContext&) noexcept override {
    if (in.updated()) publisher_->publish(in.value());  // a full queue is counted by the bridge
    bridge_.heartbeat();
    return rt::ReturnCode::ok;
  }

 private:
  DdsBridge& bridge_;
  const DdsSettings& settings_;
  BridgePublisher<T>* publisher_ = nullptr;
  std::string error_;
};

template <typename T>
class DdsSubscribeComponent final : public rt::Component {
 public:
  DdsSubscribeComponent(DdsBridge& bridge, const DdsSettings& settings) : bridge_(bridge), settings_(settings) {}
  rt::OutputPort<T> out{*this, "out"};
  const std::string& configure_error() const noexcept { return error_; }

 protected:
  rt::ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t) override {
    const PortBinding* binding = parameters["port"] ? settings_.find_subscribe(parameters["port"].as<std::string>()) : nullptr;
    if (binding == nullptr) {
      error_ = name() + ": parameters.port must name a subscribe binding of the dds section";
      return rt::ReturnCode::error;
    }
    subscriber_ = bridge_.add_subscriber<T>(binding->topic, settings_.profile(*binding), kDefaultPortQueue, error_);
    return subscriber_ != nullptr ? rt::ReturnCode::ok : rt::ReturnCode::error;
  }
  rt::ReturnCode step(const rt::StepContext&) noexcept override {
    bool any = false;
    while (subscriber_->try_take(scratch_)) any = true;  // the newest wins, as on a port
    if (any) out.write(scratch_);
    return rt::ReturnCode::ok;
  }

 private:
  DdsBridge& bridge_;
  const DdsSettings& settings_;
  BridgeSubscriber<T>* subscriber_ = nullptr;
  T scratch_{};
  std::string error_;
};

// Registers dds_publish_<type> and dds_subscribe_<type> for every topic type
// (vehicle_state, control_command, plan, supervisor_status, health_report, event,
// operator_command). bridge and settings must outlive every component created.
void register_dds_components(rt::ComponentRegistry& registry, DdsBridge& bridge, const DdsSettings& settings);

}  // namespace hitch::dds
