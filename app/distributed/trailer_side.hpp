#pragma once
// The trailer process's controller: the iDiNMPC (paper eq. 10) answering one TrailerRequest
// with one TrailerPlan. The exchange rule is the single-process cooperative set's
// (components/control_stack/controller_set.hpp): before the tractor's first plan the trailer
// holds the measured tractor steering; afterwards it holds the tractor's plan of an earlier
// sample, shifted by the samples since (1 when the plans come every sample).
// After create(), answer() never allocates, throws or locks.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "components/nmpc/nmpc_controller.hpp"
#include "framework/dds/topics.hpp"

namespace hitch::distributed {

// TrailerPlan::request_status: why a request was refused (nothing was solved).
enum class RequestRefusal : std::uint8_t {
  kAccepted = 0,
  kNodeCount,      // nodes != horizon + 1
  kPlanSteps,      // a valid tractor plan with no steps or more than the message holds
  kPlanFromFuture, // the tractor plan's sample is after the request's
  kNonFinite,      // a NaN/Inf in x0, the nodes, the steering or the plan
};

const char* to_string(RequestRefusal refusal) noexcept;

class TrailerSide {
 public:
  // Null and `error` set when the configuration is unusable or its horizon exceeds the message.
  static std::unique_ptr<TrailerSide> create(const nmpc::NmpcConfig& config, std::string& error);

  int horizon() const noexcept { return trailer_->horizon(); }
  // One sample. `timing_clock` (may be null) only measures solve_ns.
  RequestRefusal answer(const hitch_msg_TrailerRequest& request, hitch_msg_TrailerPlan& reply,
                        const ocp::SolverClock* timing_clock) noexcept;
  std::uint64_t answered() const noexcept { return answered_; }
  std::uint64_t refused() const noexcept { return refused_; }

 private:
  explicit TrailerSide(std::unique_ptr<nmpc::IndependentTrailerNmpc> trailer);
  RequestRefusal check(const hitch_msg_TrailerRequest& request) const noexcept;

  std::unique_ptr<nmpc::IndependentTrailerNmpc> trailer_;
  std::vector<Eigen::Matrix<double, 1, 1>> tractor_plan_;
  std::uint64_t answered_ = 0;
  std::uint64_t refused_ = 0;
};

}  // namespace hitch::distributed
