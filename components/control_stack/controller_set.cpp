#include "components/control_stack/controller_set.hpp"

#include <algorithm>
#include <vector>

#include "components/nmpc/decentralized_nmpc.hpp"
#include "components/nmpc/nmpc_controller.hpp"

namespace hitch::control_stack {
namespace {

using ocp::SolveStatus;

SolveStatus worse(SolveStatus a, SolveStatus b) noexcept { return a != SolveStatus::kSuccess ? a : b; }

// RTI solves run to the QP's own convergence; no deadline, so lockstep runs replay bit for bit.
const ocp::SolveBudget kBudget{};

std::int64_t now_or_zero(const ocp::SolverClock* clock) noexcept { return clock ? clock->now_ns() : 0; }

// Node 1 of a plan, or node 0 of a one-interval horizon.
template <class Plan>
const auto& next_of(const Plan& plan) noexcept {
  return plan[plan.size() > 1 ? 1 : 0];
}

// Copies input `input_index` of each node of a plan into out.
template <class Plan>
int copy_plan(const Plan& plan, int input_index, std::span<double> out) noexcept {
  const std::size_t n = std::min(plan.size(), out.size());
  for (std::size_t j = 0; j < n; ++j) out[j] = plan[j](input_index);
  return static_cast<int>(n);
}

template <class Controller>
SolveStatus rti(Controller& controller, const typename Controller::State& x0, double& input_rad, int input_index,
                int& qp_iterations) noexcept {
  const auto prepared = controller.prepare(kBudget);
  const int prepared_iterations = controller.solver().last_qp_solution().iterations;
  const auto feedback = controller.feedback(x0, kBudget);
  input_rad = feedback.input(input_index);
  qp_iterations = prepared_iterations + feedback.qp_iterations;
  return worse(prepared, feedback.status);
}

class CooperativeSet final : public ControllerSet {
 public:
  CooperativeSet(std::unique_ptr<nmpc::CooperativeTractorNmpc> tractor,
                 std::unique_ptr<nmpc::IndependentTrailerNmpc> trailer)
      : tractor_(std::move(tractor)), trailer_(std::move(trailer)),
        tractor_plan_(static_cast<std::size_t>(tractor_->horizon())),
        trailer_plan_(static_cast<std::size_t>(trailer_->horizon())) {}

  int horizon() const noexcept override { return tractor_->horizon(); }
  void set_node(int k, const nmpc::NodeReference& r, const nmpc::NodeSignals& s) noexcept override {
    tractor_->set_node(k, r, s);
    trailer_->set_node(k, r, s);
  }
  void set_measured_steering(const nmpc::MeasuredSteering& m) noexcept override {
    tractor_->set_measured_steering(m);
    trailer_->set_measured_steering(m);
    if (!have_plans_) {
      tractor_->hold_partner_input(m.trailer_rad);
      trailer_->hold_partner_input(m.tractor_rad);
    }
  }
  SolveStatus reset(const State& x0) noexcept override {
    have_plans_ = false;
    const auto status = worse(tractor_->reset(x0), trailer_->reset(x0.tail<3>()));
    shifted_plan_ = {next_of(tractor_->plan())(0), next_of(trailer_->plan())(0), status};
    return status;
  }
  SteeringReferences step(const State& x0, const ocp::SolverClock* clock) noexcept override {
    if (have_plans_) {
      tractor_->set_partner_plan(trailer_plan_, 1);
      trailer_->set_partner_plan(tractor_plan_, 1);
    }
    SteeringReferences out;
    const auto t0 = now_or_zero(clock);
    const auto tractor_status = rti(*tractor_, x0, out.tractor_rad, 0, last_qp_iterations_[0]);
    const auto t1 = now_or_zero(clock);
    const auto trailer_status = rti(*trailer_, x0.tail<3>(), out.trailer_rad, 0, last_qp_iterations_[1]);
    const auto t2 = now_or_zero(clock);
    last_solve_ns_[0] = t1 - t0;
    last_solve_ns_[1] = t2 - t1;
    out.status = worse(tractor_status, trailer_status);
    // Publish both plans only now: the partner uses them at the next sample.
    const auto tractor_plan = tractor_->plan();
    const auto trailer_plan = trailer_->plan();
    for (std::size_t j = 0; j < tractor_plan_.size(); ++j) tractor_plan_[j] = tractor_plan[j];
    for (std::size_t j = 0; j < trailer_plan_.size(); ++j) trailer_plan_[j] = trailer_plan[j];
    have_plans_ = true;
    ++solve_count_[0];
    ++solve_count_[1];
    shifted_plan_ = {next_of(tractor_plan)(0), next_of(trailer_plan)(0), out.status};
    return out;
  }
  int component_count() const noexcept override { return 2; }
  const char* component_name(int i) const noexcept override { return i == 0 ? "tractor" : "trailer"; }
  int planned_steering(int body, std::span<double> out) const noexcept override {
    return body == 0 ? copy_plan(tractor_->plan(), 0, out) : copy_plan(trailer_->plan(), 0, out);
  }

 private:
  std::unique_ptr<nmpc::CooperativeTractorNmpc> tractor_;
  std::unique_ptr<nmpc::IndependentTrailerNmpc> trailer_;
  std::vector<Eigen::Matrix<double, 1, 1>> tractor_plan_;
  std::vector<Eigen::Matrix<double, 1, 1>> trailer_plan_;
  bool have_plans_ = false;
};

class CentralizedSet final : public ControllerSet {
 public:
  explicit CentralizedSet(std::unique_ptr<nmpc::CentralizedNmpc> controller) : controller_(std::move(controller)) {}

  int horizon() const noexcept override { return controller_->horizon(); }
  void set_node(int k, const nmpc::NodeReference& r, const nmpc::NodeSignals& s) noexcept override {
    controller_->set_node(k, r, s);
  }
  void set_measured_steering(const nmpc::MeasuredSteering& m) noexcept override { controller_->set_measured_steering(m); }
  SolveStatus reset(const State& x0) noexcept override {
    const auto status = controller_->reset(x0);
    const auto& next = next_of(controller_->plan());
    shifted_plan_ = {next(0), next(1), status};
    return status;
  }
  SteeringReferences step(const State& x0, const ocp::SolverClock* clock) noexcept override {
    SteeringReferences out;
    const auto t0 = now_or_zero(clock);
    const auto prepared = controller_->prepare(kBudget);
    const int prepared_iterations = controller_->solver().last_qp_solution().iterations;
    const auto feedback = controller_->feedback(x0, kBudget);
    last_solve_ns_[0] = now_or_zero(clock) - t0;
    last_qp_iterations_[0] = prepared_iterations + feedback.qp_iterations;
    out.tractor_rad = feedback.input(0);
    out.trailer_rad = feedback.input(1);
    out.status = worse(prepared, feedback.status);
    ++solve_count_[0];
    const auto& next = next_of(controller_->plan());
    shifted_plan_ = {next(0), next(1), out.status};
    return out;
  }
  int component_count() const noexcept override { return 1; }
  const char* component_name(int) const noexcept override { return "centralized"; }
  int planned_steering(int body, std::span<double> out) const noexcept override {
    return copy_plan(controller_->plan(), body == 0 ? 0 : 1, out);
  }

 private:
  std::unique_ptr<nmpc::CentralizedNmpc> controller_;
};

class DecentralizedSet final : public ControllerSet {
 public:
  explicit DecentralizedSet(std::unique_ptr<nmpc::DecentralizedNmpc> controller) : controller_(std::move(controller)) {}

  int horizon() const noexcept override { return controller_->horizon(); }
  void set_node(int k, const nmpc::NodeReference& r, const nmpc::NodeSignals& s) noexcept override {
    controller_->set_node(k, r, s);
  }
  void set_measured_steering(const nmpc::MeasuredSteering& m) noexcept override { controller_->set_measured_steering(m); }
  SolveStatus reset(const State& x0) noexcept override {
    const auto status = controller_->reset(x0);
    shifted_plan_ = {next_of(controller_->tractor().plan())(0), next_of(controller_->trailer().plan())(0), status};
    return status;
  }
  SteeringReferences step(const State& x0, const ocp::SolverClock* clock) noexcept override {
    SteeringReferences out;
    const auto t0 = now_or_zero(clock);
    const auto tractor_status = rti(controller_->tractor(), x0.head<3>(), out.tractor_rad, 0, last_qp_iterations_[0]);
    const auto t1 = now_or_zero(clock);
    const auto trailer_status = rti(controller_->trailer(), x0.tail<3>(), out.trailer_rad, 0, last_qp_iterations_[1]);
    const auto t2 = now_or_zero(clock);
    last_solve_ns_[0] = t1 - t0;
    last_solve_ns_[1] = t2 - t1;
    out.status = worse(tractor_status, trailer_status);
    ++solve_count_[0];
    ++solve_count_[1];
    shifted_plan_ = {next_of(controller_->tractor().plan())(0), next_of(controller_->trailer().plan())(0), out.status};
    return out;
  }
  int component_count() const noexcept override { return 2; }
  const char* component_name(int i) const noexcept override { return i == 0 ? "tractor" : "trailer"; }
  int planned_steering(int body, std::span<double> out) const noexcept override {
    return body == 0 ? copy_plan(controller_->tractor().plan(), 0, out) : copy_plan(controller_->trailer().plan(), 0, out);
  }

 private:
  std::unique_ptr<nmpc::DecentralizedNmpc> controller_;
};

}  // namespace

std::unique_ptr<ControllerSet> ControllerSet::create(ControllerSetKind kind, const nmpc::NmpcConfig& config,
                                                     std::string& error) {
  switch (kind) {
    case ControllerSetKind::kCooperative: {
      auto tractor = nmpc::CooperativeTractorNmpc::create(config, error);
      if (!tractor) return nullptr;
      auto trailer = nmpc::IndependentTrailerNmpc::create(config, error);
      if (!trailer) return nullptr;
      return std::make_unique<CooperativeSet>(std::move(tractor), std::move(trailer));
    }
    case ControllerSetKind::kCentralized: {
      auto controller = nmpc::CentralizedNmpc::create(config, error);
      if (!controller) return nullptr;
      return std::make_unique<CentralizedSet>(std::move(controller));
    }
    case ControllerSetKind::kDecentralized: {
      auto controller = nmpc::DecentralizedNmpc::create(config, error);
      if (!controller) return nullptr;
      return std::make_unique<DecentralizedSet>(std::move(controller));
    }
  }
  error = "unknown controller set";
  return nullptr;
}

}  // namespace hitch::control_stack
