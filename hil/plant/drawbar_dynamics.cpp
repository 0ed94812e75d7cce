#include "hil/plant/drawbar_dynamics.hpp"

#include <Eigen/Dense>

#include <cmath>

#include "hil/plant/brush_tyre.hpp"

namespace hitch::hil {
namespace {

constexpr double kGravityMps2 = 9.81;
// The rolling resistance fades in over this speed, so that it never reverses the trailer.
constexpr double kRollingResistanceFadeMps = 0.05;

using Vector4 = Eigen::Vector4d;
using Jacobian = Eigen::Matrix<double, 2, 4>;

const Vector4 kTheta(0.0, 0.0, 1.0, 0.0);  // d theta / dq
const Vector4 kPhi(0.0, 0.0, 1.0, -1.0);   // drawbar heading theta - beta

// A point of the chain: the tractor's rear-axle centre plus lengths along headings that are
// linear in q and delta_i. Velocity J q' + time_velocity; acceleration J q'' + bias.
struct ChainPoint {
  Jacobian jacobian = (Jacobian() << 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0).finished();
  Eigen::Vector2d time_velocity = Eigen::Vector2d::Zero();
  Eigen::Vector2d bias = Eigen::Vector2d::Zero();

  // length along heading c . q + d delta_i.
  void add(double length_m, const Vector4& c, double d, const Eigen::Vector4d& q, const Eigen::Vector4d& q_dot,
           const DynamicInputs& u) noexcept {
    const double angle = c.dot(q) + d * u.delta_i_rad;
    const double rate = c.dot(q_dot) + d * u.delta_i_rate_rad_per_s;
    const Eigen::Vector2d along(std::cos(angle), std::sin(angle));
    const Eigen::Vector2d across(-along.y(), along.x());
    jacobian += length_m * across * c.transpose();
    time_velocity += length_m * d * u.delta_i_rate_rad_per_s * across;
    bias += length_m * (d * u.delta_i_acceleration_rad_per_s2 * across - rate * rate * along);
  }

  Eigen::Vector2d velocity(const Eigen::Vector4d& q_dot) const noexcept { return jacobian * q_dot + time_velocity; }
};

Eigen::Vector2d unit(double angle) noexcept { return {std::cos(angle), std::sin(angle)}; }

}  // namespace

struct DrawbarDynamics::Evaluation {
  Vector derivative{};
  DynamicForces forces{};
};

AxleLoads static_axle_loads(const DrawbarGeometry& g, const PlantDynamicsConfig& c) noexcept {
  const double trailer_weight = c.trailer_mass_kg * kGravityMps2;
  const double on_drawbar = trailer_weight * c.trailer_cg_ahead_of_axle_m / g.rj2_to_trailer_axle_m;
  AxleLoads loads;
  loads.trailer_n = trailer_weight - on_drawbar;
  loads.front_n = (c.tractor_mass_kg * kGravityMps2 * c.tractor_cg_ahead_of_rear_axle_m -
                   on_drawbar * g.rj1_behind_rear_axle_m) / g.tractor_wheelbase_m;
  loads.rear_n = c.tractor_mass_kg * kGravityMps2 + on_drawbar - loads.front_n;
  return loads;
}

DrawbarDynamics::DrawbarDynamics(const DrawbarGeometry& geometry, const PlantDynamicsConfig& config,
                                 double plane_heading_rad) noexcept
    : geometry_(geometry), config_(config), loads_(static_axle_loads(geometry, config)) {
  const double slope = config.slope_deg * kDegToRad;
  const double grade = config.grade_deg * kDegToRad;
  const double normal = std::cos(slope) * std::cos(grade);
  loads_.front_n *= normal;
  loads_.rear_n *= normal;
  loads_.trailer_n *= normal;
  // Downhill: backwards along the start heading for a positive grade, to its left for a
  // positive cross slope.
  const Eigen::Vector2d ahead = unit(plane_heading_rad);
  const Eigen::Vector2d left(-ahead.y(), ahead.x());
  const Eigen::Vector2d downhill = kGravityMps2 * (-std::sin(grade) * ahead + std::sin(slope) * left);
  gravity_x_mps2_ = downhill.x();
  gravity_y_mps2_ = downhill.y();
}

DrawbarDynamics::Evaluation DrawbarDynamics::evaluate(const Vector& y, const DynamicInputs& u,
                                                      double ground_acceleration_mps2) const noexcept {
  const auto& g = geometry_;
  const auto& c = config_;
  const Eigen::Vector4d q(y[0], y[1], y[2], y[3]);
  const Eigen::Vector4d q_dot(y[4], y[5], y[6], y[7]);
  const double theta = q(2);
  const Vector4 psi_of_q = kPhi;  // trailer heading phi + delta_i

  ChainPoint tractor_cg, front, rear, trailer_cg, trailer_axle, rj1;
  tractor_cg.add(c.tractor_cg_ahead_of_rear_axle_m, kTheta, 0.0, q, q_dot, u);
  front.add(g.tractor_wheelbase_m, kTheta, 0.0, q, q_dot, u);
  rj1.add(-g.rj1_behind_rear_axle_m, kTheta, 0.0, q, q_dot, u);
  trailer_axle = rj1;
  trailer_axle.add(-g.drawbar_m, kPhi, 0.0, q, q_dot, u);
  trailer_cg = trailer_axle;
  trailer_axle.add(-g.rj2_to_trailer_axle_m, psi_of_q, 1.0, q, q_dot, u);
  trailer_cg.add(-(g.rj2_to_trailer_axle_m - c.trailer_cg_ahead_of_axle_m), psi_of_q, 1.0, q, q_dot, u);
  const double psi = kPhi.dot(q) + u.delta_i_rad;

  Eigen::Vector4d generalised = Eigen::Vector4d::Zero();
  Evaluation out;
  // Each tyre: the contact point's velocity in the wheel's frame drives the lateral deflection
  // (first-order relaxation over the relaxation length); the brush force acts across the wheel.
  // The wheels point where the soil lets them: the front wheels by kappa of the steering angle,
  // the trailer axle's track turned back by (1 - eta) of the trailer steering (as in the
  // kinematic plant), so that the kinematic plant with slips is the dynamic one's limit.
  const ChainPoint* points[3] = {&front, &rear, &trailer_axle};
  const double headings[3] = {theta + u.slips.kappa * u.delta_t_rad, theta,
                              psi - (1.0 - u.slips.eta) * u.delta_i_rad};
  const double loads[3] = {loads_.front_n, loads_.rear_n, loads_.trailer_n};
  const double stiffness[3] = {c.front_cornering_stiffness_per_rad, c.rear_cornering_stiffness_per_rad,
                               c.trailer_cornering_stiffness_per_rad};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d velocity = points[k]->velocity(q_dot);
    const Eigen::Vector2d along = unit(headings[k]);
    const Eigen::Vector2d across(-along.y(), along.x());
    const double forward_mps = along.dot(velocity);
    const double lateral_mps = across.dot(velocity);
    const double deflection = y[8 + k];
    const double deflection_rate = lateral_mps - std::abs(forward_mps) * deflection / c.relaxation_length_m;
    const double cornering_n_per_rad = stiffness[k] * u.slips.stiffness_scale * loads[k];
    const double tan_alpha = deflection / c.relaxation_length_m;
    // Damping on the deflection rate only: nothing in steady rolling, a damped tyre at standstill.
    const double damping = c.low_speed_damping_s * cornering_n_per_rad / c.relaxation_length_m;
    const double lateral_n =
        -brush_lateral_force_n(tan_alpha, cornering_n_per_rad, u.slips.friction, loads[k]) - damping * deflection_rate;
    Eigen::Vector2d force = lateral_n * across;
    if (k == 2) {
      force -= c.trailer_rolling_resistance * loads[k] * std::tanh(forward_mps / kRollingResistanceFadeMps) * along;
    }
    generalised += points[k]->jacobian.transpose() * force;
    out.derivative[8 + k] = deflection_rate;
    out.forces.lateral_n[k] = lateral_n;
    out.forces.slip_angle_rad[k] = std::atan(tan_alpha);
  }
  const Eigen::Vector2d gravity(gravity_x_mps2_, gravity_y_mps2_);
  generalised += tractor_cg.jacobian.transpose() * (c.tractor_mass_kg * gravity);
  generalised += trailer_cg.jacobian.transpose() * (c.trailer_mass_kg * gravity);

  // d'Alembert over both bodies: M q'' = Q - (velocity and steering-rate terms) + drive constraint.
  Eigen::Matrix4d mass = c.tractor_mass_kg * tractor_cg.jacobian.transpose() * tractor_cg.jacobian +
                         c.trailer_mass_kg * trailer_cg.jacobian.transpose() * trailer_cg.jacobian;
  mass += c.tractor_yaw_inertia_kg_m2 * kTheta * kTheta.transpose();
  mass += c.trailer_yaw_inertia_kg_m2 * psi_of_q * psi_of_q.transpose();
  Eigen::Vector4d rhs = generalised;
  rhs -= c.tractor_mass_kg * tractor_cg.jacobian.transpose() * tractor_cg.bias;
  rhs -= c.trailer_mass_kg * trailer_cg.jacobian.transpose() * trailer_cg.bias;
  rhs -= c.trailer_yaw_inertia_kg_m2 * psi_of_q * u.delta_i_acceleration_rad_per_s2;
  // The drive: the rear axle's speed along the heading, cos(theta) x' + sin(theta) y', follows the
  // hydrostat; its time derivative is the constraint on q''.
  const Eigen::Vector4d drive(std::cos(theta), std::sin(theta), 0.0, 0.0);
  const double sideways_mps = -std::sin(theta) * q_dot(0) + std::cos(theta) * q_dot(1);
  Eigen::Matrix<double, 5, 5> kkt = Eigen::Matrix<double, 5, 5>::Zero();
  kkt.topLeftCorner<4, 4>() = mass;
  kkt.block<4, 1>(0, 4) = -drive;
  kkt.block<1, 4>(4, 0) = drive.transpose();
  Eigen::Matrix<double, 5, 1> b;
  b << rhs, ground_acceleration_mps2 - q_dot(2) * sideways_mps;
  const Eigen::Matrix<double, 5, 1> solution = kkt.partialPivLu().solve(b);
  for (int i = 0; i < 4; ++i) {
    out.derivative[i] = q_dot(i);
    out.derivative[4 + i] = solution(i);
  }
  out.forces.traction_n = solution(4);
  // The trailer's own balance gives the force the drawbar puts on it; the tractor feels the opposite.
  const Eigen::Vector4d q_ddot = solution.head<4>();
  const Eigen::Vector2d trailer_acceleration = trailer_cg.jacobian * q_ddot + trailer_cg.bias;
  const Eigen::Vector2d trailer_along = unit(headings[2]);
  const double trailer_forward_mps = trailer_along.dot(trailer_axle.velocity(q_dot));
  const Eigen::Vector2d tyre_on_trailer =
      out.forces.lateral_n[2] * Eigen::Vector2d(-trailer_along.y(), trailer_along.x()) -
      c.trailer_rolling_resistance * loads_.trailer_n * std::tanh(trailer_forward_mps / kRollingResistanceFadeMps) *
          trailer_along;
  const Eigen::Vector2d on_trailer = c.trailer_mass_kg * (trailer_acceleration - gravity) - tyre_on_trailer;
  const Eigen::Vector2d on_tractor = -on_trailer;
  out.forces.drawbar_pull_n = unit(theta).dot(on_tractor);
  out.forces.drawbar_lateral_n = Eigen::Vector2d(-std::sin(theta), std::cos(theta)).dot(on_tractor);
  return out;
}

void DrawbarDynamics::step(DynamicState& s, const DynamicInputs& u, double h) const noexcept {
  Vector y{};
  for (int i = 0; i < 4; ++i) {
    y[i] = s.q[i];
    y[4 + i] = s.q_dot[i];
  }
  for (int k = 0; k < 3; ++k) y[8 + k] = s.deflection_m[k];
  const double theta = s.q[2];
  const double speed_now = std::cos(theta) * s.q_dot[0] + std::sin(theta) * s.q_dot[1];
  const double acceleration = (u.ground_speed_mps - speed_now) / h;
  auto scaled = [&y](const Vector& k, double factor) {
    Vector out = y;
    for (std::size_t i = 0; i < out.size(); ++i) out[i] += factor * k[i];
    return out;
  };
  const Vector k1 = evaluate(y, u, acceleration).derivative;
  const Vector k2 = evaluate(scaled(k1, 0.5 * h), u, acceleration).derivative;
  const Vector k3 = evaluate(scaled(k2, 0.5 * h), u, acceleration).derivative;
  const Vector k4 = evaluate(scaled(k3, h), u, acceleration).derivative;
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  // The integration's drift off the drive's speed is projected out along the heading.
  const double heading = y[2];
  const double off = u.ground_speed_mps - (std::cos(heading) * y[4] + std::sin(heading) * y[5]);
  y[4] += off * std::cos(heading);
  y[5] += off * std::sin(heading);
  for (int i = 0; i < 4; ++i) {
    s.q[i] = y[i];
    s.q_dot[i] = y[4 + i];
  }
  for (int k = 0; k < 3; ++k) s.deflection_m[k] = y[8 + k];
}

DynamicForces DrawbarDynamics::forces(const DynamicState& s, const DynamicInputs& u) const noexcept {
  Vector y{};
  for (int i = 0; i < 4; ++i) {
    y[i] = s.q[i];
    y[4 + i] = s.q_dot[i];
  }
  for (int k = 0; k < 3; ++k) y[8 + k] = s.deflection_m[k];
  return evaluate(y, u, 0.0).forces;
}

}  // namespace hitch::hil
