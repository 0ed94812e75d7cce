#include "app/vehicle_graph/graph_deployment.hpp"

#include <cstdlib>
#include <numbers>

#include "contracts/path/paper_path.hpp"
#include "contracts/controller_set.hpp"

namespace hitch::vehicle_graph {
namespace {

int line_of(const YAML::Node& node) { return node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

// The node a key path such as "dds.publish[2].qos" names below `section` ("dds"), for its line.
YAML::Node node_at(YAML::Node section, const std::string& path) {
  YAML::Node node = section;
  std::size_t i = path.find('.');
  while (i != std::string::npos && i + 1 < path.size()) {
    std::size_t end = path.find_first_of(".[", i + 1);
    const std::string key = path.substr(i + 1, end == std::string::npos ? std::string::npos : end - i - 1);
    if (!node.IsMap() || !node[key]) return node;
    node = node[key];
    while (end != std::string::npos && path[end] == '[') {
      const std::size_t close = path.find(']', end);
      const auto index = static_cast<std::size_t>(std::strtoul(path.c_str() + end + 1, nullptr, 10));
      if (close == std::string::npos || !node.IsSequence() || index >= node.size()) return node;
      node = node[index];
      end = path.find_first_of(".[", close + 1);
      if (end != std::string::npos && path[end] == '[') continue;
    }
    i = end;
  }
  return node;
}

// Splits "key: message" (after an optional "line N: ") into its parts.
config::ValidationError section_error(const std::string& file, const YAML::Node& section, const std::string& text) {
  config::ValidationError e{file, 0, "", text};
  std::string rest = text;
  if (rest.rfind("line ", 0) == 0) {
    e.line = std::atoi(rest.c_str() + 5);
    rest = rest.substr(rest.find(": ") + 2);
  }
  const std::size_t colon = rest.find(": ");
  if (colon != std::string::npos) {
    e.key = rest.substr(0, colon);
    e.message = rest.substr(colon + 2);
  } else {
    e.message = rest;
  }
  if (e.line == 0) e.line = line_of(node_at(section, e.key));
  return e;
}

void read_mission(const YAML::Node& m, const std::string& file, Mission& out, std::vector<config::ValidationError>& errors) {
  auto fail = [&](const YAML::Node& node, const std::string& key, const std::string& message) {
    errors.push_back({file, line_of(node), key, message});
  };
  out.speed_mps = m["speed_mps"].as<double>();
  out.corridor_m = m["corridor_m"].as<double>();
  out.controller = contracts::parse_tracking_set(m["controller"].as<std::string>())
                       .value_or(contracts::TrackingSet::kCooperative);
  out.reference = m["reference"].as<std::string>() == "lookahead" ? reference::ReferenceMode::kLookahead
                                                                   : reference::ReferenceMode::kPreview;
  const YAML::Node path = m["path"];
  const bool preset = path["preset"].IsDefined();
  const YAML::Node segments = path["segments"];
  if (preset == segments.IsDefined()) {
    fail(path, "mission.path", "give either preset: paper or segments");
    return;
  }
  if (preset) {
    if (!path["preset"].IsScalar() || path["preset"].Scalar() != "paper") {
      fail(path["preset"], "mission.path.preset", "the only preset is paper");
    }
    out.segments.assign(reference::kPaperSegments.begin(), reference::kPaperSegments.end());
    return;
  }
  if (const YAML::Node start = path["start"]; start.IsMap()) {
    out.start.x_m = start["x_m"] ? start["x_m"].as<double>() : 0.0;
    out.start.y_m = start["y_m"] ? start["y_m"].as<double>() : 0.0;
    out.start.heading_rad = (start["heading_deg"] ? start["heading_deg"].as<double>() : 0.0) * std::numbers::pi / 180.0;
  }
  if (!segments.IsSequence() || segments.size() == 0) {
    fail(segments, "mission.path.segments", "must be a non-empty list of {line: {length_m}} or {arc: {radius_m, angle_deg}}");
    return;
  }
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const YAML::Node s = segments[i];
    const std::string key = "mission.path.segments[" + std::to_string(i) + "]";
    if (s.IsMap() && s.size() == 1 && s["line"] && s["line"]["length_m"]) {
      out.segments.push_back(reference::SegmentSpec::line(s["line"]["length_m"].as<double>()));
    } else if (s.IsMap() && s.size() == 1 && s["arc"] && s["arc"]["radius_m"] && s["arc"]["angle_deg"]) {
      out.segments.push_back(reference::SegmentSpec::arc(s["arc"]["radius_m"].as<double>(), s["arc"]["angle_deg"].as<double>()));
    } else {
      fail(s, key, "must hold exactly one of line {length_m} or arc {radius_m, angle_deg}");
    }
  }
  if (errors.empty()) {
    if (const auto problem = reference::Path::validate(out.start, out.segments)) fail(segments, "mission.path.segments", *problem);
  }
}

GraphDeploymentLoad finish(rt::DeploymentResult loaded, const std::string& file, const std::string& io_base) {
  GraphDeploymentLoad result;
  if (!loaded.deployment) {
    result.errors = std::move(loaded.errors);
    return result;
  }
  GraphDeployment g;
  g.runtime = std::move(*loaded.deployment);
  auto& errors = result.errors;
  const char* sections[] = {"io", "dds", "mission"};
  const YAML::Node nodes[] = {g.runtime.io, g.runtime.dds, g.runtime.mission};
  for (int i = 0; i < 3; ++i) {
    if (!nodes[i].IsDefined()) errors.push_back({file, 0, sections[i], "missing: the vehicle graph needs io, dds and mission"});
  }
  if (!errors.empty()) return result;
  try {
    std::string error;
    if (!vehicle_io::parse_vehicle_io_settings(g.runtime.io, g.io, error)) {
      errors.push_back(section_error(file, g.runtime.io, error));
    }
    if (auto dds = dds::parse_dds_settings(g.runtime.dds, error)) {
      g.dds = std::move(*dds);
    } else {
      errors.push_back(section_error(file, g.runtime.dds, error));
    }
    read_mission(g.runtime.mission, file, g.mission, errors);
  } catch (const YAML::Exception& failure) {
    errors.push_back({file, failure.mark.line >= 0 ? failure.mark.line + 1 : 0, "", failure.what()});
  }
  if (!errors.empty()) return result;
  g.io.gps.tractor.device_path = resolve_io_path(io_base, g.io.gps.tractor.device_path);
  g.io.gps.trailer.device_path = resolve_io_path(io_base, g.io.gps.trailer.device_path);
  if (g.io.can.backend == vehicle_io::CanBackend::kUserspace) {
    g.io.can.socket_path = resolve_io_path(io_base, g.io.can.socket_path);
  }
  result.deployment = std::move(g);
  return result;
}

}  // namespace

std::string resolve_io_path(const std::string& base, const std::string& relative) {
  if (base.empty() || relative.empty() || relative.front() == '/') return relative;
  return base.back() == '/' ? base + relative : base + "/" + relative;
}

GraphDeploymentLoad load_graph_deployment(const std::string& path, const std::string& io_base) {
  return finish(rt::load_deployment(path), path, io_base);
}

GraphDeploymentLoad parse_graph_deployment(const std::string& yaml_text, const std::string& file_name,
                                           const std::string& io_base) {
  return finish(rt::parse_deployment(yaml_text, file_name), file_name, io_base);
}

}  // namespace hitch::vehicle_graph
