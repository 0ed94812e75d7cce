#include "supervisor/supervisor.hpp"

namespace hitch::supervisor {

const char* to_string(SolverSlot slot) noexcept {
  switch (slot) {
    case SolverSlot::kTractor: return "tractor";
    case SolverSlot::kTrailer: return "trailer";
    case SolverSlot::kCentralized: return "centralized";
    case SolverSlot::kEstimator: return "estimator";
  }
  return "unknown";
}

const char* to_string(ActuatorSlot slot) noexcept {
  switch (slot) {
    case ActuatorSlot::kTractorSteering: return "tractor_steering";
    case ActuatorSlot::kTrailerSteering: return "trailer_steering";
    case ActuatorSlot::kSpeedValve: return "speed_valve";
  }
  return "unknown";
}

const char* to_string(EstimatorStatus status) noexcept {
  switch (status) {
    case EstimatorStatus::kOk: return "ok";
    case EstimatorStatus::kInitializing: return "initializing";
    case EstimatorStatus::kBoundViolation: return "bound_violation";
    case EstimatorStatus::kNotConverging: return "not_converging";
    case EstimatorStatus::kSolverFailed: return "solver_failed";
    case EstimatorStatus::kRejectedFrame: return "rejected_frame";
  }
  return "unknown";
}

}  // namespace hitch::supervisor
