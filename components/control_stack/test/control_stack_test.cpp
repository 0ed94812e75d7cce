#include "components/control_stack/control_stack.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "components/reference/paper_path.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::control_stack {
namespace {

// The vehicle on the paper path's first line, 0.3 m to the right of it, at 1 m/s.
GpsPositions right_of_path() { return {5.0, -0.3, 2.6, -0.3}; }
SensorSample straight_ahead() { return {0.0, 0.0, 0.0, 1.0}; }

std::unique_ptr<ControlStack> make(const reference::Path& path, ControllerSetKind kind) {
  ControlStackConfig config;
  config.controller = kind;
  std::string error;
  auto stack = ControlStack::create(path, config, error);
  EXPECT_NE(stack, nullptr) << error;
  return stack;
}

TEST(ControlStackTest, EveryControllerSetSteersTowardsThePath) {
  const auto path = reference::paper_path();
  for (auto kind : {ControllerSetKind::kCooperative, ControllerSetKind::kCentralized, ControllerSetKind::kDecentralized}) {
    auto stack = make(path, kind);
    ASSERT_EQ(stack->start(right_of_path(), straight_ahead()), EkfStatus::kOk);
    const auto sample = stack->control_step(nullptr);
    // Right of an eastbound line: steer left (positive) to get back.
    EXPECT_GT(sample.steering.tractor_rad, 0.0) << static_cast<int>(kind);
    EXPECT_TRUE(std::isfinite(sample.steering.trailer_rad));
    EXPECT_EQ(sample.steering.status, ocp::SolveStatus::kSuccess) << ocp::to_string(sample.steering.status);
  }
}

TEST(ControlStackTest, CooperativeExchangeUsesThePartnersPreviousPlan) {
  const auto path = reference::paper_path();
  auto a = make(path, ControllerSetKind::kCooperative);
  auto b = make(path, ControllerSetKind::kCooperative);
  a->start(right_of_path(), straight_ahead());
  b->start(right_of_path(), straight_ahead());
  a->control_step(nullptr);
  const auto second_a = a->control_step(nullptr);
  // b's second sample holds only the measured steering (a fresh start), a's the first plans:
  // the exchanged plans change the answer.
  b->start(right_of_path(), straight_ahead());
  const auto first_b = b->control_step(nullptr);
  EXPECT_NE(second_a.steering.trailer_rad, first_b.steering.trailer_rad);
}

TEST(ControlStackTest, StepsDoNotAllocate) {
  const auto path = reference::paper_path();
  for (auto kind : {ControllerSetKind::kCooperative, ControllerSetKind::kCentralized, ControllerSetKind::kDecentralized}) {
    auto stack = make(path, kind);
    stack->start(right_of_path(), straight_ahead());
    stack->control_step(nullptr);
    testing::AllocationCounter counter;
    for (int k = 0; k < 5; ++k) {
      for (int i = 0; i < 20; ++i) stack->sense_step(straight_ahead());
      stack->gps_step({5.2 + 0.2 * k, -0.3, 2.8 + 0.2 * k, -0.3}, 0.05);
      stack->control_step(nullptr);
    }
    EXPECT_EQ(counter.allocations(), 0u) << static_cast<int>(kind);
  }
}

TEST(ControlStackTest, NonFiniteSamplesAreIgnored) {
  const auto path = reference::paper_path();
  auto stack = make(path, ControllerSetKind::kCooperative);
  stack->start(right_of_path(), straight_ahead());
  const auto before = stack->estimate();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(stack->gps_step({nan, 0.0, 0.0, 0.0}, 0.05), EkfStatus::kNonFiniteInput);
  stack->sense_step({nan, 0.0, 0.0, 1.0});
  EXPECT_EQ(stack->estimate().pose, before.pose);
  EXPECT_DOUBLE_EQ(stack->filtered_speed_mps(), 1.0);
}

// Drives the EKF with exact measurements of eq. (1) on a straight line with mu 0.8, kappa 0.7.
TEST(SlipEkfTest, LearnsMuOnAStraightButNotKappa) {
  SlipEkf ekf({});
  double x_t = 0.0;
  double x_i = -2.4;
  ASSERT_EQ(ekf.initialise({x_t, 0.0, x_i, 0.0}, 0.0, 0.0), EkfStatus::kOk);
  for (int k = 0; k < 400; ++k) {  // 20 s
    x_t += 0.8 * 1.0 * 0.05;
    x_i += 0.8 * 1.0 * 0.05;
    ASSERT_EQ(ekf.update({0.0, 0.0, 1.0, 0.0}, {x_t, 0.0, x_i, 0.0}, 0.05), EkfStatus::kOk);
  }
  EXPECT_NEAR(ekf.estimate().mu, 0.8, 0.01);
  // kappa only enters through tan(kappa delta_t): with delta_t = 0 it is unobservable and
  // stays at its initial guess while its uncertainty grows.
  EXPECT_DOUBLE_EQ(ekf.estimate().kappa, 1.0);
  EXPECT_GT(ekf.sigma(7), 0.2);
}

}  // namespace
}  // namespace hitch::control_stack
