#pragma once
// Definitions of NmpcController; included only by the per-problem instantiation files.
#include <algorithm>

#include "components/nmpc/nmpc_controller.hpp"
#include "components/ocp/ocp_solver_impl.hpp"

namespace hitch::nmpc {

// A problem whose model needs more of the configuration than the geometry says so with model().
template <class Problem>
typename Problem::Model model_for(const NmpcConfig& config) {
  if constexpr (requires { Problem::model(config); }) {
    return Problem::model(config);
  } else {
    return typename Problem::Model(config.geometry);
  }
}

template <class Problem>
std::unique_ptr<NmpcController<Problem>> NmpcController<Problem>::create(const NmpcConfig& config,
                                                                         std::string& error) {
  error = validate(config);
  if (!error.empty()) return nullptr;
  const auto settings = Problem::settings(config);
  error = ocp::validate(settings);
  if (!error.empty()) return nullptr;
  return std::unique_ptr<NmpcController>(new NmpcController(config, settings));
}

template <class Problem>
NmpcController<Problem>::NmpcController(const NmpcConfig& config, const typename Solver::Settings& settings)
    : config_(config),
      solver_(model_for<Problem>(config), settings),
      references_(static_cast<std::size_t>(config.intervals) + 1),
      signals_(static_cast<std::size_t>(config.intervals) + 1),
      held_input_rad_(static_cast<std::size_t>(config.intervals) + 1, 0.0),
      node_force_n_(static_cast<std::size_t>(config.intervals) + 1, 0.0) {
  load_nodes();
}

template <class Problem>
void NmpcController<Problem>::set_node(int k, const NodeReference& reference, const NodeSignals& signals) noexcept {
  if (k < 0 || k > horizon()) return;
  references_[static_cast<std::size_t>(k)] = reference;
  signals_[static_cast<std::size_t>(k)] = signals;
}

template <class Problem>
void NmpcController<Problem>::set_measured_steering(const MeasuredSteering& steering) noexcept {
  measured_ = steering;
}

template <class Problem>
void NmpcController<Problem>::set_partner_plan(SteeringPlan plan, int shift) noexcept {
  if (plan.empty()) return;
  const auto last = static_cast<int>(plan.size()) - 1;
  for (int k = 0; k <= horizon(); ++k) {
    held_input_rad_[static_cast<std::size_t>(k)] = plan[static_cast<std::size_t>(std::clamp(k + shift, 0, last))](0);
  }
}

template <class Problem>
void NmpcController<Problem>::hold_partner_input(double steering_rad) noexcept {
  std::fill(held_input_rad_.begin(), held_input_rad_.end(), steering_rad);
}

template <class Problem>
void NmpcController<Problem>::load_nodes() noexcept {
  const auto n = static_cast<std::size_t>(horizon());
  if constexpr (requires { Problem::node_forces(config_, signals_, held_input_rad_, solver_.inputs(), measured_, node_force_n_, node_memory_); }) {
    // A problem whose nodes see a force predicted along the whole horizon from both plans (the
    // coupled tractor's trailer yaw acceleration): one node alone cannot difference its neighbours.
    Problem::node_forces(config_, signals_, held_input_rad_, solver_.inputs(), measured_, node_force_n_, node_memory_);
  }
  for (std::size_t k = 0; k <= n; ++k) {
    if constexpr (requires { Problem::parameters(config_, signals_[k], held_input_rad_[k], held_input_rad_[0], measured_, node_force_n_[k]); }) {
      solver_.set_parameters(static_cast<int>(k), Problem::parameters(config_, signals_[k], held_input_rad_[k],
                                                                      held_input_rad_[0], measured_, node_force_n_[k]));
    } else if constexpr (requires { Problem::parameters(config_, signals_[k], held_input_rad_[k], held_input_rad_[0], measured_); }) {
      // A problem whose nodes also depend on the horizon's start (the coupled tractor's F_0).
      solver_.set_parameters(static_cast<int>(k), Problem::parameters(config_, signals_[k], held_input_rad_[k],
                                                                      held_input_rad_[0], measured_));
    } else {
      solver_.set_parameters(static_cast<int>(k), Problem::parameters(signals_[k], held_input_rad_[k]));
    }
    if (k < n) solver_.set_stage_reference(static_cast<int>(k), Problem::stage_reference(references_[k], measured_));
  }
  solver_.set_terminal_reference(Problem::terminal_reference(references_[n]));
}

template <class Problem>
ocp::SolveStatus NmpcController<Problem>::reset(const State& x0) noexcept {
  // A reset starts from the estimate alone: a problem's memory of earlier samples (the coupled
  // tractor's lagged trailer yaw rate) is seeded again.
  node_memory_ = std::numeric_limits<double>::quiet_NaN();
  load_nodes();
  const auto measured = Problem::stage_reference(references_[0], measured_);
  return solver_.initialize(x0, measured.template tail<NU>());
}

template <class Problem>
ocp::SolveStatus NmpcController<Problem>::prepare(const ocp::SolveBudget& budget) noexcept {
  load_nodes();
  return solver_.prepare(budget);
}

template <class Problem>
ocp::RtiFeedback<NmpcController<Problem>::NU> NmpcController<Problem>::feedback(
    const State& x0, const ocp::SolveBudget& budget) noexcept {
  return solver_.feedback(x0, budget);
}

template <class Problem>
ocp::SqpResult<NmpcController<Problem>::NU> NmpcController<Problem>::solve_sqp(const State& x0,
                                                                              const ocp::SqpSettings& sqp) noexcept {
  load_nodes();
  return solver_.solve_sqp(x0, sqp);
}

}  // namespace hitch::nmpc
