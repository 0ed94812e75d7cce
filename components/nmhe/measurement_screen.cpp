#include "components/nmhe/measurement_screen.hpp"

#include <cmath>

namespace hitch::nmhe {

namespace {

enum class Verdict { kAccept, kNonFinite, kOutOfRange };

Verdict judge(double value, double lower, double upper) noexcept {
  if (!std::isfinite(value)) return Verdict::kNonFinite;
  if (value < lower || value > upper) return Verdict::kOutOfRange;
  return Verdict::kAccept;
}

Verdict judge_fix(const PlanarFix& fix, double max_abs_m) noexcept {
  const Verdict x = judge(fix.x_m, -max_abs_m, max_abs_m);
  const Verdict y = judge(fix.y_m, -max_abs_m, max_abs_m);
  if (x == Verdict::kNonFinite || y == Verdict::kNonFinite) return Verdict::kNonFinite;
  if (x == Verdict::kOutOfRange || y == Verdict::kOutOfRange) return Verdict::kOutOfRange;
  return Verdict::kAccept;
}

template <class T>
void keep_if(std::optional<T>& channel, Verdict verdict, RejectionCounts& counts) noexcept {
  if (verdict == Verdict::kNonFinite) ++counts.non_finite;
  if (verdict == Verdict::kOutOfRange) ++counts.out_of_range;
  if (verdict != Verdict::kAccept) channel.reset();
}

}  // namespace

MeasurementFrame screen_measurements(const MeasurementFrame& frame, const NmheSettings& settings,
                                     RejectionCounts& counts) noexcept {
  MeasurementFrame out = frame;
  if (out.tractor_gps) keep_if(out.tractor_gps, judge_fix(*out.tractor_gps, settings.max_abs_coordinate_m), counts);
  if (out.trailer_gps) keep_if(out.trailer_gps, judge_fix(*out.trailer_gps, settings.max_abs_coordinate_m), counts);
  if (out.speed_mps) {
    keep_if(out.speed_mps, judge(*out.speed_mps, settings.min_speed_mps, settings.max_speed_mps), counts);
  }
  if (out.tractor_steering_rad) {
    const double limit = settings.max_abs_tractor_steering_rad;
    keep_if(out.tractor_steering_rad, judge(*out.tractor_steering_rad, -limit, limit), counts);
  }
  if (out.trailer_steering_rad) {
    const double limit = settings.max_abs_trailer_steering_rad;
    keep_if(out.trailer_steering_rad, judge(*out.trailer_steering_rad, -limit, limit), counts);
  }
  if (out.hitch_angle_rad) {
    const double limit = settings.max_abs_hitch_angle_rad;
    keep_if(out.hitch_angle_rad, judge(*out.hitch_angle_rad, -limit, limit), counts);
  }
  return out;
}

}  // namespace hitch::nmhe
