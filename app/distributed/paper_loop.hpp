#pragma once
// The nominal closed loop of `hitch demo` (app/demo/closed_loop.hpp: the paper path,
// the nominal plant, preview references, beta / v / slips held over the horizon, the last applied
// steering as the input reference) one sample at a time, with the controllers behind
// SampleController, so that the single-process cooperative set and the two-process one are fed
// exactly the same nodes and states for as long as they steer the same.
// A sample's latency runs from the controllers' inputs being ready (state measured, references
// computed) to both steering angles being known.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "components/control_stack/controller_set.hpp"
#include "app/demo/nominal_plant.hpp"
#include "app/distributed/sample_controller.hpp"
#include "app/distributed/wall_clock.hpp"
#include "components/reference/tracking_reference.hpp"

namespace hitch::distributed {

struct LoopOptions {
  double speed_mps = 1.0;
  demo::PlantSlips slips{};
  double plant_step_s = 0.01;
  nmpc::NmpcConfig nmpc{};
};

struct LoopSample {
  std::uint32_t sample = 0;
  double tractor_rad = 0.0;
  double trailer_rad = 0.0;
  ocp::SolveStatus status = ocp::SolveStatus::kNonFiniteInput;
  bool partner_on_time = true;
  std::int64_t sample_ns = 0;         // inputs ready -> both steering angles known
  std::int64_t exchange_ns = 0;       // two-process: request ready -> trailer plan back
  std::int64_t trailer_solve_ns = 0;  // the trailer's prepare + feedback, in its own process
};

class PaperLoop {
 public:
  // nullptr and `error` naming the setting when the reference or the plant refuses `options`.
  // `path` must outlive the loop.
  static std::unique_ptr<PaperLoop> create(const reference::Path& path, const LoopOptions& options,
                                           std::string& error);

  // One sample. False, with nothing applied, at the path's end or when the state or the
  // steering is not finite (failure() says which).
  bool step(SampleController& controller, LoopSample& out) noexcept;
  const char* failure() const noexcept { return failure_; }
  const demo::State& state() const noexcept { return plant_->state(); }
  std::uint32_t samples() const noexcept { return sample_; }

 private:
  PaperLoop(const reference::Path& path, const LoopOptions& options,
            std::unique_ptr<reference::TrackingReference> tracking, std::unique_ptr<demo::NominalPlant> plant);

  const reference::Path& path_;
  LoopOptions options_;
  std::unique_ptr<reference::TrackingReference> tracking_;
  std::vector<reference::PathPoint> tractor_nodes_;
  std::vector<reference::PathPoint> trailer_nodes_;
  std::unique_ptr<demo::NominalPlant> plant_;
  demo::Steering applied_ = demo::Steering::Zero();
  double tractor_hint_s_ = 0.0;
  std::uint32_t sample_ = 0;
  const char* failure_ = "";
  WallClock clock_;
};

// The single-process cooperative set (control_stack::ControllerSet) behind SampleController.
class SingleProcessSet final : public SampleController {
 public:
  explicit SingleProcessSet(std::unique_ptr<control_stack::ControllerSet> set) : set_(std::move(set)) {}
  int horizon() const noexcept override { return set_->horizon(); }
  void set_node(int k, const nmpc::NodeReference& r, const nmpc::NodeSignals& s) noexcept override { set_->set_node(k, r, s); }
  void set_measured_steering(const nmpc::MeasuredSteering& m) noexcept override { set_->set_measured_steering(m); }
  void reset(const State& x0) noexcept override { set_->reset(x0); }
  SampleOutput step(std::uint32_t sample, const State& x0) noexcept override;

 private:
  std::unique_ptr<control_stack::ControllerSet> set_;
  WallClock clock_;
};

// Runs up to max_samples samples (until the path's end, or until *stop turns true: looked at
// before each sample), one every period_ns from the first (0: back to back), appending to out
// (reserved here, before the loop). False when stopped by *stop.
bool run_samples(PaperLoop& loop, SampleController& controller, std::uint32_t max_samples, std::int64_t period_ns,
                 std::vector<LoopSample>& out, const std::atomic<bool>* stop = nullptr);

}  // namespace hitch::distributed
