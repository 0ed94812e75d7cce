#include "hil/run/estimation_statistics.hpp"

#include <cmath>

namespace hitch::hil {

void EstimationStatistics::observe(double t_s, bool on_curve, const std::array<SlipObservation, 3>& slips) noexcept {
  if (on_curve && !on_curve_) curve_start_s_ = t_s;
  on_curve_ = on_curve;
  const SlipObservation& kappa = slips[1];
  if (on_curve && t_s - curve_start_s_ >= kCurveSettleS && std::isfinite(kappa.estimate)) {
    const double e = kappa.estimate - kappa.truth;
    kappa_sq_sum_ += e * e;
    ++kappa_samples_;
  }
  if (t_s >= kCoverageFromS) {
    ++coverage_samples_;
    for (std::size_t i = 0; i < slips.size(); ++i) {
      const SlipObservation& s = slips[i];
      if (std::abs(s.estimate - s.truth) <= 2.0 * s.std_dev) ++covered_[i];  // NaN: not covered
    }
  }

  const SlipObservation& mu = slips[0];
  if (have_last_ && t_s > last_t_s_) {
    const bool stepping = std::abs(mu.truth - last_true_mu_) / (t_s - last_t_s_) > kStepRatePerS;
    if (stepping && !in_step_) steps_.push_back({last_t_s_, last_true_mu_, mu.truth, -1.0});
    if (stepping) steps_.back().to = mu.truth;
    if (!stepping && in_step_ && std::abs(steps_.back().to - steps_.back().from) < kMinStep) steps_.pop_back();
    in_step_ = stepping;
  }
  if (!in_step_ && !steps_.empty() && steps_.back().followed_after_s < 0.0) {
    MuStep& step = steps_.back();
    const double size = std::abs(step.to - step.from);
    if (std::abs(mu.estimate - mu.truth) <= (1.0 - kFollowedFraction) * size) step.followed_after_s = t_s - step.at_s;
  }
  have_last_ = true;
  last_t_s_ = t_s;
  last_true_mu_ = mu.truth;
}

double EstimationStatistics::kappa_rms_curve() const noexcept {
  return kappa_samples_ > 0 ? std::sqrt(kappa_sq_sum_ / kappa_samples_) : 0.0;
}

double EstimationStatistics::coverage(int slip) const noexcept {
  return coverage_samples_ > 0 ? static_cast<double>(covered_[static_cast<std::size_t>(slip)]) / coverage_samples_ : 0.0;
}

nlohmann::json EstimationStatistics::json() const {
  nlohmann::json steps = nlohmann::json::array();
  for (const MuStep& s : steps_) {
    steps.push_back({{"at_s", s.at_s},
                     {"from", s.from},
                     {"to", s.to},
                     {"followed_after_s", s.followed_after_s >= 0.0 ? nlohmann::json(s.followed_after_s) : nlohmann::json(nullptr)}});
  }
  return {{"kappa_rms_curve", kappa_rms_curve()},
          {"kappa_rms_curve_samples", kappa_samples_},
          {"coverage_2sigma",
           {{"mu", coverage(0)}, {"kappa", coverage(1)}, {"eta", coverage(2)}, {"samples", coverage_samples_},
            {"from_s", kCoverageFromS}}},
          {"mu_steps", steps}};
}

}  // namespace hitch::hil
