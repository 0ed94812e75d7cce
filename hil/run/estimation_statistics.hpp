#pragma once
// How well the estimator knows the slips over a run, judged on the plant's truth at each
// control sample (summary.json's `estimation`):
//   kappa_rms_curve  RMS error of kappa on curves, from 5 s after each curve's start (kappa is
//                    observable only through the steering: the first seconds are its settling);
//   coverage_2sigma  per slip, the fraction of samples from 20 s on whose reported interval
//                    est +- 2 std holds the truth (an unexcited slip must widen its interval);
//   mu_steps         each step of the true mu (a slip patch's edge) and how long after its start
//                    the estimate had followed 80 % of it.
#include <nlohmann/json.hpp>

#include <array>
#include <vector>

namespace hitch::hil {

struct SlipObservation {
  double estimate = 0.0;
  double std_dev = 0.0;
  double truth = 0.0;
};

class EstimationStatistics {
 public:
  static constexpr double kCurveSettleS = 5.0;
  static constexpr double kCoverageFromS = 20.0;
  static constexpr double kStepRatePerS = 0.02;  // |d mu / dt| above this is a step, below drift
  static constexpr double kMinStep = 0.03;
  static constexpr double kFollowedFraction = 0.8;

  EstimationStatistics() { steps_.reserve(64); }
  // One control sample: slips mu, kappa, eta in that order; on_curve: the tractor's segment.
  void observe(double t_s, bool on_curve, const std::array<SlipObservation, 3>& slips) noexcept;
  nlohmann::json json() const;

  double kappa_rms_curve() const noexcept;
  double coverage(int slip) const noexcept;
  struct MuStep {
    double at_s = 0.0;
    double from = 0.0;
    double to = 0.0;
    double followed_after_s = -1.0;  // < 0: never followed
  };
  const std::vector<MuStep>& mu_steps() const noexcept { return steps_; }

 private:
  double last_t_s_ = 0.0;
  double last_true_mu_ = 0.0;
  bool have_last_ = false;
  bool on_curve_ = false;
  double curve_start_s_ = 0.0;
  double kappa_sq_sum_ = 0.0;
  int kappa_samples_ = 0;
  std::array<int, 3> covered_{};
  int coverage_samples_ = 0;
  bool in_step_ = false;
  std::vector<MuStep> steps_;
};

}  // namespace hitch::hil
