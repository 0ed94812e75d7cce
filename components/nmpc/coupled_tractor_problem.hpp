#pragma once
// cDiNMPC (eq. 8) on the coupled tractor model (components/model/coupled_tractor_model.hpp): the
// cooperative tractor's problem when it predicts the drawbar's reaction from the trailer's
// shared plan. Cost, bounds and outputs are CooperativeTractorProblem's; the model differs, and
// its parameters add the drawbar force of now (F_0), from which it predicts the change.
#include "components/model/coupled_tractor_model.hpp"
#include "components/nmpc/nmpc_controller.hpp"
#include "components/nmpc/nmpc_problems.hpp"

namespace hitch::nmpc {

struct CoupledTractorProblem : WholeVehicleOutputs<model::CoupledTractorModel> {
  static constexpr bool kHoldsPartnerInput = true;  // the trailer's predicted delta_i
  static Model model(const NmpcConfig& c) { return Model(c.geometry, c.drawbar); }
  // Node k's parameters: eq. (8)'s, and F_0, the drawbar force of now (the tractor's measured
  // steering, the trailer's plan for now, node k's measured hitch angle and slips), so that the
  // model predicts the push's change along the trailer's plan.
  static Model::Parameters parameters(const NmpcConfig& c, const NodeSignals& s, double held_trailer_steer_rad,
                                      double trailer_steer_now_rad, const MeasuredSteering& m) noexcept {
    const model::CommonParameters common = common_parameters(s);
    Model::Parameters p;
    p << common, held_trailer_steer_rad, model(c).baseline_drawbar_n(m.tractor_rad, trailer_steer_now_rad, common);
    return p;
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
