#pragma once
// Configuration of a multiple-shooting optimal control problem with nonlinear least-squares
// costs, generic over a Problem type that supplies:
//   using Model = ...;                             a model view (components/model/)
//   static constexpr int kStageOutputs, kTerminalOutputs;
//   static void stage_output(const Model::State&, const Model::Input&, const Model::Parameters&,
//                            Eigen::Matrix<double, NY, 1>& y, Eigen::Matrix<double, NY, NX>& y_x,
//                            Eigen::Matrix<double, NY, NU>& y_u) noexcept;
//   static void terminal_output(const Model::State&, const Model::Parameters&,
//                               Eigen::Matrix<double, NYN, 1>& y, Eigen::Matrix<double, NYN, NX>& y_x) noexcept;
// The cost is sum_k 0.5 |y_k - y_ref_k|^2_W + 0.5 |y_N - y_ref_N|^2_WN (+ prior, + soft bounds).
#include <Eigen/Core>

#include <cmath>
#include <string>

#include "components/ocp/qp.hpp"

namespace hitch::ocp {

template <class Problem>
struct OcpSettings {
  using Model = typename Problem::Model;
  static constexpr int NX = Model::kStates;
  static constexpr int NU = Model::kInputs;
  static constexpr int NY = Problem::kStageOutputs;
  static constexpr int NYN = Problem::kTerminalOutputs;
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;

  int horizon = 15;            // shooting intervals N
  double interval_s = 0.2;
  int integrator_substeps = 1;  // RK4 steps per interval
  Eigen::Matrix<double, NY, 1> stage_weight = Eigen::Matrix<double, NY, 1>::Ones();
  Eigen::Matrix<double, NYN, 1> terminal_weight = Eigen::Matrix<double, NYN, 1>::Ones();
  VecU input_lower = VecU::Constant(-kInfinity);  // hard bounds
  VecU input_upper = VecU::Constant(kInfinity);
  VecX state_lower = VecX::Constant(-kInfinity);  // soft bounds on x_1..x_N (and x_0 if free)
  VecX state_upper = VecX::Constant(kInfinity);
  VecX slack_linear = VecX::Constant(1e2);
  VecX slack_quadratic = VecX::Constant(1e4);
  // Fixed: x_0 is the measured state (control). Free: x_0 is a decision variable with the
  // quadratic prior 0.5 |x_0 - prior|^2_P (estimation, the arrival cost).
  bool initial_state_fixed = true;
};

namespace detail {
template <class Derived>
bool all_finite_nonnegative(const Eigen::MatrixBase<Derived>& m) {
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    const double value = m.derived().coeff(i);
    if (!std::isfinite(value) || value < 0.0) return false;
  }
  return true;
}
template <class Derived>
bool ordered(const Eigen::MatrixBase<Derived>& lower, const Eigen::MatrixBase<Derived>& upper) {
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (std::isnan(lower.derived().coeff(i)) || std::isnan(upper.derived().coeff(i)) ||
        lower.derived().coeff(i) > upper.derived().coeff(i)) {
      return false;
    }
  }
  return true;
}
}  // namespace detail

// An empty string if the settings are usable, else what is wrong (set-up time only).
template <class Problem>
std::string validate(const OcpSettings<Problem>& s) {
  if (s.horizon < 1) return "horizon must be at least one interval, got " + std::to_string(s.horizon);
  if (!std::isfinite(s.interval_s) || s.interval_s <= 0.0) return "interval_s must be positive and finite";
  if (s.integrator_substeps < 1) return "integrator_substeps must be at least 1";
  if (!detail::all_finite_nonnegative(s.stage_weight)) return "stage weights must be finite and >= 0";
  if (!detail::all_finite_nonnegative(s.terminal_weight)) return "terminal weights must be finite and >= 0";
  if (!detail::ordered(s.input_lower, s.input_upper)) return "input bounds must satisfy lower <= upper";
  if (!detail::ordered(s.state_lower, s.state_upper)) return "state bounds must satisfy lower <= upper";
  if (!detail::all_finite_nonnegative(s.slack_linear) || !detail::all_finite_nonnegative(s.slack_quadratic)) {
    return "slack penalties must be finite and >= 0";
  }
  return {};
}

}  // namespace hitch::ocp
