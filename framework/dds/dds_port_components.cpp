#include "framework/dds/dds_port_components.hpp"

namespace hitch::dds {

namespace {

template <typename T>
void add_pair(rt::ComponentRegistry& registry, const std::string& type_name, DdsBridge& bridge, const DdsSettings& settings) {
  registry.add("dds_publish_" + type_name, [&bridge, &settings] {
    return std::make_unique<DdsPublishComponent<T>>(bridge, settings);
  });
  registry.add("dds_subscribe_" + type_name, [&bridge, &settings] {
    return std::make_unique<DdsSubscribeComponent<T>>(bridge, settings);
  });
}

}  // namespace

void register_dds_components(rt::ComponentRegistry& registry, DdsBridge& bridge, const DdsSettings& settings) {
  add_pair<hitch_msg_VehicleState>(registry, "vehicle_state", bridge, settings);
  add_pair<hitch_msg_ControlCommand>(registry, "control_command", bridge, settings);
  add_pair<hitch_msg_Plan>(registry, "plan", bridge, settings);
  add_pair<hitch_msg_SupervisorStatus>(registry, "supervisor_status", bridge, settings);
  add_pair<hitch_msg_HealthReport>(registry, "health_report", bridge, settings);
  add_pair<hitch_msg_Event>(registry, "event", bridge, settings);
  add_pair<hitch_msg_OperatorCommand>(registry, "operator_command", bridge, settings);
}

}  // namespace hitch::dds
