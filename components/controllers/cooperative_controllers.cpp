// cooperative_tractor (cDiNMPC, eq. 8) and cooperative_trailer (iDiNMPC, eq. 10): the two
// halves of the cooperative set, each a component with its own solver, exchanging their
// planned steering through ports (controller_set.hpp describes the exchange and its delay).
#include "components/controllers/cooperative_controllers.hpp"

#include <cstddef>
#include <algorithm>

namespace hitch::controllers {
namespace {

// RTI solves run to the QP's own convergence; the deadline is the runtime's budget.
const ocp::SolveBudget kBudget{};

ocp::SolveStatus worse(ocp::SolveStatus a, ocp::SolveStatus b) noexcept {
  return a != ocp::SolveStatus::kSuccess ? a : b;
}

// The halves that predict the whole vehicle (nx 6) and take its whole state.
template <class Nmpc>
constexpr bool kWholeVehicle = Nmpc::NX == 6;

template <class Plan>
double next_of(const Plan& plan) noexcept {
  return plan[plan.size() > 1 ? 1 : 0](0);
}

}  // namespace

template <class Nmpc>
CooperativeHalf<Nmpc>::CooperativeHalf(const vehicle_ports::VehicleSetup& setup, bool tractor)
    : ControllerComponent(setup, supervisor::ControllerSet::kCooperative,
                          tractor ? vehicle_ports::kControlsTractor : vehicle_ports::kControlsTrailer),
      tractor_(tractor) {
  // The plan sample has padding after `valid`: replay compares its fields.
  using P = vehicle_ports::PlanSample;
  plan.replay_compares(offsetof(P, valid), sizeof(P::valid));
  plan.replay_compares(offsetof(P, steps), sizeof(P::steps));
  plan.replay_compares(offsetof(P, reset_ns), sizeof(P::reset_ns));
  plan.replay_compares(offsetof(P, steering_rad), sizeof(P::steering_rad));
}

template <class Nmpc>
rt::ReturnCode CooperativeHalf<Nmpc>::create_controller(std::string& error) {
  controller_ = Nmpc::create(setup_.stack.nmpc, error);
  if (!controller_) return rt::ReturnCode::error;
  partner_.resize(static_cast<std::size_t>(controller_->horizon()));
  return rt::ReturnCode::ok;
}

template <class Nmpc>
void CooperativeHalf<Nmpc>::set_measured_steering(const nmpc::MeasuredSteering& m) noexcept {
  controller_->set_measured_steering(m);
  // The partner's plan of the previous sample since our common (re)start, shifted by one
  // interval; before it exists, the partner's measured steering held.
  const auto& p = partner_plan.value();
  have_partner_ = partner_plan.has_value() && p.valid && p.reset_ns == reset_ns_ &&
                  p.steps == static_cast<int>(partner_.size());
  if (!have_partner_) controller_->hold_partner_input(tractor_ ? m.trailer_rad : m.tractor_rad);
}

template <class Nmpc>
ocp::SolveStatus CooperativeHalf<Nmpc>::reset(const State& x0, std::int64_t now_ns) noexcept {
  reset_ns_ = now_ns;
  have_partner_ = false;
  const auto& m = nodes.value();
  controller_->hold_partner_input(tractor_ ? m.measured_trailer_steering_rad : m.measured_tractor_steering_rad);
  if constexpr (kWholeVehicle<Nmpc>) {
    return controller_->reset(x0);
  } else {
    return controller_->reset(x0.tail<3>());
  }
}

template <class Nmpc>
ocp::SolveStatus CooperativeHalf<Nmpc>::solve(const State& x0, vehicle_ports::ReferencesSample& out,
                                              vehicle_ports::ReferencesSample& shifted) noexcept {
  if (have_partner_) {
    const auto& p = partner_plan.value();
    for (std::size_t j = 0; j < partner_.size(); ++j) partner_[j](0) = p.steering_rad[j];
    controller_->set_partner_plan(partner_, 1);
  }
  const auto prepared = controller_->prepare(kBudget);
  ocp::SolveStatus status;
  double input = 0.0;
  if constexpr (kWholeVehicle<Nmpc>) {
    const auto feedback = controller_->feedback(x0, kBudget);
    input = feedback.input(0);
    status = worse(prepared, feedback.status);
  } else {
    const typename Nmpc::State xi = x0.tail<3>();
    const auto feedback = controller_->feedback(xi, kBudget);
    input = feedback.input(0);
    status = worse(prepared, feedback.status);
  }
  const auto planned = controller_->plan();
  (tractor_ ? out.tractor_rad : out.trailer_rad) = input;
  (tractor_ ? shifted.tractor_rad : shifted.trailer_rad) = next_of(planned);
  vehicle_ports::PlanSample own;
  own.valid = true;
  own.reset_ns = reset_ns_;
  own.steps = static_cast<int>(std::min<std::size_t>(planned.size(), vehicle_ports::kMaxPlan));
  for (int j = 0; j < own.steps; ++j) own.steering_rad[static_cast<std::size_t>(j)] = planned[static_cast<std::size_t>(j)](0);
  plan.write(own);
  return status;
}

template class CooperativeHalf<nmpc::CooperativeTractorNmpc>;
template class CooperativeHalf<nmpc::IndependentTrailerNmpc>;
template class CooperativeHalf<nmpc::CoupledTractorNmpc>;

}  // namespace hitch::controllers
