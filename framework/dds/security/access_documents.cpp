#include "framework/dds/security/access_documents.hpp"

#include <fmt/core.h>

namespace hitch::dds::security {

namespace {

// The topic names of framework/dds/hitch-dds.yaml and framework/dds/topics.hpp.
constexpr const char* kControlCommand = "hitch_control_command";
constexpr const char* kVehicleState = "hitch_vehicle_state";
constexpr const char* kPlanTractor = "hitch_plan_tractor";
constexpr const char* kPlanTrailer = "hitch_plan_trailer";
constexpr const char* kSupervisorStatus = "hitch_supervisor_status";  // the graph's
constexpr const char* kStandbyStatus = "hitch_standby_status";
constexpr const char* kHealthReport = "hitch_health_report";
constexpr const char* kEvent = "hitch_event";
constexpr const char* kOperatorCommand = "hitch_operator_command";
constexpr const char* kTrailerRequest = "hitch_distributed_request";
constexpr const char* kTrailerPlan = "hitch_distributed_trailer_plan";

std::vector<std::string> telemetry_topics() {
  return {kControlCommand, kVehicleState, kPlanTractor, kPlanTrailer, kSupervisorStatus, kStandbyStatus, kHealthReport, kEvent};
}

std::string topic_rule(const std::string& expression, const char* metadata, const char* data) {
  return fmt::format(
      "        <topic_rule>\n"
      "          <topic_expression>{}</topic_expression>\n"
      "          <enable_discovery_protection>true</enable_discovery_protection>\n"
      "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
      "          <enable_read_access_control>true</enable_read_access_control>\n"
      "          <enable_write_access_control>true</enable_write_access_control>\n"
      "          <metadata_protection_kind>{}</metadata_protection_kind>\n"
      "          <data_protection_kind>{}</data_protection_kind>\n"
      "        </topic_rule>\n",
      expression, metadata, data);
}

std::string topics_block(const char* kind, const std::vector<std::string>& topics, const std::vector<std::string>& partitions) {
  if (topics.empty()) return "";
  std::string block = fmt::format("        <{}>\n          <topics>\n", kind);
  for (const std::string& topic : topics) block += fmt::format("            <topic>{}</topic>\n", topic);
  // Without a partition list a reader or writer inside a partition falls to the default rule.
  block += "          </topics>\n          <partitions>";
  for (const std::string& partition : partitions) block += fmt::format("<partition>{}</partition>", partition);
  block += fmt::format("</partitions>\n        </{}>\n", kind);
  return block;
}

}  // namespace

bool parse_protection(const std::string& text, Protection& out) noexcept {
  if (text == "sign") {
    out = Protection::kSign;
    return true;
  }
  if (text == "encrypt") {
    out = Protection::kEncrypt;
    return true;
  }
  return false;
}

const char* protection_name(Protection protection) noexcept {
  return protection == Protection::kSign ? "sign" : "encrypt";
}

const std::vector<std::string>& process_roles() {
  static const std::vector<std::string> roles = {"graph", "standby", "tractor", "trailer", "monitor", "bridge", "hil"};
  return roles;
}

namespace {

TopicGrant role_topics(const std::string& role) {
  if (role == "graph") {
    // The controller graph: the only writer of commands, state, plans and the graph's status.
    return {{kControlCommand, kVehicleState, kPlanTractor, kPlanTrailer, kSupervisorStatus, kHealthReport, kEvent},
            {kOperatorCommand}, {}, {}};
  }
  if (role == "standby") {
    // The standby supervisor watches the controller's commands, takes operator commands and
    // is the only writer of its own status.
    return {{kStandbyStatus, kEvent}, {kControlCommand, kOperatorCommand}, {}, {}};
  }
  if (role == "tractor") {
    return {{kTrailerRequest, kPlanTractor, kHealthReport, kEvent}, {kTrailerPlan, kPlanTrailer}, {}, {}};
  }
  if (role == "trailer") {
    return {{kTrailerPlan, kPlanTrailer, kHealthReport, kEvent}, {kTrailerRequest, kPlanTractor}, {}, {}};
  }
  if (role == "monitor" || role == "bridge" || role == "hil") return {{}, telemetry_topics(), {}, {}};
  return {};
}

}  // namespace

TopicGrant role_grant(const std::string& role, const std::string& partition) {
  TopicGrant grant = role_topics(role);
  grant.publish_partitions = {partition};
  grant.subscribe_partitions = {partition};
  return grant;
}

TopicGrant operator_grant(const std::string& name, const std::string& partition) {
  // The deployment's partition as well, because a writer's partitions must all be granted.
  return {{kOperatorCommand}, {kEvent, kSupervisorStatus, kStandbyStatus}, {partition, partition + ".operator." + name}, {partition}};
}

std::string subject_name(const std::string& vehicle, const std::string& unit, const std::string& name) {
  return "CN=" + name + ",OU=" + unit + ",O=" + vehicle;
}

std::string governance_xml(Protection protection) {
  const bool encrypt = protection == Protection::kEncrypt;
  const char* strong = encrypt ? "ENCRYPT" : "SIGN";
  std::string rules;
  // Topics whose content moves the vehicle or carries its plan.
  for (const char* topic : {kControlCommand, kOperatorCommand, kPlanTractor, kPlanTrailer, kTrailerRequest, kTrailerPlan}) {
    rules += topic_rule(topic, strong, strong);
  }
  // Every other topic, present and future: signed, readable and writable only as granted.
  rules += topic_rule("*", "SIGN", "SIGN");
  return fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<!-- hitch governance ({} protection), signed by the vehicle's permissions CA -->\n"
      "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
      "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
      "  <domain_access_rules>\n"
      "    <domain_rule>\n"
      "      <domains><id_range><min>0</min><max>230</max></id_range></domains>\n"
      "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
      "      <enable_join_access_control>true</enable_join_access_control>\n"
      "      <discovery_protection_kind>{}</discovery_protection_kind>\n"
      "      <liveliness_protection_kind>{}</liveliness_protection_kind>\n"
      "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
      "      <topic_access_rules>\n{}"
      "      </topic_access_rules>\n"
      "    </domain_rule>\n"
      "  </domain_access_rules>\n"
      "</dds>\n",
      protection_name(protection), strong, strong, rules);
}

std::string permissions_xml(const std::string& identity, const std::string& subject, const std::string& not_before,
                            const std::string& not_after, const TopicGrant& grant) {
  const bool revoked = grant.publish.empty() && grant.subscribe.empty();
  const std::string rule =
      revoked ? "      <deny_rule>\n        <domains><id_range><min>0</min><max>230</max></id_range></domains>\n" +
                    topics_block("publish", {"*"}, {"*"}) + topics_block("subscribe", {"*"}, {"*"}) + "      </deny_rule>\n"
              : "      <allow_rule>\n        <domains><id_range><min>0</min><max>230</max></id_range></domains>\n" +
                    topics_block("publish", grant.publish, grant.publish_partitions) +
                    topics_block("subscribe", grant.subscribe, grant.subscribe_partitions) +
                    "      </allow_rule>\n";
  return fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<!-- hitch permissions of {}, signed by the vehicle's permissions CA -->\n"
      "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
      "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
      "  <permissions>\n"
      "    <grant name=\"{}\">\n"
      "      <subject_name>{}</subject_name>\n"
      "      <validity><not_before>{}</not_before><not_after>{}</not_after></validity>\n"
      "{}"
      "      <default>DENY</default>\n"
      "    </grant>\n"
      "  </permissions>\n"
      "</dds>\n",
      identity, identity, subject, not_before, not_after, rule);
}

}  // namespace hitch::dds::security
