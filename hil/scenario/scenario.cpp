#include "hil/scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "contracts/path/paper_path.hpp"
#include "framework/config/schema_validator.hpp"
#include "hil/scenario/fault_reader.hpp"
#include "hil/scenario/scenario_schema.hpp"
#include "hil/scenario/supervisor_config_schema.hpp"

namespace hitch::hil {
namespace {

// yaml-cpp throws on the type query of a missing key's node; these ask IsDefined first.
bool is_map(const YAML::Node& node) { return node.IsDefined() && node.IsMap(); }
bool is_sequence(const YAML::Node& node) { return node.IsDefined() && node.IsSequence(); }

const config::SchemaValidator& validator() {
  static const config::SchemaValidator instance(YAML::Load(kScenarioSchemaJson));
  return instance;
}

const config::SchemaValidator& supervisor_config_validator() {
  static const config::SchemaValidator instance(YAML::Load(kSupervisorConfigSchemaJson));
  return instance;
}

double number_or(const YAML::Node& map, const char* key, double fallback) {
  const YAML::Node value = map[key];
  return value.IsDefined() && !value.IsNull() ? value.as<double>() : fallback;
}

std::optional<double> optional_number(const YAML::Node& map, const char* key) {
  const YAML::Node value = map[key];
  if (!value.IsDefined() || value.IsNull()) return std::nullopt;
  return value.as<double>();
}

// Reads the document the schema has accepted, checking what the schema cannot express.
class ScenarioReader {
 public:
  ScenarioReader(const YAML::Node& root, const std::string& file) : root_(root), file_(file) {}

  ScenarioLoad read() {
    Scenario s;
    s.file = file_;
    s.name = root_["name"].as<std::string>();
    s.seed = static_cast<std::uint64_t>(root_["seed"].IsDefined() ? root_["seed"].as<long long>() : 1);
    s.speed_mps = number_or(root_, "speed_mps", 1.0);
    if (const YAML::Node start = root_["start_utc"]; start.IsDefined()) {
      const auto parsed = parse_start_utc(start.as<std::string>());
      if (parsed) {
        s.start_utc_unix_s = *parsed;
      } else {
        fail(start, "start_utc", "must be a UTC time YYYY-MM-DDTHH:MM:SSZ, a real day in 1980 ... 2079");
      }
    }
    s.duration_s = optional_number(root_, "duration_s");
    s.settle_s = number_or(root_, "settle_s", 5.0);
    read_path(s);
    read_modes(s);
    read_initial(s);
    read_plant(s);
    check_reachable_speed(s);
    if (const YAML::Node supervisor = root_["supervisor"]; is_map(supervisor)) {
      s.corridor_m = number_or(supervisor, "corridor_m", 1.0);
      if (const YAML::Node config = supervisor["config"]; config.IsDefined()) {
        // Kept as written (the validator fills defaults into the node it checks; a clone has
        // no line marks) and in the document (its marks give the vehicle's parse its lines).
        s.supervisor_config = YAML::Clone(config);
        s.supervisor_config_in_file = config;
        if (const auto errors = supervisor_config_validator().validate(config, file_); !errors.empty()) {
          fail(config, "supervisor.config", config::join_errors(errors));
        }
      }
    }
    read_faults(root_["faults"], file_, s.controller, s.faults, errors_);
    if (s.duration_s && s.settle_s >= *s.duration_s) {
      fail(root_["settle_s"], "settle_s", "must be less than duration_s");
    }
    ScenarioLoad out;
    out.errors = std::move(errors_);
    if (out.errors.empty()) out.scenario = std::move(s);
    return out;
  }

 private:
  void fail(const YAML::Node& node, std::string key, std::string message) {
    errors_.push_back({file_, line_of(node), std::move(key), std::move(message)});
  }

  void read_path(Scenario& s) {
    const YAML::Node path = root_["path"];
    const bool preset = is_map(path) && path["preset"].IsDefined();
    const bool explicit_segments = is_map(path) && path["segments"].IsDefined();
    if (!path.IsDefined() || (preset && !explicit_segments)) {
      s.segments.assign(reference::kPaperSegments.begin(), reference::kPaperSegments.end());
      if (is_map(path) && path["start"].IsDefined()) {
        fail(path["start"], "path.start", "the preset paper starts at (0, 0) heading east; give segments to move it");
      }
      return;
    }
    if (preset && explicit_segments) {
      fail(path["segments"], "path.segments", "give either preset or segments, not both");
      return;
    }
    if (!explicit_segments) {
      fail(path, "path", "needs preset or segments");
      return;
    }
    if (const YAML::Node start = path["start"]; is_map(start)) {
      s.path_start.x_m = number_or(start, "x_m", 0.0);
      s.path_start.y_m = number_or(start, "y_m", 0.0);
      s.path_start.heading_rad = number_or(start, "heading_deg", 0.0) * std::numbers::pi / 180.0;
    }
    const YAML::Node segments = path["segments"];
    const double min_radius_m = reference::tractor_min_turn_radius_m();
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const YAML::Node segment = segments[i];
      const std::string key = "path.segments[" + std::to_string(i) + "]";
      if (!is_map(segment) || segment.size() != 1) {
        fail(segment, key, "must hold exactly one of line or arc");
        continue;
      }
      if (const YAML::Node line = segment["line"]; is_map(line)) {
        s.segments.push_back(reference::SegmentSpec::line(line["length_m"].as<double>()));
      } else if (const YAML::Node arc = segment["arc"]; is_map(arc)) {
        const double radius_m = arc["radius_m"].as<double>();
        const double angle_deg = arc["angle_deg"].as<double>();
        if (radius_m < min_radius_m) {
          std::ostringstream message;
          message << "radius " << radius_m << " m is below the tractor's turning limit " << min_radius_m
                  << " m (1.4 m / tan 35 deg)";
          fail(arc["radius_m"], key + ".arc.radius_m", message.str());
        }
        if (angle_deg == 0.0) fail(arc["angle_deg"], key + ".arc.angle_deg", "must not be 0");
        s.segments.push_back(reference::SegmentSpec::arc(radius_m, angle_deg));
      }
    }
    if (errors_.empty()) {
      if (const auto problem = reference::Path::validate(s.path_start, s.segments)) {
        fail(segments, "path.segments", *problem);
      }
    }
  }

  void read_modes(Scenario& s) {
    if (const YAML::Node c = root_["controller"]; c.IsDefined()) {
      s.controller = contracts::parse_tracking_set(c.as<std::string>()).value_or(ControllerKind::kCooperative);
    }
    if (const YAML::Node r = root_["reference"]; r.IsDefined()) {
      s.reference = r.as<std::string>() == "lookahead" ? contracts::ReferenceMode::kLookahead
                                                       : contracts::ReferenceMode::kPreview;
    }
    if (const YAML::Node m = root_["cooperative_tractor_model"]; m.IsDefined()) {
      s.cooperative_tractor_coupled = m.as<std::string>() == "coupled";
    }
  }

  void read_initial(Scenario& s) {
    if (const YAML::Node initial = root_["initial"]; is_map(initial)) {
      s.initial_lateral_offset_m = number_or(initial, "lateral_offset_m", 0.0);
      s.initial_heading_offset_deg = number_or(initial, "heading_offset_deg", 0.0);
    }
  }

  void read_plant(Scenario& s) {
    const YAML::Node plant = root_["plant"];
    if (!is_map(plant)) return;
    s.plant.mu = number_or(plant, "mu", 0.9);
    s.plant.kappa = number_or(plant, "kappa", 0.9);
    s.plant.eta = number_or(plant, "eta", 0.9);
    s.plant.gps_sigma_m = number_or(plant, "gps_sigma_m", 0.02);
    if (const YAML::Node model = plant["model"]; model.IsDefined()) s.plant.dynamic = model.as<std::string>() == "dynamic";
    s.plant.slope_deg = number_or(plant, "slope_deg", 0.0);
    s.plant.grade_deg = number_or(plant, "grade_deg", 0.0);
    read_plant_detail(plant, s.plant.detail);
    read_plant_dynamics(plant, s.plant.detail);
    const YAML::Node patches = plant["slip_patches"];
    if (!is_sequence(patches)) return;
    for (std::size_t i = 0; i < patches.size(); ++i) {
      const YAML::Node p = patches[i];
      const std::string key = "plant.slip_patches[" + std::to_string(i) + "]";
      SlipPatch patch;
      patch.from_m = p["from_m"].as<double>();
      patch.to_m = p["to_m"].as<double>();
      patch.mu = optional_number(p, "mu");
      patch.kappa = optional_number(p, "kappa");
      patch.eta = optional_number(p, "eta");
      patch.friction = optional_number(p, "friction");
      patch.stiffness_scale = optional_number(p, "stiffness_scale");
      if (patch.to_m <= patch.from_m) fail(p["to_m"], key + ".to_m", "must be greater than from_m");
      for (const auto& earlier : s.plant.slip_patches) {
        if (patch.from_m < earlier.to_m && earlier.from_m < patch.to_m) {
          fail(p["from_m"], key + ".from_m", "overlaps an earlier slip patch");
          break;
        }
      }
      s.plant.slip_patches.push_back(patch);
    }
  }

  void read_plant_dynamics(const YAML::Node& plant, PlantDetail& d) {
    if (const YAML::Node b = plant["dynamics"]; is_map(b)) {
      d.tractor_mass_kg = optional_number(b, "tractor_mass_kg");
      d.tractor_yaw_inertia_kg_m2 = optional_number(b, "tractor_yaw_inertia_kg_m2");
      d.tractor_cg_ahead_of_rear_axle_m = optional_number(b, "tractor_cg_ahead_of_rear_axle_m");
      d.trailer_mass_kg = optional_number(b, "trailer_mass_kg");
      d.trailer_yaw_inertia_kg_m2 = optional_number(b, "trailer_yaw_inertia_kg_m2");
      d.trailer_cg_ahead_of_axle_m = optional_number(b, "trailer_cg_ahead_of_axle_m");
      d.trailer_rolling_resistance = optional_number(b, "trailer_rolling_resistance");
    }
    if (const YAML::Node t = plant["tyres"]; is_map(t)) {
      d.front_cornering_stiffness_per_rad = optional_number(t, "front_cornering_stiffness_per_rad");
      d.rear_cornering_stiffness_per_rad = optional_number(t, "rear_cornering_stiffness_per_rad");
      d.trailer_cornering_stiffness_per_rad = optional_number(t, "trailer_cornering_stiffness_per_rad");
      d.relaxation_length_m = optional_number(t, "relaxation_length_m");
      d.friction = optional_number(t, "friction");
    }
  }

  // The drive cannot go faster than its full valve: a scenario asking for more is refused, not
  // clipped to what the hydrostat gives.
  void check_reachable_speed(const Scenario& s) {
    const double full_valve_mps = s.plant.detail.speed_at_full_valve_mps.value_or(kDefaultSpeedAtFullValveMps);
    if (s.speed_mps > full_valve_mps) {
      std::ostringstream message;
      message << s.speed_mps << " m/s is more than the drive reaches at full valve (" << full_valve_mps
              << " m/s, plant.drive.speed_at_full_valve_mps)";
      fail(root_["speed_mps"], "speed_mps", message.str());
    }
  }

  // The schema has checked types and ranges; here only what it cannot say.
  void read_plant_detail(const YAML::Node& plant, PlantDetail& d) {
    if (const YAML::Node g = plant["geometry"]; is_map(g)) {
      d.rj1_behind_rear_axle_m = optional_number(g, "rj1_behind_rear_axle_m");
      d.drawbar_m = optional_number(g, "drawbar_m");
      d.rj2_to_trailer_axle_m = optional_number(g, "rj2_to_trailer_axle_m");
      d.rear_track_m = optional_number(g, "rear_track_m");
    }
    if (const YAML::Node st = plant["steering"]; is_map(st)) {
      d.steering_lag_s = optional_number(st, "lag_s");
      d.steering_dead_band_rad_per_s = optional_number(st, "dead_band_rad_per_s");
      d.tractor_rate_deg_s = optional_number(st, "tractor_rate_deg_s");
      d.trailer_rate_deg_s = optional_number(st, "trailer_rate_deg_s");
    }
    if (const YAML::Node dr = plant["drive"]; is_map(dr)) {
      d.speed_at_full_valve_mps = optional_number(dr, "speed_at_full_valve_mps");
      d.drive_lag_s = optional_number(dr, "lag_s");
      d.acceleration_limit_mps2 = optional_number(dr, "acceleration_limit_mps2");
      d.brake_deceleration_mps2 = optional_number(dr, "brake_deceleration_mps2");
    }
    d.slip_ramp_m = optional_number(plant, "slip_ramp_m");
    if (const YAML::Node u = plant["slip_undulation"]; is_map(u)) {
      d.undulation_amplitude = optional_number(u, "amplitude");
      d.undulation_wavelength_m = optional_number(u, "wavelength_m");
    }
    if (const YAML::Node l = plant["slip_loss_per_mps"]; is_map(l)) {
      d.mu_loss_per_mps = optional_number(l, "mu");
      d.side_slip_loss_per_mps = optional_number(l, "side");
    }
    if (const YAML::Node se = plant["sensors"]; is_map(se)) {
      d.angle_noise_sigma_rad = optional_number(se, "angle_noise_sigma_rad");
      d.angle_resolution_deg = optional_number(se, "angle_resolution_deg");
      d.wheel_radius_m = optional_number(se, "wheel_radius_m");
      if (se["encoder_ticks_per_rev"].IsDefined()) d.encoder_ticks_per_rev = se["encoder_ticks_per_rev"].as<std::uint32_t>();
    }
    if (const YAML::Node gp = plant["gps"]; is_map(gp)) {
      d.gps_latency_s = optional_number(gp, "latency_s");
      d.gps_rate_hz = optional_number(gp, "rate_hz");
      // The receivers write each epoch's sentences after the latency and before the next epoch.
      if (d.gps_latency_s && d.gps_rate_hz && *d.gps_latency_s * *d.gps_rate_hz >= 1.0) {
        fail(gp["latency_s"], "plant.gps.latency_s", "must be shorter than one period of rate_hz");
      }
    }
  }

  const YAML::Node& root_;
  const std::string& file_;
  std::vector<ScenarioError> errors_;
};

ScenarioLoad from_loaded(const config::LoadedDocument& loaded, const std::string& file) {
  ScenarioLoad out;
  for (const auto& e : loaded.errors) out.errors.push_back({e.file, e.line, e.key, e.message});
  if (!out.errors.empty()) return out;
  if (!is_map(loaded.document)) {
    out.errors.push_back({file, 1, "", "a scenario is a YAML mapping"});
    return out;
  }
  return ScenarioReader(loaded.document, file).read();
}

}  // namespace

const char* to_string(contracts::ReferenceMode mode) noexcept {
  return mode == contracts::ReferenceMode::kLookahead ? "lookahead" : "preview";
}

std::string ScenarioError::to_string() const {
  std::ostringstream out;
  out << file << ':' << line << ": " << (key.empty() ? "(document)" : key) << ": " << message;
  return out.str();
}

ScenarioLoad load_scenario_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    ScenarioLoad out;
    out.errors.push_back({path, 0, "", "cannot open the scenario file"});
    return out;
  }
  return from_loaded(config::load_and_validate(path, validator()), path);
}

ScenarioLoad load_scenario_text(const std::string& text, const std::string& file_name) {
  return from_loaded(config::load_and_validate_string(text, file_name, validator()), file_name);
}

}  // namespace hitch::hil
