#pragma once
// What every solve in hitch returns (contracts/solve_status.hpp) and the limits of one solve.
#include <cstdint>
#include <limits>

#include "contracts/solve_status.hpp"

namespace hitch::ocp {

using contracts::SolveStatus;
using contracts::to_string;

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
