#pragma once
// What every solve in hitch returns (as acados/HPIPM status codes): callers must look at it.
// The solvers write it; the controllers, the supervisor's solver monitor and the HIL read it.
#include <cstdint>

namespace hitch::contracts {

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

}  // namespace hitch::contracts
