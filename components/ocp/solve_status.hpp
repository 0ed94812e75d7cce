#pragma once
// What every solve in hitch returns (as acados/HPIPM status codes): callers must look at it.
#include <cstdint>
#include <limits>

namespace hitch::ocp {

enum class SolveStatus : std::uint8_t {
  kSuccess = 0,         // converged to the requested tolerance
  kMaxIterations,       // iteration limit reached; the best iterate is returned
  kMinStep,             // step length collapsed; the best iterate is returned
  kNonFiniteInput,      // a NaN/Inf in the problem data: nothing was solved, the last good plan is kept
  kNonFiniteResult,     // the iteration produced a NaN/Inf: the last finite iterate is returned
  kInfeasible,          // hard constraints cannot be met (inconsistent input bounds)
  kTimeout,             // the time budget ran out between iterations; the best iterate is returned
};

constexpr const char* to_string(SolveStatus status) noexcept {
  switch (status) {
    case SolveStatus::kSuccess: return "success";
    case SolveStatus::kMaxIterations: return "max_iterations";
    case SolveStatus::kMinStep: return "min_step";
    case SolveStatus::kNonFiniteInput: return "non_finite_input";
    case SolveStatus::kNonFiniteResult: return "non_finite_result";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kTimeout: return "timeout";
  }
  return "unknown";
}

// The solver's only view of time. The runtime passes its clock (simulated in lockstep, so
// the HIL replays a timeout bit for bit); the solver never reads a wall clock itself.
class SolverClock {
 public:
  virtual ~SolverClock() = default;
  virtual std::int64_t now_ns() const noexcept = 0;
};

// Limits of one solve. The deadline is checked between iterations, never inside one.
struct SolveBudget {
  const SolverClock* clock = nullptr;  // null: no time limit
  std::int64_t deadline_ns = std::numeric_limits<std::int64_t>::max();
  int max_iterations = 50;
  double tolerance = 1e-8;  // on the KKT residuals and the complementarity measure
};

}  // namespace hitch::ocp
