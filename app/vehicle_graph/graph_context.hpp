#pragma once
// What the vehicle graph's components share: the deployment, the path, the DBC, the CAN
// transport and the one vehicle loop (components/vehicle) they step, and the DDS bridge their
// telemetry leaves by. Built before the runtime, outlives it.
//
// The loop is one object (links, control stack, supervisor), and its phases must not run at
// the same time. The controller runs as a worker thread (a deadline, the shifted plan as
// fallback), so it holds the loop while it solves; a cyclic component that finds the loop held
// skips its phase for that tick (counted in deferred_ticks(), never waiting: no lock on the
// real-time thread). A solve of a few milliseconds finishes inside its release tick; a solver
// that hangs keeps the loop, so no command is sent and the standby supervisor process stops the
// vehicle when the controller's ControlCommand stops (docs/runtime.md).
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "components/can_bus/can_database.hpp"
#include "components/vehicle/vehicle_loop.hpp"
#include "app/vehicle_graph/graph_deployment.hpp"
#include "components/ocp/solve_status.hpp"
#include "framework/dds/dds_bridge.hpp"
#include "framework/runtime/clock.hpp"
#include "framework/runtime/spsc_queue.hpp"
#include "supervisor/supervisor_event.hpp"

namespace hitch::vehicle_graph {

// CLOCK_MONOTONIC for the stack's solve-time statistics (ControlCommand's solve times, the
// monitor's "solver" line); never a deadline: the runtime's worker budget is that.
class MonotonicSolverClock final : public ocp::SolverClock {
 public:
  std::int64_t now_ns() const noexcept override { return clock_.now_ns(); }

 private:
  rt::MonotonicClock clock_;
};

class GraphContext {
 public:
  // transport: null opens the deployment's CAN backend (io.can); a test passes a HIL's endpoint.
  // bridge may be null (no DDS components then). Null with error set on failure.
  static std::unique_ptr<GraphContext> create(const GraphDeployment& deployment, const std::string& dbc_path,
                                              can::CanTransport* transport, dds::DdsBridge* bridge, std::string& error);

  vehicle::VehicleLoop& loop() noexcept { return *loop_; }
  const vehicle::VehicleLoop& loop() const noexcept { return *loop_; }
  const GraphDeployment& deployment() const noexcept { return deployment_; }
  const reference::Path& path() const noexcept { return path_; }
  dds::DdsBridge* bridge() noexcept { return bridge_; }

  bool try_acquire() noexcept { return !busy_.test_and_set(std::memory_order_acquire); }
  void release() noexcept { busy_.clear(std::memory_order_release); }
  void count_deferred() noexcept { deferred_.fetch_add(1, std::memory_order_relaxed); }
  std::uint64_t deferred_ticks() const noexcept { return deferred_.load(std::memory_order_relaxed); }

  // Control samples run so far (the controller component's count), stamped into telemetry.
  std::uint32_t control_sample() const noexcept { return samples_.load(std::memory_order_relaxed); }
  void next_control_sample() noexcept { samples_.fetch_add(1, std::memory_order_relaxed); }

  // The supervisor's events, from vehicle_supervisor to graph_events (both on the cyclic
  // thread). A full queue drops and counts.
  struct StampedEvent {
    supervisor::SupervisorEvent event;
    std::int64_t now_ns = 0;
  };
  void push_supervisor_event(const supervisor::SupervisorEvent& event, std::int64_t now_ns) noexcept {
    if (!supervisor_events_.try_push({event, now_ns})) events_dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  bool pop_supervisor_event(StampedEvent& out) noexcept { return supervisor_events_.try_pop(out); }
  std::uint64_t supervisor_events_dropped() const noexcept { return events_dropped_.load(std::memory_order_relaxed); }

  // The runtime's component names by index, for event sources; set before activation.
  void set_component_names(const std::vector<std::string>& names) { names_ = names; }
  const char* component_name(std::size_t index) const noexcept {
    return index < names_.size() ? names_[index].c_str() : "runtime";
  }

 private:
  explicit GraphContext(const GraphDeployment& deployment);

  GraphDeployment deployment_;
  reference::Path path_;
  can_bus::CanDatabase database_;
  MonotonicSolverClock timing_clock_;
  std::unique_ptr<can::CanTransport> owned_transport_;
  std::unique_ptr<vehicle::VehicleLoop> loop_;
  dds::DdsBridge* bridge_ = nullptr;
  std::atomic_flag busy_ = ATOMIC_FLAG_INIT;
  std::atomic<std::uint64_t> deferred_{0};
  std::atomic<std::uint32_t> samples_{0};
  rt::SpscQueue<StampedEvent> supervisor_events_{256};
  std::atomic<std::uint64_t> events_dropped_{0};
  std::vector<std::string> names_;
};

// The loop's configuration from the deployment's mission and io sections.
vehicle::VehicleLoopConfig loop_config(const GraphDeployment& deployment);

}  // namespace hitch::vehicle_graph
