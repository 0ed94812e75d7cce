#pragma once
// The plant's sensors as the paper lists them (section 4.1, NMHE standard deviations): one RTK
// antenna per body at the body's reference point (tractor rear-axle centre, trailer centre),
// 20 Hz, with the scenario's gps_sigma_m per axis; steering potentiometer, trailer steering
// inductive sensor and hitch-angle potentiometer, each with 0.0175 rad noise and a 1-degree
// resolution; wheel-encoder speed with 0.1 m/s noise. One seeded sampler: same seed, same noise.
#include "hil/plant/normal_sampler.hpp"
#include "hil/plant/paper_plant.hpp"

namespace hitch::hil {

struct GpsFix {
  double tractor_x_m = 0.0;
  double tractor_y_m = 0.0;
  double trailer_x_m = 0.0;
  double trailer_y_m = 0.0;
};

struct AngleAndSpeedReading {
  double delta_t_rad = 0.0;
  double delta_i_rad = 0.0;
  double hitch_angle_rad = 0.0;
  double speed_mps = 0.0;
};

struct SensorConfig {
  double gps_sigma_m = 0.02;
  double angle_sigma_rad = 0.0175;
  double angle_resolution_rad = 3.14159265358979323846 / 180.0;
  double speed_sigma_mps = 0.1;
};

// Rounds to the nearest multiple of the resolution (a 1-degree sensor).
double quantize(double value, double resolution) noexcept;

class Sensors {
 public:
  Sensors(const SensorConfig& config, std::uint64_t seed) noexcept : config_(config), noise_(seed) {}

  GpsFix gps(const PlantState& plant) noexcept;
  AngleAndSpeedReading angles_and_speed(const PlantState& plant) noexcept;

 private:
  SensorConfig config_;
  NormalSampler noise_;
};

}  // namespace hitch::hil
