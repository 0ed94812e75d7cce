#pragma once
// Parameters of the dynamic plant (DrawbarDynamics, hil/plant/sdd.md "Dynamic plant"): the two
// bodies' masses and yaw inertias, where their centres of gravity sit, the tyres' normalised
// cornering stiffness and relaxation length, the trailer's rolling resistance, the soil's
// friction and the field's slopes. The defaults describe a compact agricultural tractor of the
// paper's size (1.4 m wheelbase) with a loaded single-axle trailer; they are typical values
// chosen from the literature named in hil/plant/sdd.md, not measurements of the paper's vehicle.
#include <cstdint>

namespace hitch::hil {

// kinematic: the tractor is a bicycle without tyre compliance and the trailer axle obeys its
// no-side-slip constraint (relaxed by the slips); dynamic: both bodies have mass, the tyres
// generate lateral forces from slip angles and the drawbar carries the forces between them.
enum class PlantModel : std::uint8_t { kKinematic, kDynamic };

const char* to_string(PlantModel model) noexcept;

struct PlantDynamicsConfig {
  double tractor_mass_kg = 900.0;
  double tractor_yaw_inertia_kg_m2 = 420.0;       // radius of gyration about 0.68 m
  double tractor_cg_ahead_of_rear_axle_m = 0.56;  // 40 % of the static load on the front axle
  double trailer_mass_kg = 400.0;                 // loaded
  double trailer_yaw_inertia_kg_m2 = 160.0;       // radius of gyration about 0.63 m
  double trailer_cg_ahead_of_axle_m = 0.10;       // puts about 360 N on the drawbar
  // Cornering stiffness per newton of axle load (N/rad per N): C_alpha = c * F_z.
  double front_cornering_stiffness_per_rad = 5.0;
  double rear_cornering_stiffness_per_rad = 6.0;
  double trailer_cornering_stiffness_per_rad = 5.0;
  double relaxation_length_m = 0.4;     // the lateral deflection builds up over this distance rolled
  double low_speed_damping_s = 0.05;    // deflection-rate damping as a fraction of the tyre's lateral stiffness
  double friction = 0.8;                // peak lateral friction coefficient tyre-soil
  double trailer_rolling_resistance = 0.06;  // of its axle load, against the trailer's motion
  double slope_deg = 0.0;  // cross slope: the field falls to the left of the start heading
  double grade_deg = 0.0;  // the field rises along the start heading
};

}  // namespace hitch::hil
