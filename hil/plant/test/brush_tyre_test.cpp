#include "hil/plant/brush_tyre.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hitch::hil {
namespace {

constexpr double kStiffness = 30000.0;  // N/rad
constexpr double kFriction = 0.8;
constexpr double kLoad = 6000.0;  // N

TEST(BrushTyreTest, SmallSlipGivesTheCorneringStiffness) {
  const double tan_alpha = 1e-4;
  EXPECT_NEAR(brush_lateral_force_n(tan_alpha, kStiffness, kFriction, kLoad), kStiffness * tan_alpha, 1e-3);
}

TEST(BrushTyreTest, SaturatesAtFrictionTimesLoadOnceTheWholePatchSlides) {
  const double sliding = 3.0 * kFriction * kLoad / kStiffness;  // tan alpha of full sliding
  EXPECT_DOUBLE_EQ(brush_lateral_force_n(sliding, kStiffness, kFriction, kLoad), kFriction * kLoad);
  EXPECT_DOUBLE_EQ(brush_lateral_force_n(2.0 * sliding, kStiffness, kFriction, kLoad), kFriction * kLoad);
  EXPECT_NEAR(brush_lateral_force_n(0.999 * sliding, kStiffness, kFriction, kLoad), kFriction * kLoad, 1e-3);
}

TEST(BrushTyreTest, IsOddAndRisesMonotonicallyToItsLimit) {
  double previous = 0.0;
  for (double t = 0.005; t < 0.6; t += 0.005) {
    const double force = brush_lateral_force_n(t, kStiffness, kFriction, kLoad);
    EXPECT_GT(force, previous);
    EXPECT_LE(force, kFriction * kLoad);
    EXPECT_DOUBLE_EQ(brush_lateral_force_n(-t, kStiffness, kFriction, kLoad), -force);
    if (force >= kFriction * kLoad) break;
    previous = force;
  }
}

TEST(BrushTyreTest, NoLoadNoForce) {
  EXPECT_EQ(brush_lateral_force_n(0.1, kStiffness, kFriction, 0.0), 0.0);
  EXPECT_EQ(brush_lateral_force_n(0.1, kStiffness, 0.0, kLoad), 0.0);
}

}  // namespace
}  // namespace hitch::hil
