// The adapter that turns the NMHE's estimate into the supervisor's estimator input.
#include "components/estimator/estimate_adapter.hpp"

#include <gtest/gtest.h>

namespace hitch::supervisor {
namespace {

TEST(EstimateAdapterTest, CopiesTheEstimatesStatusPoseAndUncertainty) {
  nmhe::Estimate estimate;
  estimate.status = nmhe::NmheStatus::kNotConverging;
  estimate.state << 1, 2, 0.3, 4, 5, 0.6, 0.9, 0.9, 0.9;
  estimate.tractor_position_drms_m = 0.05;
  estimate.trailer_position_drms_m = 0.07;
  estimate.dead_reckoning = true;
  const EstimatorInput in = to_estimator_input(estimate, 42);
  EXPECT_TRUE(in.present);
  EXPECT_EQ(in.status, EstimatorStatus::kNotConverging);
  EXPECT_STREQ(to_string(in.status), nmhe::to_string(estimate.status));
  EXPECT_EQ(in.heartbeat, 42u);
  EXPECT_DOUBLE_EQ(in.tractor_yaw_rad, 0.3);
  EXPECT_DOUBLE_EQ(in.trailer_x_m, 4.0);
  EXPECT_DOUBLE_EQ(in.trailer_yaw_rad, 0.6);
  EXPECT_DOUBLE_EQ(in.trailer_position_drms_m, 0.07);
  EXPECT_TRUE(in.dead_reckoning);
}

}  // namespace
}  // namespace hitch::supervisor
