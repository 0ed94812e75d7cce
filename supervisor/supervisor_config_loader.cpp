#include "supervisor/supervisor_config_loader.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "contracts/controller_set.hpp"
#include "framework/config/schema_validator.hpp"
#include "supervisor/supervisor_schema.hpp"

namespace hitch::supervisor {
namespace {

// The schema checked types, ranges and names; these read what is present and keep the
// defaults of supervisor_config.hpp for the rest.
void read(const YAML::Node& node, const char* key, double& value) {
  if (node[key]) value = node[key].as<double>();
}
void read(const YAML::Node& node, const char* key, int& value) {
  if (node[key]) value = node[key].as<int>();
}
void read(const YAML::Node& node, const char* key, bool& value) {
  if (node[key]) value = node[key].as<bool>();
}
void read(const YAML::Node& node, const char* key, std::string& value) {
  if (node[key]) value = node[key].as<std::string>();
}
void read(const YAML::Node& node, const char* key, FaultAction& value) {
  if (node[key]) parse_fault_action(node[key].as<std::string>().c_str(), value);
}

void read(const YAML::Node& node, FaultResponse& r) {
  read(node, "action", r.action);
  read(node, "ride_through_s", r.ride_through_s);
  read(node, "then", r.then);
  read(node, "latching", r.latching);
  read(node, "hold_s", r.hold_s);
  read(node, "speed_limit_mps", r.speed_limit_mps);
}

// The schema names the allowed values; these defaults are never reached for a validated file.
Mode parse_mode(const std::string& name) {
  return contracts::tracking_mode(contracts::parse_tracking_set(name).value_or(contracts::TrackingSet::kCooperative));
}

FixRank parse_rank(const std::string& name) { return contracts::parse_fix_rank(name).value_or(FixRank::kRtkFixed); }

void read_config(const YAML::Node& root, SupervisorConfig& c) {
  if (root["nominal_mode"]) c.nominal_mode = parse_mode(root["nominal_mode"].as<std::string>());
  read(root, "nominal_speed_limit_mps", c.nominal_speed_limit_mps);
  read(root, "decentralized_speed_limit_mps", c.decentralized_speed_limit_mps);
  read(root, "hold_s", c.hold_s);
  read(root, "resume_required", c.resume_required);
  read(root, "measurement_filter_s", c.measurement_filter_s);
  if (const YAML::Node n = root["gps"]) {
    read(n, "dropout_s", c.gps.dropout_s);
    read(n, "lost_s", c.gps.lost_s);
    if (n["min_quality"]) c.gps.min_quality = parse_rank(n["min_quality"].as<std::string>());
    read(n, "degraded_s", c.gps.degraded_s);
    read(n, "max_position_drms_m", c.gps.max_position_drms_m);
  }
  if (const YAML::Node n = root["estimator"]) {
    read(n, "max_bad_s", c.estimator.max_bad_s);
    read(n, "initialization_s", c.estimator.initialization_s);
    read(n, "heartbeat_timeout_s", c.estimator.heartbeat_timeout_s);
  }
  if (const YAML::Node n = root["solver"]) {
    read(n, "window_samples", c.solver.window_samples);
    read(n, "overruns_in_window", c.solver.overruns_in_window);
    read(n, "mild_failures_in_window", c.solver.mild_failures_in_window);
  }
  if (const YAML::Node n = root["constraints"]) {
    read(n, "tractor_steering_bound_rad", c.constraints.steering_bound_rad[0]);
    read(n, "trailer_steering_bound_rad", c.constraints.steering_bound_rad[1]);
    read(n, "jackknife_limit_rad", c.constraints.jackknife_limit_rad);
    read(n, "overspeed_margin_mps", c.constraints.overspeed_margin_mps);
    read(n, "overspeed_s", c.constraints.overspeed_s);
    read(n, "command_margin_rad", c.constraints.command_margin_rad);
  }
  if (const YAML::Node n = root["actuator"]) {
    read(n, "response_lag_s", c.actuator.response_lag_s);
    read(n, "tractor_rate_rad_per_s", c.actuator.rate_rad_per_s[0]);
    read(n, "trailer_rate_rad_per_s", c.actuator.rate_rad_per_s[1]);
    read(n, "rate_lag_s", c.actuator.rate_lag_s);
    read(n, "allowance_rad", c.actuator.allowance_rad);
    read(n, "alarm_rad_s", c.actuator.alarm_rad_s);
    read(n, "timing_s", c.actuator.timing_s);
    read(n, "noise_floor_rad", c.actuator.noise_floor_rad);
    read(n, "noise_allowance", c.actuator.noise_allowance);
    read(n, "node_fault_s", c.actuator.node_fault_s);
    read(n, "fresh_age_s", c.actuator.fresh_age_s);
    read(n, "feedback_max_age_s", c.actuator.feedback_max_age_s);
  }
  if (const YAML::Node n = root["tracking"]) {
    read(n, "warning_m", c.tracking.warning_m);
    read(n, "corridor_m", c.tracking.corridor_m);
  }
  if (const YAML::Node n = root["stuck_sensor"]) {
    StuckSensorMonitorConfig& s = c.stuck_sensor;
    if (n["hitch_geometry"]) {
      s.hitch_geometry =
          n["hitch_geometry"].as<std::string>() == "paper_model" ? HitchGeometry::kPaperModel : HitchGeometry::kDrawbar;
    }
    read(n, "hitch_residual_rad", s.hitch_residual_rad);
    read(n, "speed_residual_mps", s.speed_residual_mps);
    read(n, "speed_residual_ratio", s.speed_residual_ratio);
    read(n, "residual_s", s.residual_s);
    read(n, "ground_speed_window_s", s.ground_speed_window_s);
    read(n, "frozen_min_s", s.frozen_min_s);
    read(n, "frozen_angle_rad", s.frozen_angle_rad);
    read(n, "frozen_speed_mps", s.frozen_speed_mps);
    read(n, "frozen_model_angle_rad", s.frozen_model_angle_rad);
    read(n, "frozen_model_min_s", s.frozen_model_min_s);
    read(n, "trailer_length_m", s.trailer_length_m);
    read(n, "drawbar_length_m", s.drawbar_length_m);
  }
  if (const YAML::Node n = root["restart"]) {
    read(n, "max_restarts", c.restart.max_restarts);
    read(n, "window_s", c.restart.window_s);
  }
  if (const YAML::Node n = root["health"]) {
    read(n, "watchdog_margin_s", c.health.watchdog_margin_s);
    if (const YAML::Node list = n["components"]) {
      c.health.components.clear();
      for (const YAML::Node& item : list) {
        HealthComponentConfig component;
        read(item, "name", component.name);
        read(item, "period_s", component.period_s);
        read(item, "max_input_age_s", component.max_input_age_s);
        read(item, "action", component.action);
        c.health.components.push_back(component);
      }
    }
  }
  if (const YAML::Node n = root["can"]) {
    read(n, "required", c.can.required);
    read(n, "corrupt_failures", c.can.corrupt_failures);
    read(n, "corrupt_window_s", c.can.corrupt_window_s);
    read(n, "refused_send_streak", c.can.refused_send_streak);
    if (const YAML::Node list = n["messages"]) {
      c.can.messages.clear();
      for (const YAML::Node& item : list) {
        CanMessageConfig message;
        read(item, "name", message.name);
        read(item, "max_age_s", message.max_age_s);
        read(item, "action", message.action);
        c.can.messages.push_back(message);
      }
    }
  }
  if (const YAML::Node n = root["safe_stop"]) {
    read(n, "decel_mps2", c.safe_stop.decel_mps2);
    read(n, "emergency_decel_mps2", c.safe_stop.emergency_decel_mps2);
    read(n, "standstill_mps", c.safe_stop.standstill_mps);
    read(n, "lookahead_m", c.safe_stop.lookahead_m);
    read(n, "min_lookahead_m", c.safe_stop.min_lookahead_m);
    read(n, "tractor_wheelbase_m", c.safe_stop.tractor_wheelbase_m);
  }
  if (const YAML::Node n = root["faults"]) {
    for (const auto& entry : n) {
      Fault fault{};
      if (!parse_fault(entry.first.as<std::string>().c_str(), fault)) continue;  // the schema rejected it
      FaultPolicy& policy = c.faults[static_cast<std::size_t>(index_of(fault))];
      read(entry.second, policy);
      for (const auto& subject : entry.second["subjects"]) {
        const std::string name = subject.first.as<std::string>();
        FaultResponse response = policy.for_subject(name.c_str());
        read(subject.second, response);
        bool found = false;
        for (SubjectPolicy& s : policy.subjects) {
          if (s.subject == name) {
            s.response = response;
            found = true;
          }
        }
        if (!found) policy.subjects.push_back({name, response});
      }
    }
  }
}

const config::SchemaValidator& validator() {
  static const config::SchemaValidator instance(YAML::Load(kSupervisorSchemaJson));
  return instance;
}

int line_of(const YAML::Node& node) { return node.Mark().line < 0 ? 0 : node.Mark().line + 1; }

// The line of the deepest node present on the dotted key a message starts with
// ("faults.nan.hold_s: ..."); `line` (the parent's) when the next part is not there.
int line_of_key(const YAML::Node& node, const std::string& key, std::size_t begin, int line) {
  if (begin > key.size() || !node.IsMap()) return line;
  const std::size_t end = std::min(key.find('.', begin), key.size());
  const std::string part = key.substr(begin, end - begin);
  for (const auto& entry : node) {
    if (entry.first.Scalar() == part) return line_of_key(entry.second, key, end + 1, line_of(entry.first));
  }
  return line;
}

int line_of_key(const YAML::Node& root, const std::string& message) {
  return line_of_key(root, message.substr(0, message.find(':')), 0, line_of(root));
}

}  // namespace

const char* supervisor_schema_json() noexcept { return kSupervisorSchemaJson; }

bool load_supervisor_config_node(YAML::Node node, const std::string& file, SupervisorConfig& config,
                                 std::string& error) {
  if (!node || node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
  const std::vector<config::ValidationError> errors = validator().validate(node, file);
  if (!errors.empty()) {
    error = config::join_errors(errors);
    return false;
  }
  SupervisorConfig loaded;
  try {
    read_config(node, loaded);
  } catch (const YAML::Exception& e) {
    error = file + ":" + std::to_string(e.mark.line < 0 ? line_of(node) : e.mark.line + 1) + ": " + e.msg;
    return false;
  }
  // Relations the schema cannot express (lost after dropout, corridor after warning, a policy
  // beyond the availability contract, ...), at the line of the key they name when it is there.
  const std::string invalid = loaded.validate();
  if (!invalid.empty()) {
    error = file + ":" + std::to_string(line_of_key(node, invalid)) + ": " + invalid;
    return false;
  }
  config = loaded;
  return true;
}

bool load_supervisor_config_string(const std::string& yaml, const std::string& file_name, SupervisorConfig& config,
                                   std::string& error) {
  YAML::Node node;
  try {
    node = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    error = file_name + ":" + std::to_string(e.mark.line < 0 ? 0 : e.mark.line + 1) + ": YAML syntax: " + e.msg;
    return false;
  }
  return load_supervisor_config_node(node, file_name, config, error);
}

bool load_supervisor_config_file(const std::string& path, SupervisorConfig& config, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  std::stringstream text;
  text << in.rdbuf();
  return load_supervisor_config_string(text.str(), path, config, error);
}

}  // namespace hitch::supervisor
