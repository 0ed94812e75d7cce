#include "app/distributed/trailer_side.hpp"

#include <algorithm>
#include <cmath>

#include "app/distributed/message_limits.hpp"

namespace hitch::distributed {
namespace {

const ocp::SolveBudget kTrailerBudget{};  // as the single-process set: RTI to the QP's own convergence

bool finite_node(const hitch_msg_DistributedNode& n) noexcept {
  for (double v : {n.tractor_x_m, n.tractor_y_m, n.tractor_yaw_rad, n.trailer_x_m, n.trailer_y_m, n.trailer_yaw_rad,
                   n.speed_mps, n.hitch_angle_rad, n.slip_mu, n.slip_kappa, n.slip_eta}) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

const char* to_string(RequestRefusal refusal) noexcept {
  switch (refusal) {
    case RequestRefusal::kAccepted: return "accepted";
    case RequestRefusal::kNodeCount: return "node count is not horizon + 1";
    case RequestRefusal::kPlanSteps: return "tractor plan step count out of range";
    case RequestRefusal::kPlanFromFuture: return "tractor plan computed after the request's sample";
    case RequestRefusal::kNonFinite: return "non-finite value in the request";
  }
  return "unknown";
}

std::unique_ptr<TrailerSide> TrailerSide::create(const nmpc::NmpcConfig& config, std::string& error) {
  if (!horizon_fits_messages(config, error)) return nullptr;
  auto trailer = nmpc::IndependentTrailerNmpc::create(config, error);
  if (!trailer) return nullptr;
  return std::unique_ptr<TrailerSide>(new TrailerSide(std::move(trailer)));
}

TrailerSide::TrailerSide(std::unique_ptr<nmpc::IndependentTrailerNmpc> trailer)
    : trailer_(std::move(trailer)), tractor_plan_(kMaxPlanSteps) {}

RequestRefusal TrailerSide::check(const hitch_msg_TrailerRequest& r) const noexcept {
  if (r.nodes != horizon() + 1) return RequestRefusal::kNodeCount;
  if (r.tractor_plan_valid) {
    if (r.tractor_plan_steps == 0 || r.tractor_plan_steps > kMaxPlanSteps) {
      return RequestRefusal::kPlanSteps;
    }
    if (r.tractor_plan_sample > r.sample) return RequestRefusal::kPlanFromFuture;
    for (std::uint16_t j = 0; j < r.tractor_plan_steps; ++j) {
      if (!std::isfinite(r.tractor_plan_rad[j])) return RequestRefusal::kNonFinite;
    }
  }
  for (double v : {r.trailer_x0[0], r.trailer_x0[1], r.trailer_x0[2], r.measured_tractor_rad, r.measured_trailer_rad}) {
    if (!std::isfinite(v)) return RequestRefusal::kNonFinite;
  }
  for (std::uint16_t k = 0; k < r.nodes; ++k) {
    if (!finite_node(r.node[k])) return RequestRefusal::kNonFinite;
  }
  return RequestRefusal::kAccepted;
}

RequestRefusal TrailerSide::answer(const hitch_msg_TrailerRequest& r, hitch_msg_TrailerPlan& reply,
                                   const ocp::SolverClock* clock) noexcept {
  reply.sample = r.sample;
  reply.request_stamp_ns = r.stamp_ns;
  reply.solve_ns = 0;
  reply.steps = 0;
  reply.steer_now_rad = 0.0;
  const RequestRefusal refusal = check(r);
  reply.request_status = static_cast<std::uint8_t>(refusal);
  if (refusal != RequestRefusal::kAccepted) {
    ++refused_;
    reply.solver_status = static_cast<std::uint8_t>(ocp::SolveStatus::kNonFiniteInput);
    return refusal;
  }
  for (int k = 0; k < r.nodes; ++k) {
    const hitch_msg_DistributedNode& n = r.node[k];
    trailer_->set_node(k, {n.tractor_x_m, n.tractor_y_m, n.tractor_yaw_rad, n.trailer_x_m, n.trailer_y_m, n.trailer_yaw_rad},
                       {n.speed_mps, n.hitch_angle_rad, n.slip_mu, n.slip_kappa, n.slip_eta});
  }
  trailer_->set_measured_steering({r.measured_tractor_rad, r.measured_trailer_rad});
  // The single-process set's order: the held input before reset (whose rollout uses it), the
  // partner's plan after it.
  if (!r.tractor_plan_valid) trailer_->hold_partner_input(r.measured_tractor_rad);
  const nmpc::IndependentTrailerNmpc::State x0(r.trailer_x0[0], r.trailer_x0[1], r.trailer_x0[2]);
  const ocp::SolveStatus reset_status = r.reset ? trailer_->reset(x0) : ocp::SolveStatus::kSuccess;
  if (r.tractor_plan_valid) {
    for (std::uint16_t j = 0; j < r.tractor_plan_steps; ++j) tractor_plan_[j](0) = r.tractor_plan_rad[j];
    trailer_->set_partner_plan({tractor_plan_.data(), r.tractor_plan_steps},
                               static_cast<int>(r.sample - r.tractor_plan_sample));
  }
  const std::int64_t t0 = clock ? clock->now_ns() : 0;
  const ocp::SolveStatus prepared = trailer_->prepare(kTrailerBudget);
  const auto feedback = trailer_->feedback(x0, kTrailerBudget);
  reply.solve_ns = clock ? clock->now_ns() - t0 : 0;
  // The worst of reset, prepare and feedback: the tractor has no other way to see a failed reset.
  const ocp::SolveStatus status = reset_status != ocp::SolveStatus::kSuccess ? reset_status
                                  : prepared != ocp::SolveStatus::kSuccess   ? prepared
                                                                             : feedback.status;
  reply.solver_status = static_cast<std::uint8_t>(status);
  reply.steer_now_rad = feedback.input(0);
  const auto plan = trailer_->plan();
  reply.steps = static_cast<std::uint16_t>(std::min<std::size_t>(plan.size(), kMaxPlanSteps));
  for (std::uint16_t j = 0; j < reply.steps; ++j) reply.steer_rad[j] = plan[j](0);
  ++answered_;
  return refusal;
}

}  // namespace hitch::distributed
