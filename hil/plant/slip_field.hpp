#pragma once
// The true slips as a function of the distance the tractor has travelled and of the wheel
// speed (RichPlantConfig's SlipFieldConfig): patches entered and left over a ramp, a slow
// undulation along the path, a loss that grows with speed, clamped to [0.25, 1] (paper eq. 12);
// the soil's friction and stiffness scale for the dynamic plant's tyres, from the same patches.
#include "hil/plant/rich_plant_config.hpp"

namespace hitch::hil {

struct PlantSlips {
  double mu = 1.0;
  double kappa = 1.0;
  double eta = 1.0;
  double friction = 0.8;         // the dynamic plant's tyre-soil friction coefficient
  double stiffness_scale = 1.0;  // of the dynamic plant's cornering stiffness
};

PlantSlips slips_at(const SlipFieldConfig& config, double distance_m, double wheel_speed_mps) noexcept;

}  // namespace hitch::hil
