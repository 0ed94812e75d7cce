#pragma once
// CAN (panda's safety layer decides per frame; this judges the bus and the messages): bus-off,
// a needed message older than its maximum age (lost), and counter or checksum failures
// clustering in a window (corrupt). The drivers' counters are cumulative; the monitor keeps
// the times of the newest failures in a fixed ring.
#include <array>
#include <cstdint>

#include "supervisor/monitors/fault_reporter.hpp"
#include "supervisor/monitors/monitor_context.hpp"

namespace hitch::supervisor {

inline constexpr int kMaxCorruptFailures = 16;

class CanMonitor {
 public:
  explicit CanMonitor(const CanMonitorConfig& config) noexcept : config_(config) {}
  void evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept;
  // The oldest needed message's age at the last evaluate (0 with none configured): a reading
  // older than a few frame periods is a held one, whatever it shows.
  double oldest_age_s() const noexcept { return oldest_age_s_; }

 private:
  struct Tracked {
    bool seen = false;
    std::uint64_t failures = 0;
    std::array<double, kMaxCorruptFailures> failure_s{};  // ring of the newest failure times
    int count = 0;
    int next = 0;
  };
  const CanMonitorConfig& config_;  // the supervisor's copy: outlives the monitor
  std::array<Tracked, kMaxCanMessages> tracked_{};
  double oldest_age_s_ = 0.0;
};

}  // namespace hitch::supervisor
