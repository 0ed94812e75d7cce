#pragma once
// One of the paper's NMPC controllers (nmpc_problems.hpp) over the OCP solver: takes the
// domain data per node (references, speed, hitch angle, slips, the partner's plan), runs the
// real-time iteration (prepare, then feedback with the measured state) or a full SQP, and
// exposes the plan for the exchange between the distributed controllers.
//   using CentralizedNmpc = NmpcController<CentralizedProblem>, etc. (aliases at the end)
// After create(), nothing allocates, throws or locks.
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "components/nmpc/nmpc_config.hpp"
#include "components/nmpc/nmpc_problems.hpp"
#include "components/ocp/ocp_solver.hpp"

namespace hitch::nmpc {

using SteeringPlan = std::span<const Eigen::Matrix<double, 1, 1>>;  // one steering angle per node [rad]

template <class Problem>
class NmpcController {
 public:
  using Solver = ocp::OcpSolver<Problem>;
  using State = typename Solver::State;
  using Input = typename Solver::Input;
  static constexpr int NX = Solver::NX;
  static constexpr int NU = Solver::NU;

  // The only place that may fail: bad dimensions, negative weights, inconsistent bounds give
  // nullptr and `error` naming the offending setting.
  static std::unique_ptr<NmpcController> create(const NmpcConfig& config, std::string& error);

  int horizon() const noexcept { return solver_.horizon(); }
  const NmpcConfig& config() const noexcept { return config_; }

  // Node data, k = 0..N (out of range ignored). Used from the next prepare/solve_sqp on.
  void set_node(int k, const NodeReference& reference, const NodeSignals& signals) noexcept;
  void set_measured_steering(const MeasuredSteering& steering) noexcept;
  // The other controller's input held fixed: node k uses plan[min(k + shift, size - 1)], so a
  // plan one sample old is passed with shift 1. Ignored by problems that hold nothing.
  void set_partner_plan(SteeringPlan plan, int shift = 0) noexcept;
  void hold_partner_input(double steering_rad) noexcept;  // the same value at every node

  // Initial guess: x0 and the rollout of the measured steering. Call once before the loop.
  ocp::SolveStatus reset(const State& x0) noexcept;

  ocp::SolveStatus prepare(const ocp::SolveBudget& budget) noexcept;
  ocp::RtiFeedback<NU> feedback(const State& x0, const ocp::SolveBudget& budget) noexcept;
  ocp::SqpResult<NU> solve_sqp(const State& x0, const ocp::SqpSettings& sqp) noexcept;

  std::span<const Input> plan() const noexcept { return solver_.inputs(); }
  std::span<const State> predicted_states() const noexcept { return solver_.states(); }
  double objective() const noexcept { return solver_.objective(); }
  Solver& solver() noexcept { return solver_; }
  const Solver& solver() const noexcept { return solver_; }

 private:
  NmpcController(const NmpcConfig& config, const typename Solver::Settings& settings);
  void load_nodes() noexcept;

  NmpcConfig config_;
  Solver solver_;
  std::vector<NodeReference> references_;
  std::vector<NodeSignals> signals_;
  std::vector<double> held_input_rad_;
  std::vector<double> node_force_n_;  // per node, for problems that predict one from the plans
  double node_memory_ = std::numeric_limits<double>::quiet_NaN();  // such a problem's state across samples
  MeasuredSteering measured_{};
};

using CentralizedNmpc = NmpcController<CentralizedProblem>;
using CooperativeTractorNmpc = NmpcController<CooperativeTractorProblem>;
using IndependentTrailerNmpc = NmpcController<TrailerProblem>;
using DecentralizedTractorNmpc = NmpcController<TractorProblem>;
using DecentralizedTrailerNmpc = NmpcController<TrailerProblem>;

extern template class NmpcController<CentralizedProblem>;
extern template class NmpcController<CooperativeTractorProblem>;
extern template class NmpcController<TrailerProblem>;
extern template class NmpcController<TractorProblem>;

}  // namespace hitch::nmpc

namespace hitch::ocp {
extern template class OcpSolver<nmpc::CentralizedProblem>;
extern template class OcpSolver<nmpc::CooperativeTractorProblem>;
extern template class OcpSolver<nmpc::TrailerProblem>;
extern template class OcpSolver<nmpc::TractorProblem>;
}  // namespace hitch::ocp
