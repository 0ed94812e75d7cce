#pragma once
// The true slips as a function of the distance the tractor has travelled and of the wheel
// speed (RichPlantConfig's SlipFieldConfig): patches entered and left over a ramp, a slow
// undulation along the path, a loss that grows with speed, clamped to [0.25, 1] (paper eq. 12).
#include "hil/plant/rich_plant_config.hpp"

namespace hitch::hil {

struct PlantSlips {
  double mu = 1.0;
  double kappa = 1.0;
  double eta = 1.0;
};

PlantSlips slips_at(const SlipFieldConfig& config, double distance_m, double wheel_speed_mps) noexcept;

}  // namespace hitch::hil
