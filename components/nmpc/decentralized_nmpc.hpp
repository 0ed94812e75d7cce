#pragma once
// Decentralized NMPC (paper section 3): a tractor controller with J1 over f1 and a trailer
// controller with J2 over f2, each ignoring the other's plan. The trailer holds the tractor's
// last measured steering at every node; the interaction is a disturbance to both.
#include "components/nmpc/nmpc_controller.hpp"

namespace hitch::nmpc {

struct DecentralizedFeedback {
  ocp::SolveStatus status = ocp::SolveStatus::kNonFiniteInput;  // the tractor's unless it succeeded
  Eigen::Vector2d input = Eigen::Vector2d::Zero();                // (delta_t, delta_i)
  ocp::RtiFeedback<1> tractor;
  ocp::RtiFeedback<1> trailer;
};

class DecentralizedNmpc {
 public:
  using State = model::TractorTrailerModel::State;

  // nullptr and `error` when either half's configuration is invalid.
  static std::unique_ptr<DecentralizedNmpc> create(const NmpcConfig& config, std::string& error);

  int horizon() const noexcept { return tractor_->horizon(); }
  const NmpcConfig& config() const noexcept { return tractor_->config(); }
  void set_node(int k, const NodeReference& reference, const NodeSignals& signals) noexcept;
  void set_measured_steering(const MeasuredSteering& steering) noexcept;
  ocp::SolveStatus reset(const State& x0) noexcept;
  // The worse of the two statuses (the tractor's first).
  ocp::SolveStatus prepare(const ocp::SolveBudget& budget) noexcept;
  DecentralizedFeedback feedback(const State& x0, const ocp::SolveBudget& budget) noexcept;

  DecentralizedTractorNmpc& tractor() noexcept { return *tractor_; }
  DecentralizedTrailerNmpc& trailer() noexcept { return *trailer_; }

 private:
  DecentralizedNmpc(std::unique_ptr<DecentralizedTractorNmpc> tractor, std::unique_ptr<DecentralizedTrailerNmpc> trailer)
      : tractor_(std::move(tractor)), trailer_(std::move(trailer)) {}

  std::unique_ptr<DecentralizedTractorNmpc> tractor_;
  std::unique_ptr<DecentralizedTrailerNmpc> trailer_;
};

}  // namespace hitch::nmpc
