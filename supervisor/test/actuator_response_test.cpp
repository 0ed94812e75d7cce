// The actuator monitor's response test on its own, at the low-level rate: a healthy actuator of
// either HIL plant (the first-order model's lag and rate limit; the rich plant's ECU PI loop, valve lag, dead
// band and rate limit) behind 1-degree sensors never alarms, and a stuck one is caught within
// 1 s of the command first differing from its position by 2 degrees (hil-interface.md), also
// when the command stops just past 2 degrees and the quantisation works against the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "supervisor/monitors/actuator_monitor.hpp"
#include "supervisor/monitors/timing.hpp"

namespace hitch::supervisor {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kDt = 0.01;

enum class PlantKind { kPaper, kHydraulic };

// One steering axis as the HIL plants drive it.
struct Axis {
  PlantKind kind = PlantKind::kPaper;
  double angle_rad = 0.0;
  double rate_rad_per_s = 0.0;
  double integrator = 0.0;
  bool stuck = false;
  void step(double command_rad) {
    if (stuck) return;
    if (kind == PlantKind::kPaper) {  // hil/plant/paper_plant.hpp: 0.1 s lag, 40 deg/s
      const double lagged = (command_rad - angle_rad) * kDt / (0.1 + kDt);
      angle_rad += std::clamp(lagged, -40.0 * kDeg * kDt, 40.0 * kDeg * kDt);
      return;
    }
    // hil/plant/hydraulic_steering.cpp with the trailer's 30 deg/s (the slower axis).
    const double max_rate = 30.0 * kDeg;
    for (int k = 0; k < 2; ++k) {  // the rich plant steps at 5 ms
      const double h = kDt / 2;
      const double error = command_rad - angle_rad;
      const double unsaturated = 8.0 * error + integrator;
      if (std::abs(unsaturated) < max_rate || unsaturated * error < 0.0) {
        integrator = std::clamp(integrator + 4.0 * error * h, -0.2, 0.2);
      }
      double valve = 8.0 * error + integrator;
      if (std::abs(valve) < 0.01) valve = 0.0;
      const double demanded = std::clamp(valve, -max_rate, max_rate);
      rate_rad_per_s += (1.0 - std::exp(-h / 0.08)) * (demanded - rate_rad_per_s);
      angle_rad += rate_rad_per_s * h;
    }
  }
};

struct Trial {
  PlantKind plant = PlantKind::kPaper;
  double noise_sigma_rad = 1.0 * kDeg;  // first-order model: 1 deg; the rich plant: 0.005 rad
  unsigned seed = 1;
  double initial_angle_rad = 0.0;
  double stuck_at_s = 1e9;
  double duration_s = 10.0;
  std::function<double(double t_s)> command;
  double extra_noise_sigma_rad = 0.0;  // a noisy sensor (sensor_noise)
  int ticks_per_frame = 1;             // the HIL's feedback frames come every 20 ms: 2
};

struct Result {
  double alarm_s = -1.0;     // first actuator_mismatch report
  double differs_s = -1.0;   // first time |command - stuck position| > 2 deg while stuck
};

Result run(const Trial& trial, const SupervisorConfig& config = SupervisorConfig{}) {
  ActuatorMonitor monitor(config.actuator, config.measurement_filter_s);
  FaultReporter reporter(config.faults);
  std::mt19937 rng(trial.seed);
  std::normal_distribution<double> noise(0.0, trial.noise_sigma_rad);
  std::normal_distribution<double> extra_noise(0.0, trial.extra_noise_sigma_rad);
  LowPass filter;
  Axis axis;
  axis.kind = trial.plant;
  axis.angle_rad = trial.initial_angle_rad;
  Result result;
  double applied_rad = trial.command(0.0);
  double reading = std::round(axis.angle_rad / kDeg) * kDeg;
  int tick = 0;
  for (double t = kDt; t < trial.duration_s; t += kDt) {
    if (t >= trial.stuck_at_s) axis.stuck = true;
    axis.step(applied_rad);  // the command in force since the previous tick
    if (tick++ % trial.ticks_per_frame == 0) {
      const double extra = trial.extra_noise_sigma_rad > 0.0 ? extra_noise(rng) : 0.0;
      reading = std::round((axis.angle_rad + noise(rng) + extra) / kDeg) * kDeg;
    }
    MonitorContext ctx;
    ctx.t_s = t;
    ctx.dt_s = kDt;
    ctx.mode = Mode::kCooperative;
    ctx.measurement_age_s = 0.01;
    ctx.applied.trailer_steering_rad = applied_rad;
    ctx.filtered.trailer_steering_rad = filter.update(reading, kDt, config.measurement_filter_s);
    SupervisorInputs in;
    in.measured.trailer_steering_rad = reading;
    reporter.begin_tick();
    monitor.evaluate(in, ctx, reporter);
    if (result.alarm_s < 0.0 && reporter[Fault::kActuatorMismatch].active) result.alarm_s = t;
    if (axis.stuck && result.differs_s < 0.0 && std::abs(applied_rad - axis.angle_rad) > 2.0 * kDeg) result.differs_s = t;
    applied_rad = trial.command(t);
  }
  return result;
}

class ActuatorResponseTest : public ::testing::TestWithParam<PlantKind> {
 protected:
  double noise() const { return GetParam() == PlantKind::kPaper ? 1.0 * kDeg : 0.005; }
};

TEST_P(ActuatorResponseTest, StuckWhileTheCommandStopsJustPast2DegreesIsCaughtWithin1s) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    // Stuck at 0.4 deg (the quantisation's worst), the command steps to 2.1 deg beyond it.
    Trial trial{GetParam(), noise(), seed, 0.4 * kDeg, 2.0, 6.0,
                [](double t) { return t < 3.0 ? 0.4 * kDeg : 2.5 * kDeg; }};
    const Result r = run(trial);
    ASSERT_GT(r.differs_s, 0.0);
    EXPECT_GT(r.alarm_s, 2.0) << "seed " << seed;
    EXPECT_LE(r.alarm_s, r.differs_s + 1.0) << "seed " << seed;
  }
}

TEST_P(ActuatorResponseTest, StuckWhileTheCommandRampsAwayIsCaughtWithin1s) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    Trial trial{GetParam(), noise(), seed, 0.0, 2.0, 6.0,
                [](double t) { return t < 2.5 ? 0.0 : 2.0 * kDeg * (t - 2.5); }};
    const Result r = run(trial);
    ASSERT_GT(r.differs_s, 0.0);
    EXPECT_GT(r.alarm_s, 2.0) << "seed " << seed;
    EXPECT_LE(r.alarm_s, r.differs_s + 1.0) << "seed " << seed;
  }
}

// The case that made the "progress toward the command" variant alarm: the actuator starts
// under 2 degrees from the command. Then weaving, curve-sized ramps and 10-degree steps (a
// controller switch, the safe stop's pure pursuit).
TEST_P(ActuatorResponseTest, HealthyActuatorNeverAlarmsFromTheStartThroughStepsAndWeaving) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    Trial trial{GetParam(), noise(), seed, 1.9 * kDeg, 1e9, 60.0, [](double t) {
                  const double weave = 8.0 * kDeg * std::sin(0.6 * t);
                  const double steps = (static_cast<int>(t / 4.0) % 2 == 0 ? 10.0 : -5.0) * kDeg;
                  return t < 20.0 ? weave : t < 40.0 ? steps : std::clamp(4.0 * kDeg * (t - 45.0), -20.0 * kDeg, 20.0 * kDeg);
                }};
    const Result r = run(trial);
    EXPECT_LT(r.alarm_s, 0.0) << "seed " << seed << " alarmed at " << r.alarm_s;
  }
}

// A steering sensor with sensor_noise at the ride-through range's edge (sigma 0.05 rad on top
// of its own noise, 50 Hz frames) behind a healthy actuator: the measured noise widens the
// allowance, so the filtered noise's excursions (0.9 deg sigma against the plain 1 deg) no
// longer add up to an alarm. Judged with the plain allowance the same runs alarm.
TEST_P(ActuatorResponseTest, HealthyActuatorBehindANoisySensorNeverAlarms) {
  int plain_alarms = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    Trial trial{GetParam(), noise(), seed, 0.0, 1e9, 120.0, [](double t) {
                  return 10.0 * kDeg * std::sin(0.2 * t) + 3.0 * kDeg * std::sin(1.3 * t);
                }};
    trial.extra_noise_sigma_rad = 0.05;
    trial.ticks_per_frame = 2;
    const Result r = run(trial);
    EXPECT_LT(r.alarm_s, 0.0) << "seed " << seed << " alarmed at " << r.alarm_s;
    SupervisorConfig plain;
    plain.actuator.noise_allowance = 0.0;
    if (run(trial, plain).alarm_s >= 0.0) ++plain_alarms;
  }
  EXPECT_GE(plain_alarms, 5) << "the case does not test the widening";
}

// The widening comes from the reading's own noise, so a stuck actuator behind that noisy
// sensor is still found: later, once the command has moved a widened allowance away (a
// frozen reading without noise has none and is judged as before, above).
TEST_P(ActuatorResponseTest, StuckBehindANoisySensorIsCaughtOnceTheCommandMovesAway) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    Trial trial{GetParam(), noise(), seed, 0.0, 2.0, 8.0,
                [](double t) { return t < 2.5 ? 0.0 : std::min(4.0 * kDeg * (t - 2.5), 8.0 * kDeg); }};
    trial.extra_noise_sigma_rad = 0.05;
    trial.ticks_per_frame = 2;
    const Result r = run(trial);
    ASSERT_GT(r.differs_s, 0.0);
    EXPECT_GT(r.alarm_s, 2.0) << "seed " << seed;
    EXPECT_LE(r.alarm_s, r.differs_s + 2.0) << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Plants, ActuatorResponseTest, ::testing::Values(PlantKind::kPaper, PlantKind::kHydraulic),
                         [](const auto& param_info) { return param_info.param == PlantKind::kPaper ? "PaperPlant" : "HydraulicEcu"; });

}  // namespace
}  // namespace hitch::supervisor
