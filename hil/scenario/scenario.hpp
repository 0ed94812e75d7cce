#pragma once
// A HIL scenario (docs/hil-interface.md) as the run needs it, loaded from YAML and checked
// against schemas/scenario.schema.json (framework/config's validator) and then against what the
// schema cannot say (an arc tighter than the tractor can turn, a slip patch that ends before it
// starts, a segment that is both a line and an arc). Every error names file, line and key.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "contracts/path/path.hpp"
#include "contracts/controller_set.hpp"
#include "contracts/reference_mode.hpp"
#include "hil/scenario/fault_spec.hpp"
#include "hil/scenario/utc_time.hpp"

namespace hitch::hil {

// The tracking set the scenario drives with (contracts/controller_set.hpp).
using ControllerKind = contracts::TrackingSet;
using contracts::to_string;

const char* to_string(contracts::ReferenceMode mode) noexcept;

// The slips inside [from_m, to_m) of distance travelled; an absent slip keeps the field's value.
struct SlipPatch {
  double from_m = 0.0;
  double to_m = 0.0;
  std::optional<double> mu;
  std::optional<double> kappa;
  std::optional<double> eta;
  std::optional<double> friction;         // the dynamic plant's tyre-soil friction coefficient
  std::optional<double> stiffness_scale;  // of the dynamic plant's cornering stiffness
};

// The rich plant's parameters a scenario may set (docs/pxi.md, `plant:`); an absent key keeps
// hil::RichPlantConfig's default.
struct PlantDetail {
  std::optional<double> rj1_behind_rear_axle_m, drawbar_m, rj2_to_trailer_axle_m, rear_track_m;  // geometry
  std::optional<double> steering_lag_s, steering_dead_band_rad_per_s, tractor_rate_deg_s, trailer_rate_deg_s;
  std::optional<double> speed_at_full_valve_mps, drive_lag_s, acceleration_limit_mps2, brake_deceleration_mps2;
  std::optional<double> slip_ramp_m, undulation_amplitude, undulation_wavelength_m;
  std::optional<double> mu_loss_per_mps, side_slip_loss_per_mps;
  std::optional<double> angle_noise_sigma_rad, angle_resolution_deg, wheel_radius_m;
  std::optional<std::uint32_t> encoder_ticks_per_rev;
  std::optional<double> gps_latency_s, gps_rate_hz;
  // The dynamic plant (hil/plant/plant_dynamics_config.hpp).
  std::optional<double> tractor_mass_kg, tractor_yaw_inertia_kg_m2, tractor_cg_ahead_of_rear_axle_m;
  std::optional<double> trailer_mass_kg, trailer_yaw_inertia_kg_m2, trailer_cg_ahead_of_axle_m;
  std::optional<double> front_cornering_stiffness_per_rad, rear_cornering_stiffness_per_rad;
  std::optional<double> trailer_cornering_stiffness_per_rad, relaxation_length_m, friction;
  std::optional<double> trailer_rolling_resistance;
};

// hil::HydrostaticDriveConfig's default, for the scenario's reachability check.
inline constexpr double kDefaultSpeedAtFullValveMps = 2.5;

struct PlantSpec {
  bool dynamic = false;  // plant.model: kinematic (default) or dynamic
  double slope_deg = 0.0;  // cross slope, positive: the field falls to the left of the start heading
  double grade_deg = 0.0;  // positive: the field rises along the start heading
  double mu = 0.9;
  double kappa = 0.9;
  double eta = 0.9;
  std::vector<SlipPatch> slip_patches;
  double gps_sigma_m = 0.02;
  PlantDetail detail;
};

struct Scenario {
  std::string name;
  std::string file;  // where it was loaded from
  std::uint64_t seed = 1;
  // start_utc: the UTC instant simulated time 0 stands for (receivers' date and time, can.log's
  // timestamps). A fixed default keeps runs deterministic.
  std::uint64_t start_utc_unix_s = kDefaultStartUtcUnixS;
  double speed_mps = 1.0;
  std::optional<double> duration_s;  // absent: until the path's end is reached, plus 5 s
  double settle_s = 5.0;
  reference::PathStart path_start{};
  std::vector<reference::SegmentSpec> segments;
  ControllerKind controller = ControllerKind::kCooperative;
  contracts::ReferenceMode reference = contracts::ReferenceMode::kPreview;
  // cooperative_tractor_model: kinematic (eq. 1 alone, the default) or coupled (the drawbar's
  // reaction in the cooperative tractor's prediction).
  bool cooperative_tractor_coupled = false;
  double initial_lateral_offset_m = 0.0;
  double initial_heading_offset_deg = 0.0;
  PlantSpec plant;
  double corridor_m = 1.0;
  // supervisor.config: the supervisor's own settings, checked against its file format
  // (schemas/supervisor.schema.json) when loaded, parsed and applied over the HIL's defaults by
  // the vehicle's composition (app/hil_run/hil_vehicle.hpp), which also checks the relations
  // the schema cannot express. Null if absent. supervisor_config is the block as written;
  // supervisor_config_in_file is the same block in the scenario's document (its defaults
  // filled in), whose line marks the composition's errors quote.
  YAML::Node supervisor_config;
  YAML::Node supervisor_config_in_file;
  std::vector<FaultSpec> faults;  // in the scenario's order
};

struct ScenarioError {
  std::string file;
  int line = 0;
  std::string key;
  std::string message;
  std::string to_string() const;  // "file:line: key: message"
};

struct ScenarioLoad {
  std::optional<Scenario> scenario;
  std::vector<ScenarioError> errors;
  bool ok() const noexcept { return scenario.has_value(); }
};

ScenarioLoad load_scenario_file(const std::string& path);
ScenarioLoad load_scenario_text(const std::string& text, const std::string& file_name);

}  // namespace hitch::hil
