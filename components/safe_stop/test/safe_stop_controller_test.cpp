// The safe stop on its own, the supervisor's speed profile (StopRamp) and the safe-stop
// controller's steering closed around a kinematic tractor (paper eq. (1) without slip)
// integrated in the test: it stops within speed / rate plus a margin and stays near a line
// and an arc; without a valid estimate it stops straight at the emergency rate.
#include "components/safe_stop/safe_stop_controller.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <span>
#include <string>

#include "supervisor/stop_ramp.hpp"

namespace hitch::safe_stop {
namespace {

using supervisor::ConstraintMonitorConfig;
using supervisor::SafeStopConfig;
using supervisor::StopRamp;

constexpr double kStep_s = 0.01;

// The stop as the supervisor and the safe-stop component run it each step.
struct SafeStopCommand {
  double tractor_steering_rad = 0.0;
  double trailer_steering_rad = 0.0;
  double speed_setpoint_mps = 0.0;
  bool emergency = false;
  bool standstill = false;
};

struct SafeStop {
  SafeStop(const SafeStopConfig& config, const reference::Path* path)
      : ramp(config), controller(config, ConstraintMonitorConfig{}, path) {}
  void begin(double t_s, double speed_mps, bool estimate_valid, const SafeStopPose& pose) {
    ramp.begin(t_s, speed_mps, estimate_valid);
    controller.begin(!estimate_valid, pose);
  }
  SafeStopCommand step(double t_s, double speed_mps, bool estimate_valid, const SafeStopPose& pose) {
    const bool finite = std::isfinite(pose.x_m) && std::isfinite(pose.y_m) && std::isfinite(pose.yaw_rad);
    const supervisor::SafeStopProfile profile = ramp.step(t_s, speed_mps, estimate_valid, finite);
    const SafeStopSteering steering = controller.step(profile.emergency, pose);
    return {steering.tractor_steering_rad, steering.trailer_steering_rad, profile.speed_setpoint_mps, profile.emergency,
            profile.standstill};
  }
  StopRamp ramp;
  SafeStopController controller;
};

struct Tractor {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0, speed_mps = 1.0, steering_rad = 0.0;
  void advance(const SafeStopCommand& cmd) {
    // Speed follows the setpoint with a 0.2 s lag, steering with 0.1 s (the HIL plant's).
    speed_mps += (cmd.speed_setpoint_mps - speed_mps) * kStep_s / 0.2;
    steering_rad += (cmd.tractor_steering_rad - steering_rad) * kStep_s / 0.1;
    x_m += speed_mps * std::cos(yaw_rad) * kStep_s;
    y_m += speed_mps * std::sin(yaw_rad) * kStep_s;
    yaw_rad += speed_mps * std::tan(steering_rad) / 1.4 * kStep_s;
  }
  SafeStopPose pose() const { return {x_m, y_m, yaw_rad}; }
};

struct StopResult {
  double standstill_after_s = -1.0;
  double max_distance_to_path_m = 0.0;
  double final_distance_to_path_m = 0.0;
};

StopResult stop_on(const reference::Path& path, Tractor tractor, const SafeStopConfig& config, bool estimate_valid) {
  SafeStop controller(config, &path);
  controller.begin(0.0, tractor.speed_mps, estimate_valid, tractor.pose());
  StopResult result;
  for (double t = kStep_s; t < 20.0; t += kStep_s) {
    const SafeStopCommand cmd = controller.step(t, tractor.speed_mps, estimate_valid, tractor.pose());
    tractor.advance(cmd);
    const double d = path.closest(tractor.x_m, tractor.y_m).distance_m;
    result.max_distance_to_path_m = std::max(result.max_distance_to_path_m, d);
    result.final_distance_to_path_m = d;
    if (cmd.standstill) {
      result.standstill_after_s = t;
      break;
    }
  }
  return result;
}

const std::array<reference::SegmentSpec, 1> kLine{reference::SegmentSpec::line(60.0)};
const std::array<reference::SegmentSpec, 2> kArc{reference::SegmentSpec::line(2.0), reference::SegmentSpec::arc(10.0, 180.0)};

// The tests' paths are constants create() accepts; value() reports a refusal as the test's failure.
reference::Path path_from_origin(std::span<const reference::SegmentSpec> segments) {
  std::string error;
  return reference::Path::create({0.0, 0.0, 0.0}, segments, error).value();
}

TEST(SafeStopControllerTest, StopsWithinSpeedOverRatePlusMargin) {
  const reference::Path path = path_from_origin(kLine);
  Tractor tractor;
  tractor.x_m = 5.0;
  tractor.speed_mps = 1.5;
  const StopResult r = stop_on(path, tractor, SafeStopConfig{}, true);
  ASSERT_GT(r.standstill_after_s, 0.0);
  EXPECT_LE(r.standstill_after_s, 1.5 / 0.5 + 1.0);
  EXPECT_GE(r.standstill_after_s, 1.5 / 0.5) << "the ramp must not be steeper than configured";
  RecordProperty("standstill_after_s", std::to_string(r.standstill_after_s));
}

TEST(SafeStopControllerTest, ConvergesToALineFromAnOffset) {
  const reference::Path path = path_from_origin(kLine);
  Tractor tractor;
  tractor.x_m = 5.0;
  tractor.y_m = 0.4;
  SafeStopConfig config;
  config.decel_mps2 = 0.5;
  tractor.speed_mps = 2.0;  // 4 s and 4 m of stop to converge in
  const StopResult r = stop_on(path, tractor, config, true);
  ASSERT_GT(r.standstill_after_s, 0.0);
  EXPECT_LE(r.max_distance_to_path_m, 0.41);
  RecordProperty("final_distance_m", std::to_string(r.final_distance_to_path_m));
  EXPECT_LT(r.final_distance_to_path_m, 0.15);
}

TEST(SafeStopControllerTest, StaysNearAnArcOfRadius10m) {
  const reference::Path path = path_from_origin(kArc);
  Tractor tractor;
  // On the arc, a quarter turn in: position and heading of the path there.
  const reference::PathPoint p = path.at(2.0 + 10.0 * 3.14159265358979 / 4.0);
  tractor.x_m = p.x_m;
  tractor.y_m = p.y_m;
  tractor.yaw_rad = p.heading_rad;
  tractor.steering_rad = std::atan(1.4 / 10.0);
  tractor.speed_mps = 1.0;
  const StopResult r = stop_on(path, tractor, SafeStopConfig{}, true);
  ASSERT_GT(r.standstill_after_s, 0.0);
  // On the circle and tangent to it, the arc through the vehicle and a target on the circle is
  // the circle itself: pursuit holds the path (the steering lag is the only disturbance).
  EXPECT_LT(r.max_distance_to_path_m, 0.05);
  RecordProperty("max_distance_m", std::to_string(r.max_distance_to_path_m));
}

TEST(SafeStopControllerTest, ConvergesToAnArcFromOutside) {
  const reference::Path path = path_from_origin(kArc);
  const reference::PathPoint p = path.at(2.0 + 10.0 * 3.14159265358979 / 4.0);
  Tractor tractor;
  // 0.4 m outside the left-turning arc (to the right of the path), heading along it.
  tractor.x_m = p.x_m + 0.4 * std::sin(p.heading_rad);
  tractor.y_m = p.y_m - 0.4 * std::cos(p.heading_rad);
  tractor.yaw_rad = p.heading_rad;
  tractor.speed_mps = 2.0;
  const StopResult r = stop_on(path, tractor, SafeStopConfig{}, true);
  ASSERT_GT(r.standstill_after_s, 0.0);
  EXPECT_LE(r.max_distance_to_path_m, 0.41);
  EXPECT_LT(r.final_distance_to_path_m, 0.15);
  RecordProperty("final_distance_m", std::to_string(r.final_distance_to_path_m));
}

TEST(SafeStopControllerTest, PastThePathsEndItStopsStraightOn) {
  const reference::Path path = path_from_origin(kLine);
  Tractor tractor;
  tractor.x_m = 59.5;  // the look-ahead point lies beyond the end
  const StopResult r = stop_on(path, tractor, SafeStopConfig{}, true);
  ASSERT_GT(r.standstill_after_s, 0.0);
  EXPECT_LT(r.final_distance_to_path_m, 1.2);  // about the 1 m stopping distance past the end
}

TEST(SafeStopControllerTest, InvalidEstimateStopsStraightAtTheEmergencyRate) {
  const reference::Path path = path_from_origin(kLine);
  SafeStopConfig config;
  config.emergency_decel_mps2 = 2.0;
  SafeStop controller(config, &path);
  controller.begin(0.0, 1.0, false, {0.0, 3.0, 0.5});
  const SafeStopCommand cmd = controller.step(0.25, 1.0, false, {0.0, 3.0, 0.5});
  EXPECT_TRUE(cmd.emergency);
  EXPECT_DOUBLE_EQ(cmd.tractor_steering_rad, 0.0);
  EXPECT_DOUBLE_EQ(cmd.trailer_steering_rad, 0.0);
  EXPECT_DOUBLE_EQ(cmd.speed_setpoint_mps, 0.5);
}

TEST(SafeStopControllerTest, EstimateLostMidStopContinuesTheRampAtTheEmergencyRate) {
  const reference::Path path = path_from_origin(kLine);
  SafeStop controller(SafeStopConfig{}, &path);
  controller.begin(0.0, 1.0, true, {5.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(controller.step(0.4, 0.8, true, {5.4, 0.0, 0.0}).speed_setpoint_mps, 0.8);
  const SafeStopCommand lost = controller.step(0.5, 0.75, true, {NAN, 0.0, 0.0});
  EXPECT_TRUE(lost.emergency);
  EXPECT_DOUBLE_EQ(lost.speed_setpoint_mps, 0.75);
  // Once an emergency, always an emergency: a valid pose again does not bring back pursuit.
  const SafeStopCommand later = controller.step(0.6, 0.6, true, {5.6, 0.0, 0.0});
  EXPECT_TRUE(later.emergency);
  EXPECT_NEAR(later.speed_setpoint_mps, 0.75 - 1.5 * 0.1, 1e-12);
}

TEST(SafeStopControllerTest, SteeringStaysWithinTheTractorsBound) {
  const reference::Path path = path_from_origin(kLine);
  SafeStop controller(SafeStopConfig{}, &path);
  // Facing away from the path: pure pursuit asks for a hard turn, the bound holds it.
  controller.begin(0.0, 1.0, true, {5.0, 1.0, 3.0});
  const SafeStopCommand cmd = controller.step(0.01, 1.0, true, {5.0, 1.0, 3.0});
  EXPECT_NEAR(std::abs(cmd.tractor_steering_rad), 0.6108652381980153 - 1e-4, 1e-12);
}

}  // namespace
}  // namespace hitch::safe_stop
