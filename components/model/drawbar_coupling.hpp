#pragma once
// The drawbar's reaction on the tractor as the coupled tractor model sees it
// (coupled_tractor_model.hpp): lengths, the trailer's mass and the tyres' stiffness.
namespace hitch::model {

// What the tractor's controller knows of the two bodies' masses and tyres. The defaults are
// those of the HIL's dynamic plant (hil/plant/plant_dynamics_config.hpp): 900 kg tractor, 400 kg
// trailer with its centre of gravity 0.10 m ahead of its axle, normalised cornering stiffness
// 5 / 6 per rad on the tractor's front / rear axle, rolling resistance 0.06, yaw inertia
// 160 kg m^2. A vehicle with
// another trailer or load passes its own (the HIL: app/hil_run/controller_coupling.hpp).
struct DrawbarCoupling {
  double rj1_behind_rear_axle_m = 1.1;        // c
  double rj1_to_trailer_axle_m = 1.3;
  double trailer_mass_kg = 400.0;
  double trailer_cg_ahead_of_axle_m = 0.10;   // a_i
  double front_cornering_stiffness_n_per_rad = 16250.0;  // C_f = 5 / rad x 3250 N
  double rear_cornering_stiffness_n_per_rad = 35600.0;   // C_r = 6 / rad x 5935 N
  double trailer_rolling_resistance_n = 214.0;           // R = 0.06 x 3567 N
  double trailer_yaw_inertia_kg_m2 = 160.0;              // about its centre of gravity
  // How far the trailer rolls while its yaw rate follows eq. (1)'s (a first-order lag of
  // tau = this / (mu v)): 1.2 m, the lag of the dynamic plant's trailer yaw rate behind eq. (1)'s
  // at the estimated hitch angle, 0.4 s at 3 m/s on the paper path (docs/results.md, "Where the
  // coupling matters").
  double trailer_yaw_lag_m = 1.2;
};

}  // namespace hitch::model
