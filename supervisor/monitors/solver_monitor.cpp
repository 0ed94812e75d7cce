#include "supervisor/monitors/solver_monitor.hpp"

#include <bit>

namespace hitch::supervisor {
namespace {

bool is_severe(contracts::SolveStatus s) noexcept {
  return s == contracts::SolveStatus::kNonFiniteInput || s == contracts::SolveStatus::kNonFiniteResult ||
         s == contracts::SolveStatus::kInfeasible;
}
bool is_mild(contracts::SolveStatus s) noexcept {
  return s == contracts::SolveStatus::kMaxIterations || s == contracts::SolveStatus::kMinStep;
}

}  // namespace

void SolverMonitor::restart_windows() noexcept {
  for (Slot& slot : slots_) {
    slot.overrun_bits = 0;
    slot.mild_bits = 0;
    slot.samples = 0;
    slot.severe = false;
  }
}

void SolverMonitor::evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept {
  if (ctx.mode_changed) restart_windows();
  const int window = config_.window_samples;
  const std::uint64_t mask = window >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << window) - 1;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const SolverInput& solver = in.solvers[i];
    Slot& slot = slots_[i];
    if (!solver.present) continue;
    const bool new_sample = !slot.seen || solver.heartbeat != slot.heartbeat;
    slot.seen = true;
    slot.heartbeat = solver.heartbeat;
    if (new_sample) {
      // A timeout is the solver's own deadline check: an overrun that it caught.
      const bool overrun = solver.overrun || solver.status == contracts::SolveStatus::kTimeout;
      slot.overrun_bits = ((slot.overrun_bits << 1) | (overrun ? 1u : 0u)) & mask;
      slot.mild_bits = ((slot.mild_bits << 1) | (is_mild(solver.status) ? 1u : 0u)) & mask;
      slot.severe = is_severe(solver.status);
      if (slot.samples < window) ++slot.samples;
      if (solver.status != contracts::SolveStatus::kSuccess && solver.status != contracts::SolveStatus::kTimeout) {
        slot.last_bad = solver.status;
      }
    }
    const char* name = to_string(static_cast<SolverSlot>(i));
    const int overruns = std::popcount(slot.overrun_bits);
    if (overruns >= config_.overruns_in_window) {
      out.report(Fault::kSolverOverrun, name, overruns, config_.overruns_in_window);
    }
    const int mild = std::popcount(slot.mild_bits);
    if (slot.severe) {
      out.report(Fault::kSolverStatus, name, static_cast<double>(slot.last_bad), 0.0);
    } else if (mild >= config_.mild_failures_in_window) {
      out.report(Fault::kSolverStatus, name, static_cast<double>(slot.last_bad), config_.mild_failures_in_window);
    }
  }
}

}  // namespace hitch::supervisor
