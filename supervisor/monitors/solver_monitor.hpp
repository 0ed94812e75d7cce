#pragma once
// Solvers, seen through statuses and timings only: deadline overruns (and timeouts) in a
// sliding window of samples, and every non-success status. Windows restart when the mode
// changes, so the same burst does not count twice: overruns that persist in DECENTRALIZED
// raise the fault anew, and its `escalate` action then requests SAFE_STOP.
#include <array>
#include <cstdint>

#include "supervisor/monitors/fault_reporter.hpp"
#include "supervisor/monitors/monitor_context.hpp"

namespace hitch::supervisor {

class SolverMonitor {
 public:
  explicit SolverMonitor(const SolverMonitorConfig& config) noexcept : config_(config) {}
  void evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept;

 private:
  struct Slot {
    bool seen = false;
    std::uint64_t heartbeat = 0;
    std::uint64_t overrun_bits = 0;  // newest sample in bit 0
    std::uint64_t mild_bits = 0;
    int samples = 0;
    bool severe = false;             // the newest sample's status was severe
    contracts::SolveStatus last_bad = contracts::SolveStatus::kSuccess;
  };
  void restart_windows() noexcept;

  SolverMonitorConfig config_;
  std::array<Slot, kSolverSlots> slots_{};
};

}  // namespace hitch::supervisor
