#include "framework/dds/dds_settings.hpp"

#include <set>

namespace hitch::dds {

namespace {

bool parse_bindings(const YAML::Node& node, const std::string& where, const DdsSettings& settings,
                    std::set<std::string>& ports, std::vector<PortBinding>& out, std::string& error) {
  if (!node) return true;
  if (!node.IsSequence()) {
    error = where + ": must be a list";
    return false;
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    const YAML::Node entry = node[i];
    if (!entry.IsMap() || !entry["port"] || !entry["topic"] || !entry["qos"] || entry.size() != 3) {
      error = at + ": needs exactly port, topic and qos";
      return false;
    }
    PortBinding binding{entry["port"].as<std::string>(), entry["topic"].as<std::string>(), entry["qos"].as<std::string>()};
    if (settings.qos.count(binding.qos) == 0) {
      error = at + ".qos: no profile named '" + binding.qos + "'";
      return false;
    }
    if (binding.topic.empty() || binding.port.empty()) {
      error = at + ": port and topic must not be empty";
      return false;
    }
    if (!ports.insert(where + ":" + binding.port).second) {
      error = at + ".port: '" + binding.port + "' is bound twice";
      return false;
    }
    out.push_back(std::move(binding));
  }
  return true;
}

}  // namespace

const PortBinding* DdsSettings::find_publish(const std::string& port) const noexcept {
  for (const PortBinding& binding : publish) {
    if (binding.port == port) return &binding;
  }
  return nullptr;
}

const PortBinding* DdsSettings::find_subscribe(const std::string& port) const noexcept {
  for (const PortBinding& binding : subscribe) {
    if (binding.port == port) return &binding;
  }
  return nullptr;
}

std::optional<DdsSettings> parse_dds_settings(const YAML::Node& node, std::string& error) {
  try {
    if (!node.IsMap()) {
      error = "dds: must be a map";
      return std::nullopt;
    }
    static const std::set<std::string> known = {"domain_id", "partition", "security_dir", "qos", "publish", "subscribe"};
    for (const auto& entry : node) {
      if (known.count(entry.first.as<std::string>()) == 0) {
        error = "dds." + entry.first.as<std::string>() + ": unknown key";
        return std::nullopt;
      }
    }
    DdsSettings settings;
    if (node["domain_id"]) {
      int domain = -1;
      if (!YAML::convert<int>::decode(node["domain_id"], domain) || domain < 0 || domain > 230) {
        error = "dds.domain_id: must be an integer in [0, 230]";
        return std::nullopt;
      }
      settings.domain_id = static_cast<std::uint32_t>(domain);
    }
    if (node["partition"]) settings.partition = node["partition"].as<std::string>();
    if (node["security_dir"]) {
      settings.security_dir = node["security_dir"].as<std::string>();
      if (settings.security_dir.empty()) {
        error = "dds.security_dir: must not be empty (leave the key out to run without DDS Security)";
        return std::nullopt;
      }
    }
    if (node["qos"]) {
      if (!node["qos"].IsMap()) {
        error = "dds.qos: must be a map of profiles";
        return std::nullopt;
      }
      for (const auto& entry : node["qos"]) {
        const std::string name = entry.first.as<std::string>();
        QosProfile profile;
        if (!parse_qos_profile(entry.second, name, profile, error)) {
          error = "dds." + error;
          return std::nullopt;
        }
        settings.qos[name] = profile;
      }
    }
    std::set<std::string> ports;
    if (!parse_bindings(node["publish"], "dds.publish", settings, ports, settings.publish, error) ||
        !parse_bindings(node["subscribe"], "dds.subscribe", settings, ports, settings.subscribe, error)) {
      return std::nullopt;
    }
    return settings;
  } catch (const YAML::Exception& failure) {
    error = std::string("dds: ") + failure.what();
    return std::nullopt;
  }
}

std::optional<DdsSettings> load_dds_settings(const std::string& path, std::string& error) {
  try {
    const YAML::Node file = YAML::LoadFile(path);
    if (!file["dds"]) {
      error = path + ": no 'dds' section";
      return std::nullopt;
    }
    auto settings = parse_dds_settings(file["dds"], error);
    if (!settings) error = path + ": " + error;
    return settings;
  } catch (const YAML::Exception& failure) {
    error = path + ": " + failure.what();
    return std::nullopt;
  }
}

}  // namespace hitch::dds
