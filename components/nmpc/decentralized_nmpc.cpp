#include "components/nmpc/decentralized_nmpc.hpp"

namespace hitch::nmpc {
namespace {
ocp::SolveStatus worse(ocp::SolveStatus tractor, ocp::SolveStatus trailer) noexcept {
  return tractor != ocp::SolveStatus::kSuccess ? tractor : trailer;
}
}  // namespace

std::unique_ptr<DecentralizedNmpc> DecentralizedNmpc::create(const NmpcConfig& config, std::string& error) {
  auto tractor = DecentralizedTractorNmpc::create(config, error);
  if (!tractor) return nullptr;
  auto trailer = DecentralizedTrailerNmpc::create(config, error);
  if (!trailer) return nullptr;
  return std::unique_ptr<DecentralizedNmpc>(new DecentralizedNmpc(std::move(tractor), std::move(trailer)));
}

void DecentralizedNmpc::set_node(int k, const NodeReference& reference, const NodeSignals& signals) noexcept {
  tractor_->set_node(k, reference, signals);
  trailer_->set_node(k, reference, signals);
}

void DecentralizedNmpc::set_measured_steering(const MeasuredSteering& steering) noexcept {
  tractor_->set_measured_steering(steering);
  trailer_->set_measured_steering(steering);
  trailer_->hold_partner_input(steering.tractor_rad);
}

ocp::SolveStatus DecentralizedNmpc::reset(const State& x0) noexcept {
  return worse(tractor_->reset(x0.head<3>()), trailer_->reset(x0.tail<3>()));
}

ocp::SolveStatus DecentralizedNmpc::prepare(const ocp::SolveBudget& budget) noexcept {
  const auto tractor = tractor_->prepare(budget);
  return worse(tractor, trailer_->prepare(budget));
}

DecentralizedFeedback DecentralizedNmpc::feedback(const State& x0, const ocp::SolveBudget& budget) noexcept {
  DecentralizedFeedback out;
  out.tractor = tractor_->feedback(x0.head<3>(), budget);
  out.trailer = trailer_->feedback(x0.tail<3>(), budget);
  out.status = worse(out.tractor.status, out.trailer.status);
  out.input << out.tractor.input(0), out.trailer.input(0);
  return out;
}

}  // namespace hitch::nmpc
