#pragma once
// The controller sets of paper section 3 behind one per-sample interface; each produces the
// steering references (delta_t, delta_i) for the low-level loops.
//   cooperative:   cDiNMPC tractor (eq. 8) + iDiNMPC trailer (eq. 10), exchanging predicted
//                  input trajectories every sample (order and delay below)
//   centralized:   CeNMPC, one problem over both inputs
//   decentralized: tractor and trailer NMPC, each ignoring the other's plan
//
// The exchange of the cooperative set, at sample k (both controllers conceptually run in
// parallel on their own cores, as in the paper, so neither waits for the other):
//   1. the tractor holds the trailer's plan u2*(k-1), shifted by one interval (node j uses
//      u2*(k-1)[j+1], the last entry repeated), and the trailer holds the tractor's plan
//      u1*(k-1) shifted the same way;
//   2. both run their real-time iteration (prepare, then feedback with the estimate);
//   3. both new plans are published, and used by the partner at sample k+1.
// So each controller sees its partner's plan one sample (0.2 s) late; the shift realigns the
// plan in time. At the first sample both hold the partner's measured steering.
// After create(), step() never allocates, throws or locks.
#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "components/nmpc/nmpc_config.hpp"
#include "contracts/controller_set.hpp"
#include "components/ocp/solve_status.hpp"

namespace hitch::control_stack {

// The tracking sets of the shared contract (contracts/controller_set.hpp).
using ControllerSetKind = contracts::TrackingSet;

struct SteeringReferences {
  double tractor_rad = 0.0;
  double trailer_rad = 0.0;
  ocp::SolveStatus status = ocp::SolveStatus::kNonFiniteInput;  // the worst of the set's solves
};

using State = Eigen::Matrix<double, 6, 1>;

class ControllerSet {
 public:
  static constexpr int kMaxComponents = 2;

  virtual ~ControllerSet() = default;
  // Null and `error` set when the configuration is unusable.
  static std::unique_ptr<ControllerSet> create(ControllerSetKind kind, const nmpc::NmpcConfig& config,
                                               std::string& error);

  virtual int horizon() const noexcept = 0;
  virtual void set_node(int k, const nmpc::NodeReference& reference, const nmpc::NodeSignals& signals) noexcept = 0;
  virtual void set_measured_steering(const nmpc::MeasuredSteering& steering) noexcept = 0;
  // Initial guess from x0 and the last measured steering (set_measured_steering first): used at
  // start and when a set takes over from another at run time.
  virtual ocp::SolveStatus reset(const State& x0) noexcept = 0;
  // One sample: prepare and feedback of every controller of the set. `timing_clock` (may be null)
  // only measures each component's solve time; nothing the set computes depends on it.
  virtual SteeringReferences step(const State& x0, const ocp::SolverClock* timing_clock) noexcept = 0;

  // The solver components of the set ("tractor", "trailer" or "centralized") and the duration
  // of their last solve (prepare + feedback) [ns], 0 without a timing clock.
  virtual int component_count() const noexcept = 0;
  virtual const char* component_name(int i) const noexcept = 0;
  std::int64_t last_solve_ns(int i) const noexcept { return i >= 0 && i < kMaxComponents ? last_solve_ns_[i] : 0; }
  // The IPM iterations of component i's last solve (the preparation QP plus the feedback
  // re-solve, tangential steps included).
  int last_qp_iterations(int i) const noexcept { return i >= 0 && i < kMaxComponents ? last_qp_iterations_[i] : 0; }
  // How many solves component i has run since create(): its heartbeat.
  std::uint64_t solve_count(int i) const noexcept { return i >= 0 && i < kMaxComponents ? solve_count_[i] : 0; }

  // The last planned steering trajectory of one body (0: tractor delta_t, 1: trailer delta_i),
  // one entry per interval, the first applied now: what a distributed partner or telemetry
  // receives. Writes min(horizon, out.size()) entries and returns how many.
  virtual int planned_steering(int body, std::span<double> out_rad) const noexcept = 0;

  // The last plan shifted by one sample: its inputs at node 1, which the plan computed at the
  // previous sample intended for this one (the runtime's `shift` fallback when a result came
  // too late). Before any step: the measured steering given to reset(). Status: the plan's.
  const SteeringReferences& shifted_plan() const noexcept { return shifted_plan_; }

 protected:
  std::int64_t last_solve_ns_[kMaxComponents] = {0, 0};
  std::uint64_t solve_count_[kMaxComponents] = {0, 0};
  int last_qp_iterations_[kMaxComponents] = {0, 0};
  SteeringReferences shifted_plan_{};
};

}  // namespace hitch::control_stack
