#pragma once
// Parameters of the rich HIL plant (TractorTrailerPlant), with defaults for the paper's vehicle.
// The scenario's `plant` section (hil::PlantSpec, owned by hil/scenario) fills what it names
// (slips, slip patches, GPS sigma); the rest are the defaults below until the scenario carries
// them (docs/pxi.md lists the keys proposed for it).
#include <cstdint>
#include <numbers>
#include <vector>

#include "hil/plant/plant_dynamics_config.hpp"
#include "hil/scenario/scenario.hpp"

namespace hitch::hil {

inline constexpr double kDegToRad = std::numbers::pi / 180.0;

// Tractor rear-axle centre -> RJ1 -> drawbar -> RJ2 -> trailer axle. With the trailer steering
// at zero, RJ1 to the trailer axle is drawbar_m + rj2_to_trailer_axle_m = 1.3 m = L_i and RJ1
// sits l = 1.1 m behind the rear axle: the paper's eq. (1) is this plant with the drawbar folded
// into the trailer (docs/pxi.md, "Plant geometry").
struct DrawbarGeometry {
  double tractor_wheelbase_m = 1.4;       // L_t
  double rj1_behind_rear_axle_m = 1.1;    // l in eq. (1)'s coupling term
  double drawbar_m = 0.20;                // RJ1 -> RJ2, the paper's 20 cm drawbar
  double rj2_to_trailer_axle_m = 1.1;     // RJ2 -> trailer axle
  double rear_track_m = 1.2;              // between the tractor's rear wheels (encoders)
  double trailer_antenna_ahead_of_axle_m = 0.0;  // the trailer antenna over the axle centre
};

// One steering axis: the ECU's PI loop drives a proportional valve; the valve has a dead band
// (spool overlap); the cylinder's flow limits the rate; the rate lags the valve; stops limit
// the angle.
struct HydraulicSteeringConfig {
  double kp_per_s = 8.0;             // valve rate command per rad of error
  double ki_per_s2 = 4.0;
  double integrator_limit_rad_per_s = 0.2;
  double dead_band_rad_per_s = 0.01;  // valve commands smaller than this move nothing
  double max_rate_rad_per_s = 40.0 * kDegToRad;
  double lag_s = 0.08;
  double stop_rad = 35.0 * kDegToRad;
};

// Hydrostatic drive: the valve opening sets the wheel speed it settles at; the speed lags it
// and is acceleration-limited; the brake decelerates to standstill.
struct HydrostaticDriveConfig {
  double speed_at_full_valve_mps = kDefaultSpeedAtFullValveMps;
  double valve_dead_band_percent = 2.0;
  double lag_s = 0.4;
  double acceleration_limit_mps2 = 0.8;
  double brake_deceleration_mps2 = 1.5;
};

// Slip that varies along the path and with speed. Each slip is the scenario's value, replaced
// inside slip patches (entered and left over ramp_m, not as a step), plus a slow undulation
// with the distance travelled, minus a loss per m/s of wheel speed; clamped to [0.25, 1].
struct SlipFieldConfig {
  double mu = 0.9;
  double kappa = 0.9;
  double eta = 0.9;
  std::vector<SlipPatch> patches;
  double ramp_m = 1.0;
  double undulation_amplitude = 0.01;
  double undulation_wavelength_m = 12.0;
  double mu_loss_per_mps = 0.02;
  double side_slip_loss_per_mps = 0.02;  // kappa and eta
  // The dynamic plant's tyre-soil friction and cornering-stiffness scale, replaced inside the
  // patches that set them (same ramps); the kinematic plant ignores both.
  double friction = 0.8;
  double stiffness_scale = 1.0;
};

struct PlantSensorConfig {
  double angle_resolution_rad = 1.0 * kDegToRad;  // potentiometers and the inductive sensor
  double angle_noise_sigma_rad = 0.005;           // before quantisation
  double wheel_radius_m = 0.45;
  std::uint32_t encoder_ticks_per_rev = 1024;
};

struct GpsAntennaConfig {
  double gps_sigma_m = 0.02;      // RTK noise per horizontal axis
  double latency_s = 0.03;        // measurement epoch -> first byte on the serial line
  double rate_hz = 20.0;
};

struct RichPlantConfig {
  double step_s = 0.005;
  PlantModel model = PlantModel::kKinematic;
  PlantDynamicsConfig dynamics{};
  DrawbarGeometry geometry{};
  HydraulicSteeringConfig tractor_steering{};
  HydraulicSteeringConfig trailer_steering = [] {
    HydraulicSteeringConfig c;
    c.stop_rad = 25.0 * kDegToRad;
    c.max_rate_rad_per_s = 30.0 * kDegToRad;
    return c;
  }();
  HydrostaticDriveConfig drive{};
  SlipFieldConfig slip{};
  PlantSensorConfig sensors{};
  GpsAntennaConfig antennas{};
  std::uint64_t seed = 1;
};

// The defaults, with the slips, slip patches and GPS sigma of the scenario's plant section.
RichPlantConfig rich_plant_config_from(const PlantSpec& spec, std::uint64_t seed);

// Empty when valid, else what is wrong (a non-positive length, lag or rate, a slip outside
// [0.25, 1], a non-positive mass or stiffness, a friction coefficient over 2, a grade the tractor
// cannot climb with the trailer): checked before a plant is built.
const char* validate(const RichPlantConfig& config) noexcept;

}  // namespace hitch::hil
