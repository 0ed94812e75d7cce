#pragma once
// The tractor process's controller: the cDiNMPC (paper eq. 8) and the bookkeeping of the
// exchange with the trailer process, with the single-process cooperative set's rule
// (components/control_stack/controller_set.hpp). At sample k:
//   1. request(k): what the trailer needs (its x0, every node's references and signals, the
//      measured steering and the tractor's plan of k-1), filled from set_node/set_measured_steering;
//   2. solve(k): the tractor's RTI holding the newest trailer plan accepted so far, shifted by
//      the samples since it was computed (1 when the trailer answers every sample in time);
//      before any trailer plan it holds the measured trailer steering;
//   3. accept(plan): the trailer's answer; trailer_steering(k) is its delta_i for sample k, or,
//      when the plan of k did not come, the newest plan shifted to k, or the measured steering.
// After create(), nothing allocates, throws or locks.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/distributed/sample_controller.hpp"
#include "components/nmpc/nmpc_controller.hpp"
#include "framework/dds/topics.hpp"

namespace hitch::distributed {

struct TractorSolve {
  double tractor_rad = 0.0;
  ocp::SolveStatus status = ocp::SolveStatus::kNonFiniteInput;
  std::int64_t solve_ns = 0;
};

class TractorSide {
 public:
  static std::unique_ptr<TractorSide> create(const nmpc::NmpcConfig& config, std::string& error);

  int horizon() const noexcept { return tractor_->horizon(); }
  void set_node(int k, const nmpc::NodeReference& reference, const nmpc::NodeSignals& signals) noexcept;
  void set_measured_steering(const nmpc::MeasuredSteering& steering) noexcept;
  // Initial guess from x0; forgets both partners' plans (the next request asks the trailer to reset).
  ocp::SolveStatus reset(const State& x0) noexcept;

  const hitch_msg_TrailerRequest& request(std::uint32_t sample, const State& x0, std::int64_t stamp_ns) noexcept;
  TractorSolve solve(std::uint32_t sample, const State& x0, const ocp::SolverClock* timing_clock) noexcept;
  // False (and ignored) when refused by the trailer, malformed, older than the newest accepted
  // plan, from before the last reset or from a sample not yet requested.
  bool accept(const hitch_msg_TrailerPlan& plan) noexcept;

  bool have_trailer_plan() const noexcept { return have_trailer_plan_; }
  std::uint32_t trailer_plan_sample() const noexcept { return trailer_plan_sample_; }
  double trailer_steering(std::uint32_t sample) const noexcept;
  // The newest accepted trailer plan's solver status (kSuccess before any plan).
  ocp::SolveStatus trailer_status() const noexcept { return trailer_status_; }

 private:
  explicit TractorSide(std::unique_ptr<nmpc::CooperativeTractorNmpc> tractor);

  std::unique_ptr<nmpc::CooperativeTractorNmpc> tractor_;
  hitch_msg_TrailerRequest request_{};
  std::vector<Eigen::Matrix<double, 1, 1>> trailer_plan_;
  std::uint16_t trailer_plan_steps_ = 0;
  std::uint32_t trailer_plan_sample_ = 0;
  double trailer_now_rad_ = 0.0;  // the newest plan's delta_i for its own sample
  bool have_trailer_plan_ = false;
  ocp::SolveStatus trailer_status_ = ocp::SolveStatus::kSuccess;
  bool reset_pending_ = false;
  std::uint32_t reset_sample_ = 0;   // plans of samples before this one predate the last reset
  std::uint32_t last_requested_ = 0;
  bool requested_any_ = false;
  nmpc::MeasuredSteering measured_{};
};

}  // namespace hitch::distributed
