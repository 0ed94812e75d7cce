// The NMPC factories: the paper's defaults, and bad configuration rejected with a clear error.
#include <gtest/gtest.h>

#include <limits>

#include "components/nmpc/decentralized_nmpc.hpp"
#include "components/nmpc/nmpc_controller.hpp"

namespace hitch::nmpc {
namespace {

TEST(NmpcConfigTest, CentralizedDefaultsAreThePapersWeightsBoundsAndHorizon) {
  std::string error;
  auto created = CentralizedNmpc::create(NmpcConfig{}, error);
  ASSERT_TRUE(created) << error;
  EXPECT_TRUE(error.empty());
  const auto& s = created->solver().settings();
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
  std::string error;
  auto created = CooperativeTractorNmpc::create(NmpcConfig{}, error);
  ASSERT_TRUE(created) << error;
  const auto& s = created->solver().settings();
  EXPECT_DOUBLE_EQ(s.stage_weight(0), 0.9 * 0.5);
  EXPECT_DOUBLE_EQ(s.stage_weight(3), 0.1 * 0.5);
  EXPECT_DOUBLE_EQ(s.stage_weight(6), 0.9 * 5);
  EXPECT_DOUBLE_EQ(s.terminal_weight(4), 0.1 * 5);
  EXPECT_DOUBLE_EQ(s.input_upper(0), 35 * kDegree);
}

TEST(NmpcConfigTest, TrailerAndTractorProblemsUseTheirOwnSteeringLimits) {
  std::string error;
  auto trailer = IndependentTrailerNmpc::create(NmpcConfig{}, error);
  auto tractor = DecentralizedTractorNmpc::create(NmpcConfig{}, error);
  ASSERT_TRUE(trailer && tractor) << error;
  EXPECT_DOUBLE_EQ(trailer->solver().settings().input_upper(0), 25 * kDegree);
  EXPECT_DOUBLE_EQ(tractor->solver().settings().input_upper(0), 35 * kDegree);
}

// A bad configuration gives a null controller and an error that names the bad setting.
TEST(NmpcConfigTest, RejectsBadDimensionsAndNegativeWeightsWithAClearError) {
  std::string error;
  NmpcConfig config;
  config.intervals = 0;
  EXPECT_EQ(CentralizedNmpc::create(config, error), nullptr);
  EXPECT_NE(error.find("intervals"), std::string::npos) << error;

  config = NmpcConfig{};
  config.position_weight = -0.5;
  error.clear();
  EXPECT_EQ(CooperativeTractorNmpc::create(config, error), nullptr);
  EXPECT_NE(error.find("weights"), std::string::npos) << error;

  config = NmpcConfig{};
  config.tractor_cost_share = std::numeric_limits<double>::quiet_NaN();
  error.clear();
  EXPECT_EQ(CooperativeTractorNmpc::create(config, error), nullptr);
  EXPECT_NE(error.find("rho"), std::string::npos) << error;

  config = NmpcConfig{};
  config.interval_s = 0.0;
  error.clear();
  EXPECT_EQ(DecentralizedNmpc::create(config, error), nullptr);
  EXPECT_NE(error.find("interval_s"), std::string::npos) << error;

  config = NmpcConfig{};
  config.trailer_steer_limit_rad = -0.1;
  error.clear();
  EXPECT_EQ(IndependentTrailerNmpc::create(config, error), nullptr);
  EXPECT_NE(error.find("steering"), std::string::npos) << error;
}

}  // namespace
}  // namespace hitch::nmpc
