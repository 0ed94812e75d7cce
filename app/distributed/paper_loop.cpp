#include "app/distributed/paper_loop.hpp"

#include "app/demo/closed_loop.hpp"

namespace hitch::distributed {
namespace {

reference::ReferenceConfig reference_config(const LoopOptions& options) {
  reference::ReferenceConfig config;
  config.mode = reference::ReferenceMode::kPreview;
  config.tractor_wheelbase_m = options.nmpc.geometry.tractor_wheelbase_m;
  config.node_dt_s = options.nmpc.interval_s;
  config.horizon = options.nmpc.intervals;
  return config;
}

// On the path, aligned with it, hitch angle zero: the trailer centre at s = 0 (as hitch demo).
demo::State start_state(const reference::Path& path, const LoopOptions& options) {
  const reference::PathPoint tractor = path.at(demo::trailer_offset_m(options.nmpc.geometry));
  const reference::PathPoint trailer = path.at(0.0);
  demo::State x0;
  x0 << tractor.x_m, tractor.y_m, tractor.heading_rad, trailer.x_m, trailer.y_m, trailer.heading_rad;
  return x0;
}

}  // namespace

std::unique_ptr<PaperLoop> PaperLoop::create(const reference::Path& path, const LoopOptions& options,
                                             std::string& error) {
  auto tracking = reference::TrackingReference::create(path, reference_config(options), error);
  if (!tracking) return nullptr;
  demo::NominalPlantConfig plant;
  plant.initial = start_state(path, options);
  plant.slips = options.slips;
  plant.speed_mps = options.speed_mps;
  plant.step_s = options.plant_step_s;
  plant.geometry = options.nmpc.geometry;
  auto made_plant = demo::NominalPlant::create(plant, error);
  if (!made_plant) return nullptr;
  return std::unique_ptr<PaperLoop>(new PaperLoop(path, options, std::move(tracking), std::move(made_plant)));
}

PaperLoop::PaperLoop(const reference::Path& path, const LoopOptions& options,
                     std::unique_ptr<reference::TrackingReference> tracking, std::unique_ptr<demo::NominalPlant> plant)
    : path_(path), options_(options), tracking_(std::move(tracking)),
      tractor_nodes_(static_cast<std::size_t>(options.nmpc.intervals) + 1),
      trailer_nodes_(static_cast<std::size_t>(options.nmpc.intervals) + 1),
      plant_(std::move(plant)),
      tractor_hint_s_(demo::trailer_offset_m(options.nmpc.geometry)) {}

bool PaperLoop::step(SampleController& controller, LoopSample& out) noexcept {
  const demo::State x = plant_->state();
  if (!x.allFinite()) {
    failure_ = "non-finite plant state";
    return false;
  }
  tractor_hint_s_ = path_.closest_near(x(0), x(1), tractor_hint_s_, 5.0).point.s_m;
  if (tractor_hint_s_ >= path_.length_m() - 1e-9) {
    failure_ = "path end reached";
    return false;
  }
  const nmpc::NodeSignals signals{options_.speed_mps, plant_->hitch_angle_rad(), options_.slips.longitudinal,
                                  options_.slips.tractor_side, options_.slips.trailer_side};
  const reference::TrackedPoses poses{{x(0), x(1)}, x(2), {x(3), x(4)}};
  if (tracking_->update(poses, options_.speed_mps, tractor_nodes_, trailer_nodes_) != reference::ReferenceStatus::kOk) {
    failure_ = "reference refused the plant state";
    return false;
  }
  const std::int64_t ready_ns = clock_.now_ns();
  for (int k = 0; k <= options_.nmpc.intervals; ++k) {
    const reference::PathPoint& tractor = tractor_nodes_[static_cast<std::size_t>(k)];
    const reference::PathPoint& trailer = trailer_nodes_[static_cast<std::size_t>(k)];
    controller.set_node(k, {tractor.x_m, tractor.y_m, tractor.heading_rad, trailer.x_m, trailer.y_m, trailer.heading_rad},
                        signals);
  }
  controller.set_measured_steering({applied_(0), applied_(1)});
  if (sample_ == 0) controller.reset(x);
  const SampleOutput result = controller.step(sample_, x);
  out.sample_ns = clock_.now_ns() - ready_ns;
  out.sample = sample_;
  out.tractor_rad = result.tractor_rad;
  out.trailer_rad = result.trailer_rad;
  out.status = result.status;
  out.partner_on_time = result.partner_on_time;
  out.exchange_ns = result.exchange_ns;
  out.trailer_solve_ns = result.trailer_solve_ns;
  applied_ << result.tractor_rad, result.trailer_rad;
  if (!applied_.allFinite()) {
    failure_ = "controller returned a non-finite steering";
    return false;
  }
  plant_->advance(applied_, options_.nmpc.interval_s);
  ++sample_;
  return true;
}

SampleOutput SingleProcessSet::step(std::uint32_t, const State& x0) noexcept {
  const control_stack::SteeringReferences step = set_->step(x0, &clock_);
  SampleOutput out;
  out.tractor_rad = step.tractor_rad;
  out.trailer_rad = step.trailer_rad;
  out.status = step.status;
  out.trailer_solve_ns = set_->last_solve_ns(1);
  return out;
}

bool run_samples(PaperLoop& loop, SampleController& controller, std::uint32_t max_samples, std::int64_t period_ns,
                 std::vector<LoopSample>& out, const std::atomic<bool>* stop) {
  out.reserve(out.size() + max_samples);
  const WallClock clock;
  const std::int64_t start_ns = clock.now_ns();
  const auto stopped = [stop] { return stop != nullptr && stop->load(std::memory_order_relaxed); };
  LoopSample sample;
  for (std::uint32_t j = 0; j < max_samples; ++j) {
    if (period_ns > 0) clock.sleep_until(start_ns + static_cast<std::int64_t>(j) * period_ns);
    if (stopped()) return false;
    if (!loop.step(controller, sample)) return true;
    out.push_back(sample);
  }
  return true;
}

}  // namespace hitch::distributed
