#pragma once
// cDiNMPC (eq. 8) on the coupled tractor model (components/model/coupled_tractor_model.hpp): the
// cooperative tractor's problem when it predicts the drawbar's reaction from the trailer's
// shared plan. Cost, bounds and outputs are CooperativeTractorProblem's; the model differs, and
// its parameters add the drawbar force of now (F_0), from which it predicts the change.
#include <algorithm>
#include <cmath>
#include <span>

#include "components/model/coupled_tractor_model.hpp"
#include "components/nmpc/nmpc_controller.hpp"
#include "components/nmpc/nmpc_problems.hpp"

namespace hitch::nmpc {

struct CoupledTractorProblem : WholeVehicleOutputs<model::CoupledTractorModel> {
  static constexpr double kLagSpeedFloorMps = 0.3;  // below it the lag stops growing
  static constexpr bool kHoldsPartnerInput = true;  // the trailer's predicted delta_i
  static Model model(const NmpcConfig& c) { return Model(c.geometry, c.drawbar); }
  // Node k's parameters: eq. (8)'s, F_a (node_forces) and F_0, the drawbar force of now (the tractor's measured
  // steering, the trailer's plan for now, node k's measured hitch angle and slips), so that the
  // model predicts the push's change along the trailer's plan.
  static Model::Parameters parameters(const NmpcConfig& c, const NodeSignals& s, double held_trailer_steer_rad,
                                      double trailer_steer_now_rad, const MeasuredSteering& m,
                                      double yaw_acceleration_force_n) noexcept {
    const model::CommonParameters common = common_parameters(s);
    Model::Parameters p;
    p << common, held_trailer_steer_rad, model(c).baseline_drawbar_n(m.tractor_rad, trailer_steer_now_rad, common),
        yaw_acceleration_force_n;
    return p;
  }
  // F_a per node (coupled_tractor_model.hpp): the change from now of the pin's force that eq. (1)'s
  // held hitch angle leaves out, from the trailer's yaw dynamics along both plans. The hitch angle
  // is propagated from the estimated one with the tractor's last plan (node 0 the measured
  // steering) and the trailer's shared plan, beta' = theta' - psi'; the
  // trailer's yaw rate follows eq. (1)'s with the lag tau = trailer_yaw_lag_m / (mu v),
  // psi'' = (psi'_kin(beta) - psi') / tau, carried across samples in trailer_yaw_rate_rad_per_s
  // (midpoint steps of one interval). The force is the pin's share of the lagged centripetal force
  // and of the yaw acceleration, less the model's own quasi-static term at the held hitch angle,
  // less the same at now (the estimated kappa holds the push of now, as with F_0).
  static void node_forces(const NmpcConfig& c, std::span<const NodeSignals> s, std::span<const double> held,
                          std::span<const Model::Input> tractor_plan, const MeasuredSteering& m,
                          std::span<double> out, double& trailer_yaw_rate_rad_per_s) noexcept {
    const auto n = static_cast<int>(out.size()) - 1;
    if (n < 1 || tractor_plan.empty()) {
      std::fill(out.begin(), out.end(), 0.0);
      return;
    }
    const Model vehicle = model(c);
    const auto& gains = vehicle.gains();
    const double h = c.interval_s;
    const int last = static_cast<int>(tractor_plan.size()) - 1;
    auto steer_at = [&](int k) {
      return k == 0 ? m.tractor_rad : tractor_plan[static_cast<std::size_t>(std::clamp(k, 0, last))](0);
    };
    const model::CommonParameters now = common_parameters(s[0]);
    const double speed = now(model::kSpeed) * now(model::kLongitudinalSlip);
    const double tau = std::max(c.drawbar.trailer_yaw_lag_m / std::max(std::abs(speed), kLagSpeedFloorMps), h);
    const double kinematic_now = vehicle.yaw_rates(m.tractor_rad, held[0], now).trailer_rad_per_s;
    if (!std::isfinite(trailer_yaw_rate_rad_per_s)) trailer_yaw_rate_rad_per_s = kinematic_now;
    trailer_yaw_rate_rad_per_s += (1.0 - std::exp(-h / tau)) * (kinematic_now - trailer_yaw_rate_rad_per_s);
    double beta = s[0].hitch_angle_rad;
    double rate = trailer_yaw_rate_rad_per_s;
    for (int k = 0; k <= n; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      const model::CommonParameters node = common_parameters(s[ks]);
      model::CommonParameters at = node;
      at(model::kHitchAngle) = beta;
      const double steer = steer_at(k);
      const auto r0 = vehicle.yaw_rates(steer, held[ks], at);
      const double held_rate = vehicle.yaw_rates(steer, held[ks], node).trailer_rad_per_s;
      const double node_speed = node(model::kSpeed) * node(model::kLongitudinalSlip);
      out[ks] = -gains.pin_mass_kg * node_speed * (rate - held_rate) -
                gains.yaw_acceleration_kg_m * (r0.trailer_rad_per_s - rate) / tau;
      const double beta_mid = beta + 0.5 * h * (r0.tractor_rad_per_s - rate);
      const double rate_mid = rate + 0.5 * h * (r0.trailer_rad_per_s - rate) / tau;
      at(model::kHitchAngle) = beta_mid;
      const auto r1 = vehicle.yaw_rates(steer, held[ks], at);
      beta += h * (r1.tractor_rad_per_s - rate_mid);
      rate += h * (r1.trailer_rad_per_s - rate_mid) / tau;
    }
    const double first = out[0];
    for (auto& f : out) f -= first;
  }
  static StageOutput stage_reference(const NodeReference& r, const MeasuredSteering& m) noexcept {
    return CooperativeTractorProblem::stage_reference(r, m);
  }
  static ocp::OcpSettings<CoupledTractorProblem> settings(const NmpcConfig& c) {
    const auto kinematic = CooperativeTractorProblem::settings(c);
    auto s = base_settings<CoupledTractorProblem>(c);
    s.stage_weight = kinematic.stage_weight;
    s.terminal_weight = kinematic.terminal_weight;
    s.input_upper = kinematic.input_upper;
    s.input_lower = kinematic.input_lower;
    s.state_lower = kinematic.state_lower;
    s.state_upper = kinematic.state_upper;
    s.slack_linear = kinematic.slack_linear;
    s.slack_quadratic = kinematic.slack_quadratic;
    s.initial_state_fixed = kinematic.initial_state_fixed;
    return s;
  }
};

using CoupledTractorNmpc = NmpcController<CoupledTractorProblem>;
extern template class NmpcController<CoupledTractorProblem>;

}  // namespace hitch::nmpc

namespace hitch::ocp {
extern template class OcpSolver<nmpc::CoupledTractorProblem>;
}  // namespace hitch::ocp
