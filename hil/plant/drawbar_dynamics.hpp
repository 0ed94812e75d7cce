#pragma once
// The dynamic plant's equations of motion (hil/plant/sdd.md, "Dynamic plant"). The same
// generalised coordinates as the kinematic plant, q = (x_t, y_t, theta, beta), so RJ1, RJ2, the
// trailer axle and the antennas are still re-projected through the drawbar; the two bodies have
// mass and yaw inertia, the drawbar is massless and the trailer steering angle delta_i at RJ2 is
// imposed by its cylinder. Forces: a brush tyre on each axle (tractor front, tractor rear,
// trailer) with a lateral deflection that relaxes over the relaxation length, gravity on the
// slopes, the trailer's rolling resistance. The hydrostat imposes the rear axle's speed along the
// tractor's heading (mu v): a constraint whose force is the traction. The drawbar force follows
// from the coupled equations, so the trailer's steering and drag act on the tractor.
// Integrated with RK4 at the plant's fixed step; the inputs are held over a step.
#include <array>

#include "hil/plant/plant_dynamics_config.hpp"
#include "hil/plant/rich_plant_config.hpp"
#include "hil/plant/slip_field.hpp"

namespace hitch::hil {

struct DynamicState {
  std::array<double, 4> q{};      // x_t, y_t, theta, beta
  std::array<double, 4> q_dot{};  // their rates
  std::array<double, 3> deflection_m{};  // lateral tyre deflection: tractor front, tractor rear, trailer
};

struct DynamicInputs {
  double ground_speed_mps = 0.0;  // mu v: the rear axle's speed along the heading at the step's end
  double delta_t_rad = 0.0;
  double delta_i_rad = 0.0;
  double delta_i_rate_rad_per_s = 0.0;
  double delta_i_acceleration_rad_per_s2 = 0.0;
  PlantSlips slips{};
};

// Static axle loads on level ground, N: the trailer's centre of gravity ahead of its axle puts
// load on the drawbar, which the tractor's rear axle carries and its front axle gives up.
struct AxleLoads {
  double front_n = 0.0;
  double rear_n = 0.0;
  double trailer_n = 0.0;
};

// What the trace and the tests read about the forces, from the state and inputs given.
struct DynamicForces {
  std::array<double, 3> lateral_n{};  // tyre lateral forces (positive: to the wheel's left)
  std::array<double, 3> slip_angle_rad{};
  double traction_n = 0.0;        // the drive's force along the tractor's heading
  double drawbar_pull_n = 0.0;    // force at RJ1 on the tractor along its heading (negative: pulls back)
  double drawbar_lateral_n = 0.0;  // force at RJ1 on the tractor to its left
};

class DrawbarDynamics {
 public:
  // plane_heading_rad: the heading slope_deg and grade_deg are measured against.
  DrawbarDynamics(const DrawbarGeometry& geometry, const PlantDynamicsConfig& config, double plane_heading_rad) noexcept;

  void step(DynamicState& state, const DynamicInputs& inputs, double step_s) const noexcept;

  DynamicForces forces(const DynamicState& state, const DynamicInputs& inputs) const noexcept;
  const AxleLoads& loads() const noexcept { return loads_; }

 private:
  using Vector = std::array<double, 11>;
  struct Evaluation;
  Evaluation evaluate(const Vector& y, const DynamicInputs& u, double ground_acceleration_mps2) const noexcept;

  DrawbarGeometry geometry_;
  PlantDynamicsConfig config_;
  AxleLoads loads_;
  double gravity_x_mps2_ = 0.0;  // the in-plane part of gravity, world frame
  double gravity_y_mps2_ = 0.0;
};

// The static loads of config on level ground (for the traction check and the tyres).
AxleLoads static_axle_loads(const DrawbarGeometry& geometry, const PlantDynamicsConfig& config) noexcept;

}  // namespace hitch::hil
