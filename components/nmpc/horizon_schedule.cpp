#include "components/nmpc/horizon_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace hitch::nmpc {

int scheduled_intervals(double planned_speed_mps, double interval_s, const HorizonSchedule& schedule) noexcept {
  const double step_m = planned_speed_mps * interval_s;
  if (!std::isfinite(step_m) || !(planned_speed_mps > 0.0) || !(interval_s > 0.0)) return schedule.max_intervals;
  // A small tolerance so that a length of whole steps (3.2 m of 0.4 m) is not rounded up by one.
  const double needed = std::ceil(schedule.path_length_m / step_m - 1e-9);
  const double clamped = std::clamp(needed, static_cast<double>(schedule.min_intervals),
                                    static_cast<double>(schedule.max_intervals));
  return static_cast<int>(clamped);
}

}  // namespace hitch::nmpc
