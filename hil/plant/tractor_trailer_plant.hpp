#pragma once
// The rich HIL plant: a tractor-drawbar-trailer deliberately richer than the
// controllers' eq. (1). The tractor is a kinematic bicycle about its rear-axle centre with the
// paper's slips; RJ1 sits behind the rear axle, a 0.20 m drawbar links RJ1 to RJ2, where the
// trailer steering sets the angle between drawbar and trailer; the trailer's single axle obeys
// the no-side-slip constraint relaxed by eta. The state is the tractor pose and the hitch angle
// beta at RJ1; RJ2, the trailer axle and both antennas are re-projected through the geometry
// every step, never integrated on their own. Steering through HydraulicSteering (PI, dead band,
// rate limit, lag, stops), the hydrostatic drive from the valve opening (lag, acceleration
// limit, brake), slips from slips_at(), encoder ticks from the rear wheels' rolled distance.
// With config.model dynamic the same state is moved by DrawbarDynamics (masses, tyre forces,
// the drawbar force, slopes) instead of the kinematic flow; everything else is shared.
// No randomness here: sensors and receivers add their noise (hil/pxi).
#include <cstdint>

#include "hil/plant/drawbar_dynamics.hpp"
#include "hil/plant/hydraulic_steering.hpp"
#include "hil/plant/paper_plant.hpp"
#include "hil/plant/rich_plant_config.hpp"
#include "hil/plant/slip_field.hpp"

namespace hitch::hil {

// What the actuator nodes pass on to the hardware.
struct PlantInputs {
  double tractor_steer_ref_rad = 0.0;
  double trailer_steer_ref_rad = 0.0;
  double valve_percent = 0.0;  // hydrostat valve opening, -100 .. 100 (negative: reverse)
  bool brake = true;
};

struct PlantPoint {
  double x_m = 0.0;
  double y_m = 0.0;
};

struct RichPlantState {
  double t_s = 0.0;
  double x_t_m = 0.0;  // tractor rear-axle centre
  double y_t_m = 0.0;
  double theta_rad = 0.0;
  double beta_rad = 0.0;  // at RJ1, tractor minus drawbar heading: what the potentiometer measures
  double delta_t_rad = 0.0;
  double delta_t_rate_rad_per_s = 0.0;
  double delta_i_rad = 0.0;  // at RJ2, trailer minus drawbar heading (positive: trailer moves left)
  double delta_i_rate_rad_per_s = 0.0;
  double wheel_speed_mps = 0.0;  // the rear wheels' circumferential speed (ground speed mu v)
  double odometer_m = 0.0;       // ground distance of the rear-axle centre
  double left_wheel_m = 0.0;     // rolled distance of each rear wheel
  double right_wheel_m = 0.0;
  PlantSlips slips{};
  bool braking = true;
};

class TractorTrailerPlant {
 public:
  // config must pass validate(config). The trailer starts straight behind the tractor.
  TractorTrailerPlant(const RichPlantConfig& config, double x_t_m, double y_t_m, double theta_rad) noexcept;

  // Whole plant steps over duration_s (rounded to a multiple of step_s), inputs held.
  void advance(const PlantInputs& inputs, double duration_s) noexcept;

  void set_actuator_stuck(bool tractor, bool stuck) noexcept;

  const RichPlantState& state() const noexcept { return state_; }
  const RichPlantConfig& config() const noexcept { return config_; }

  double drawbar_heading_rad() const noexcept { return state_.theta_rad - state_.beta_rad; }
  double trailer_heading_rad() const noexcept { return drawbar_heading_rad() + state_.delta_i_rad; }
  PlantPoint rj1() const noexcept;
  PlantPoint rj2() const noexcept;
  PlantPoint trailer_axle() const noexcept;
  PlantPoint tractor_antenna() const noexcept { return {state_.x_t_m, state_.y_t_m}; }
  PlantPoint trailer_antenna() const noexcept;
  std::int64_t left_encoder_ticks() const noexcept;
  std::int64_t right_encoder_ticks() const noexcept;

  // The dynamic plant's forces at the current state (zero for the kinematic plant).
  DynamicForces dynamic_forces() const noexcept;
  const DynamicState& dynamic_state() const noexcept { return dynamic_; }

  // The view in eq. (1)'s terms that hil_run's trace uses: pose (x_t, y_t, theta, trailer antenna x, y, psi),
  // wheel speed, actual steering angles, odometer and slips.
  PlantState paper_view() const noexcept;

 private:
  void step(const PlantInputs& inputs) noexcept;
  void step_drive(const PlantInputs& inputs, double h) noexcept;
  void step_kinematic(double h) noexcept;
  void step_dynamic(double h, double delta_i_acceleration_rad_per_s2) noexcept;
  DynamicInputs dynamic_inputs(double delta_i_acceleration_rad_per_s2) const noexcept;

  RichPlantConfig config_;
  HydraulicSteering tractor_steering_;
  HydraulicSteering trailer_steering_;
  RichPlantState state_;
  DrawbarDynamics dynamics_;
  DynamicState dynamic_;
  double tick_length_m_;
};

}  // namespace hitch::hil
