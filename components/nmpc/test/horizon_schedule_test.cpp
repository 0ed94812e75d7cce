// The horizon per planned speed: the paper's 15 intervals up to 1 m/s, about 3.2 m of path above,
// never fewer than 8.
#include <gtest/gtest.h>

#include <limits>

#include "components/nmpc/horizon_schedule.hpp"

namespace hitch::nmpc {
namespace {

TEST(HorizonScheduleTest, ThePapersHorizonUpToItsSpeed) {
  EXPECT_EQ(scheduled_intervals(0.5, 0.2), 15);
  EXPECT_EQ(scheduled_intervals(1.0, 0.2), 15);
}

TEST(HorizonScheduleTest, AboutThreePointTwoMetresOfPathFaster) {
  EXPECT_EQ(scheduled_intervals(1.5, 0.2), 11);  // 3.3 m
  EXPECT_EQ(scheduled_intervals(2.0, 0.2), 8);   // 3.2 m exactly
  EXPECT_EQ(scheduled_intervals(1.2, 0.2), 14);  // 3.36 m
}

TEST(HorizonScheduleTest, NeverBelowTheFloor) {
  EXPECT_EQ(scheduled_intervals(3.0, 0.2), 8);  // 3.2 m would be 6 intervals
  EXPECT_EQ(scheduled_intervals(8.0, 0.2), 8);
  HorizonSchedule s;
  s.min_intervals = 4;
  EXPECT_EQ(scheduled_intervals(3.0, 0.2, s), 6);
}

TEST(HorizonScheduleTest, AnUnusableSpeedKeepsThePapersHorizon) {
  EXPECT_EQ(scheduled_intervals(0.0, 0.2), 15);
  EXPECT_EQ(scheduled_intervals(-1.0, 0.2), 15);
  EXPECT_EQ(scheduled_intervals(std::numeric_limits<double>::quiet_NaN(), 0.2), 15);
  EXPECT_EQ(scheduled_intervals(std::numeric_limits<double>::infinity(), 0.2), 15);
  EXPECT_EQ(scheduled_intervals(2.0, 0.0), 15);
}

}  // namespace
}  // namespace hitch::nmpc
