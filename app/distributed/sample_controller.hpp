#pragma once
// What the paper-path loop (paper_loop.hpp) drives each sample: the single-process cooperative
// set (components/control_stack) or the tractor side of the two-process one (distributed_tractor.hpp),
// behind one interface so that both see exactly the same nodes, states and measured steering.
#include <Eigen/Core>

#include <cstdint>

#include "components/nmpc/nmpc_config.hpp"
#include "components/ocp/solve_status.hpp"

namespace hitch::distributed {

using State = Eigen::Matrix<double, 6, 1>;

struct SampleOutput {
  double tractor_rad = 0.0;
  double trailer_rad = 0.0;
  ocp::SolveStatus status = ocp::SolveStatus::kNonFiniteInput;
  // Two-process only: whether the trailer's plan of this sample came back before the deadline,
  // the time from the request being ready to that plan being taken here [ns], and the trailer's
  // own solve time measured in its process [ns]. 0 when missed or single-process.
  bool partner_on_time = true;
  std::int64_t exchange_ns = 0;
  std::int64_t trailer_solve_ns = 0;
};

class SampleController {
 public:
  virtual ~SampleController() = default;
  virtual int horizon() const noexcept = 0;
  virtual void set_node(int k, const nmpc::NodeReference& reference, const nmpc::NodeSignals& signals) noexcept = 0;
  virtual void set_measured_steering(const nmpc::MeasuredSteering& steering) noexcept = 0;
  virtual void reset(const State& x0) noexcept = 0;
  // Sample `sample`: both controllers' real-time iteration and the exchange of plans.
  virtual SampleOutput step(std::uint32_t sample, const State& x0) noexcept = 0;
};

}  // namespace hitch::distributed
