#pragma once
// The NMPC horizon per planned speed: the paper's 15 intervals of 0.2 s (3 s) are 3 m of path at
// its 1 m/s; faster, the same number of intervals reaches further into a coming curve. The R term
// holds every node's steering to the last measured one, so the more of a curve the horizon holds
// the more the plan trades the curve's steering for position error at its entry and exit: on the
// paper path at 2 m/s, 15 intervals (6 m) give 2.6 / 5.3 cm on straights / curves, 8 (3.2 m)
// 0.9 / 2.3 cm (docs/results.md). The schedule keeps the horizon near a fixed length of path,
// never above the paper's intervals and never below a floor: with 6 intervals (1.2 s) the trailer
// does not settle within the prediction and the paper path at 2 m/s folds (jackknife). The length
// is 3.2 m rather than the paper's 3 m: on the suite's wet-soil curve at 1.5 m/s, 10 intervals
// (3.0 m) steer hard enough to saturate the tyres (the centralized set's trailer 14.5 cm on the
// curve), 11 (3.3 m) do not (4.0 cm).

namespace hitch::nmpc {

struct HorizonSchedule {
  double path_length_m = 3.2;  // about the paper's 3 m at its 1 m/s
  int min_intervals = 8;       // 1.6 s at 0.2 s
  int max_intervals = 15;      // the paper's
};

// The number of intervals of interval_s for planning at planned_speed_mps: the smallest that
// covers schedule.path_length_m, within [min_intervals, max_intervals]. A speed that is not
// positive and finite, or an interval that is not, gives max_intervals.
int scheduled_intervals(double planned_speed_mps, double interval_s, const HorizonSchedule& schedule = {}) noexcept;

}  // namespace hitch::nmpc
