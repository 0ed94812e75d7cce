// The NMPC factories: the paper's defaults, and bad configuration rejected with a clear error.
#include <gtest/gtest.h>

#include <limits>

#include "components/nmpc/decentralized_nmpc.hpp"
#include "components/nmpc/nmpc_controller.hpp"

namespace hitch::nmpc {
namespace {

TEST(NmpcConfigTest, CentralizedDefaultsAreThePapersWeightsBoundsAndHorizon) {
  auto created = CentralizedNmpc::create(NmpcConfig{});
  ASSERT_TRUE(created) << created.error;
  const auto& s = created.controller->solver().settings();
  EXPECT_EQ(s.horizon, 15);
  EXPECT_DOUBLE_EQ(s.interval_s * s.horizon, 3.0);
  Eigen::Matrix<double, 8, 1> stage;
  stage << 0.5, 0.5, 1e-6, 0.5, 0.5, 1e-6, 5, 5;
  EXPECT_EQ(s.stage_weight, stage);
  Eigen::Matrix<double, 6, 1> terminal;
  terminal << 5, 5, 1e-6, 5, 5, 1e-6;
  EXPECT_EQ(s.terminal_weight, terminal);
  EXPECT_DOUBLE_EQ(s.input_upper(0), 35 * kDegree);
  EXPECT_DOUBLE_EQ(s.input_lower(1), -25 * kDegree);
}

TEST(NmpcConfigTest, CooperativeTractorWeighsTheTwoCostsByRho) {
  auto created = CooperativeTractorNmpc::create(NmpcConfig{});
  ASSERT_TRUE(created) << created.error;
  const auto& s = created.controller->solver().settings();
  EXPECT_DOUBLE_EQ(s.stage_weight(0), 0.9 * 0.5);
  EXPECT_DOUBLE_EQ(s.stage_weight(3), 0.1 * 0.5);
  EXPECT_DOUBLE_EQ(s.stage_weight(6), 0.9 * 5);
  EXPECT_DOUBLE_EQ(s.terminal_weight(4), 0.1 * 5);
  EXPECT_DOUBLE_EQ(s.input_upper(0), 35 * kDegree);
}

TEST(NmpcConfigTest, TrailerAndTractorProblemsUseTheirOwnSteeringLimits) {
  auto trailer = IndependentTrailerNmpc::create(NmpcConfig{});
  auto tractor = DecentralizedTractorNmpc::create(NmpcConfig{});
  ASSERT_TRUE(trailer && tractor);
  EXPECT_DOUBLE_EQ(trailer.controller->solver().settings().input_upper(0), 25 * kDegree);
  EXPECT_DOUBLE_EQ(tractor.controller->solver().settings().input_upper(0), 35 * kDegree);
}

TEST(NmpcConfigTest, RejectsBadDimensionsAndNegativeWeightsWithAClearError) {
  NmpcConfig config;
  config.intervals = 0;
  auto created = CentralizedNmpc::create(config);
  EXPECT_FALSE(created);
  EXPECT_NE(created.error.find("intervals"), std::string::npos);

  config = NmpcConfig{};
  config.position_weight = -0.5;
  EXPECT_NE(CooperativeTractorNmpc::create(config).error.find("weights"), std::string::npos);

  config = NmpcConfig{};
  config.tractor_cost_share = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(CooperativeTractorNmpc::create(config).error.find("rho"), std::string::npos);

  config = NmpcConfig{};
  config.interval_s = 0.0;
  EXPECT_FALSE(DecentralizedNmpc::create(config));

  config = NmpcConfig{};
  config.trailer_steer_limit_rad = -0.1;
  EXPECT_NE(IndependentTrailerNmpc::create(config).error.find("steering"), std::string::npos);
}

}  // namespace
}  // namespace hitch::nmpc
