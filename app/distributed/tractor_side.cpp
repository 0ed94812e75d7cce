#include "app/distributed/tractor_side.hpp"

#include <algorithm>
#include <cmath>

#include "app/distributed/message_limits.hpp"

namespace hitch::distributed {
namespace {

const ocp::SolveBudget kTractorBudget{};

}  // namespace

std::unique_ptr<TractorSide> TractorSide::create(const nmpc::NmpcConfig& config, std::string& error) {
  if (!horizon_fits_messages(config, error)) return nullptr;
  auto tractor = nmpc::CooperativeTractorNmpc::create(config, error);
  if (!tractor) return nullptr;
  return std::unique_ptr<TractorSide>(new TractorSide(std::move(tractor)));
}

TractorSide::TractorSide(std::unique_ptr<nmpc::CooperativeTractorNmpc> tractor)
    : tractor_(std::move(tractor)), trailer_plan_(kMaxPlanSteps) {
  request_.nodes = static_cast<std::uint16_t>(tractor_->horizon() + 1);
}

void TractorSide::set_node(int k, const nmpc::NodeReference& r, const nmpc::NodeSignals& s) noexcept {
  tractor_->set_node(k, r, s);
  if (k < 0 || k > horizon()) return;
  request_.node[k] = {r.tractor_x_m,  r.tractor_y_m,      r.tractor_yaw_rad,   r.trailer_x_m,
                      r.trailer_y_m,  r.trailer_yaw_rad,  s.speed_mps,         s.hitch_angle_rad,
                      s.longitudinal_slip, s.tractor_side_slip, s.trailer_side_slip};
}

void TractorSide::set_measured_steering(const nmpc::MeasuredSteering& m) noexcept {
  tractor_->set_measured_steering(m);
  measured_ = m;
  request_.measured_tractor_rad = m.tractor_rad;
  request_.measured_trailer_rad = m.trailer_rad;
  if (!have_trailer_plan_) tractor_->hold_partner_input(m.trailer_rad);
}

ocp::SolveStatus TractorSide::reset(const State& x0) noexcept {
  have_trailer_plan_ = false;
  request_.tractor_plan_valid = false;
  reset_pending_ = true;
  reset_sample_ = requested_any_ ? last_requested_ + 1 : 0;
  return tractor_->reset(x0);
}

const hitch_msg_TrailerRequest& TractorSide::request(std::uint32_t sample, const State& x0, std::int64_t stamp_ns) noexcept {
  request_.sample = sample;
  request_.stamp_ns = stamp_ns;
  request_.reset = reset_pending_;
  if (reset_pending_) reset_sample_ = sample;
  reset_pending_ = false;
  request_.trailer_x0[0] = x0(3);
  request_.trailer_x0[1] = x0(4);
  request_.trailer_x0[2] = x0(5);
  last_requested_ = sample;
  requested_any_ = true;
  return request_;
}

TractorSolve TractorSide::solve(std::uint32_t sample, const State& x0, const ocp::SolverClock* clock) noexcept {
  if (have_trailer_plan_) {
    tractor_->set_partner_plan({trailer_plan_.data(), trailer_plan_steps_}, static_cast<int>(sample - trailer_plan_sample_));
  }
  TractorSolve out;
  const std::int64_t t0 = clock ? clock->now_ns() : 0;
  const ocp::SolveStatus prepared = tractor_->prepare(kTractorBudget);
  const auto feedback = tractor_->feedback(x0, kTractorBudget);
  out.solve_ns = clock ? clock->now_ns() - t0 : 0;
  out.tractor_rad = feedback.input(0);
  out.status = prepared != ocp::SolveStatus::kSuccess ? prepared : feedback.status;
  // The plan goes to the trailer with the next request, for it to use at sample + 1.
  const auto plan = tractor_->plan();
  request_.tractor_plan_steps = static_cast<std::uint16_t>(std::min<std::size_t>(plan.size(), kMaxPlanSteps));
  for (std::uint16_t j = 0; j < request_.tractor_plan_steps; ++j) request_.tractor_plan_rad[j] = plan[j](0);
  request_.tractor_plan_sample = sample;
  request_.tractor_plan_valid = true;
  return out;
}

bool TractorSide::accept(const hitch_msg_TrailerPlan& plan) noexcept {
  if (plan.request_status != 0 || plan.steps == 0 || plan.steps > kMaxPlanSteps) return false;
  if (plan.solver_status > static_cast<std::uint8_t>(ocp::SolveStatus::kTimeout)) return false;
  if (!requested_any_ || plan.sample > last_requested_ || plan.sample < reset_sample_) return false;
  if (have_trailer_plan_ && plan.sample <= trailer_plan_sample_) return false;
  if (!std::isfinite(plan.steer_now_rad)) return false;
  for (std::uint16_t j = 0; j < plan.steps; ++j) {
    if (!std::isfinite(plan.steer_rad[j])) return false;
  }
  for (std::uint16_t j = 0; j < plan.steps; ++j) trailer_plan_[j](0) = plan.steer_rad[j];
  trailer_plan_steps_ = plan.steps;
  trailer_plan_sample_ = plan.sample;
  trailer_now_rad_ = plan.steer_now_rad;
  trailer_status_ = static_cast<ocp::SolveStatus>(plan.solver_status);
  have_trailer_plan_ = true;
  return true;
}

double TractorSide::trailer_steering(std::uint32_t sample) const noexcept {
  if (!have_trailer_plan_ || sample < trailer_plan_sample_) return measured_.trailer_rad;
  if (sample == trailer_plan_sample_) return trailer_now_rad_;
  const std::uint32_t shift = std::min<std::uint32_t>(sample - trailer_plan_sample_, trailer_plan_steps_ - 1u);
  return trailer_plan_[shift](0);
}

}  // namespace hitch::distributed
