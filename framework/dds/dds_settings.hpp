#pragma once
// The `dds` section of a deployment: which domain and partition, the QoS profiles by name,
// and which ports the bridge publishes or subscribes, on which topic, with which profile.
//
//   dds:
//     domain_id: 0
//     partition: hitch
//     security_dir: /etc/hitch/security   # optional: DDS Security on (docs/security.md)
//     qos:
//       command: {reliability: reliable, depth: 1, deadline_s: 0.3, liveliness: automatic, lease_s: 0.3}
//     publish:
//       - {port: controller.command, topic: hitch_control_command, qos: command}
//     subscribe:
//       - {port: supervisor.operator, topic: hitch_operator_command, qos: command}
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "framework/dds/qos_profile.hpp"

namespace hitch::dds {

struct PortBinding {
  std::string port;   // component.port in the deployment
  std::string topic;  // DDS topic name
  std::string qos;    // name of a profile in DdsSettings::qos
};

struct DdsSettings {
  std::uint32_t domain_id = 0;
  std::string partition = "hitch";
  // The vehicle's DDS Security directory (`hitch security init`); each process opens its
  // participant with the identity of its role in it (DIR/graph, DIR/standby, DIR/operator-NAME).
  // Empty: HITCH_DDS_SECURITY_DIR if set, otherwise no security.
  std::string security_dir;
  std::map<std::string, QosProfile> qos;
  std::vector<PortBinding> publish;
  std::vector<PortBinding> subscribe;

  const PortBinding* find_publish(const std::string& port) const noexcept;
  const PortBinding* find_subscribe(const std::string& port) const noexcept;
  // The profile a binding names (parse_dds_settings checked that it exists).
  const QosProfile& profile(const PortBinding& binding) const { return qos.at(binding.qos); }
};

// Parses the `dds` map (the node under the key, not the whole file). Errors read
// "dds.<path>: message"; every binding's profile must exist and ports must be unique.
std::optional<DdsSettings> parse_dds_settings(const YAML::Node& node, std::string& error);
// Loads FILE and parses its top-level `dds` key.
std::optional<DdsSettings> load_dds_settings(const std::string& path, std::string& error);

}  // namespace hitch::dds
