#include "app/hil_run/controller_coupling.hpp"

#include "hil/plant/drawbar_dynamics.hpp"

namespace hitch::app {

model::DrawbarCoupling drawbar_coupling_of(const hil::RichPlantConfig& config) noexcept {
  const auto& g = config.geometry;
  const auto& d = config.dynamics;
  // Level-ground loads: the model has no slope, and on the suite's slopes cos(10 deg) is 0.985.
  const hil::AxleLoads loads = hil::static_axle_loads(g, d);
  model::DrawbarCoupling c;
  c.rj1_behind_rear_axle_m = g.rj1_behind_rear_axle_m;
  c.rj1_to_trailer_axle_m = g.drawbar_m + g.rj2_to_trailer_axle_m;
  c.trailer_mass_kg = d.trailer_mass_kg;
  c.trailer_cg_ahead_of_axle_m = d.trailer_cg_ahead_of_axle_m;
  c.front_cornering_stiffness_n_per_rad = d.front_cornering_stiffness_per_rad * loads.front_n;
  c.rear_cornering_stiffness_n_per_rad = d.rear_cornering_stiffness_per_rad * loads.rear_n;
  c.trailer_rolling_resistance_n = d.trailer_rolling_resistance * loads.trailer_n;
  c.trailer_yaw_inertia_kg_m2 = d.trailer_yaw_inertia_kg_m2;
  return c;
}

}  // namespace hitch::app
