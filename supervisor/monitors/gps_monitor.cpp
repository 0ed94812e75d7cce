#include "supervisor/monitors/gps_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace hitch::supervisor {
namespace {
constexpr std::array<const char*, kBodies> kAntenna{"tractor", "trailer"};
}

void GpsMonitor::evaluate(const SupervisorInputs& in, const MonitorContext& ctx, FaultReporter& out) noexcept {
  for (std::size_t a = 0; a < in.gps.size(); ++a) {
    const GpsInput& gps = in.gps[a];
    // Before the first fix the age counts from the first tick: no fix at all is a dropout too.
    const double age_s = gps.has_fix ? gps.fix_age_s : ctx.t_s - ctx.start_s;
    if (!std::isnan(age_s)) {  // NaN is the input monitor's
      if (age_s > config_.lost_s) out.report(Fault::kGpsLost, kAntenna[a], age_s, config_.lost_s);
      if (age_s > config_.dropout_s) out.report(Fault::kGpsDropout, kAntenna[a], age_s, config_.dropout_s);
    }
    const FixRank rank = rank_of(gps.quality);
    const bool low = gps.has_fix && rank < config_.min_quality;
    if (degraded_[a].update(low, ctx.t_s, config_.degraded_s)) {
      out.report(Fault::kGpsDegraded, kAntenna[a], static_cast<double>(rank),
                 static_cast<double>(config_.min_quality));
    }
    if (gps.jump_rejected) out.report(Fault::kGpsJump, kAntenna[a], 1.0, 0.0);
  }
  const EstimatorInput& est = in.estimator;
  const bool estimating = est.present && est.status != EstimatorStatus::kInitializing;
  for (std::size_t a = 0; estimating && a < in.gps.size(); ++a) {
    // Fixes arrive, but the estimator has gated every one out for lost_s: its estimate and the
    // receiver disagree and neither can be trusted (a degraded receiver's noise, or an estimate
    // that drifted and now rejects the good fixes): the position is as lost as in a dropout.
    const double accepted_age_s = est.accepted_fix_age_s[a];
    const bool delivering = in.gps[a].has_fix && in.gps[a].fix_age_s <= config_.dropout_s;
    if (delivering && accepted_age_s != kNever && accepted_age_s > config_.lost_s) {
      out.report(Fault::kGpsLost, kAntenna[a], accepted_age_s, config_.lost_s);
    }
    // Shorter, the estimator dead-reckons that antenna as through a dropout (a run of jumps
    // gated out): the same response, so that the speed is lowered while the uncertainty grows.
    if (delivering && accepted_age_s != kNever && accepted_age_s > config_.dropout_s) {
      out.report(Fault::kGpsDropout, kAntenna[a], accepted_age_s, config_.dropout_s);
    }
  }
  if (estimating) {
    const double drms = std::max(est.tractor_position_drms_m, est.trailer_position_drms_m);
    if (drms > config_.max_position_drms_m) {
      const bool tractor = est.tractor_position_drms_m >= est.trailer_position_drms_m;
      out.report(Fault::kPositionUncertainty, tractor ? kAntenna[0] : kAntenna[1], drms,
                 config_.max_position_drms_m);
    }
  }
}

}  // namespace hitch::supervisor
