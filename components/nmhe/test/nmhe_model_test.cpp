// The estimator's model: the augmented eq. (1) with logit slips, and its residuals.
#include <gtest/gtest.h>

#include "components/nmhe/nmhe_model.hpp"

namespace hitch::nmhe {
namespace {

NmheModel::State sample_state() {
  NmheModel::State x;
  x << 1.0, 2.0, 0.3, -1.5, 1.2, 0.2, 1.5, 0.8, 1.1;
  return x;
}

NmheModel::Parameters sample_parameters() {
  NmheModel::Parameters p = NmheModel::Parameters::Zero();
  p(kNodeSpeed) = 1.2;
  p(kNodeHitchAngle) = 0.1;
  p.segment<kNodeResiduals>(kNodeSqrtWeight).setConstant(10.0);
  return p;
}

TEST(NmheModelTest, SlipMapStaysInsideBoundsForEveryLogit) {
  const SlipMap map;
  for (double z : {-1e3, -30.0, -1.0, 0.0, 1.0, 30.0, 1e3}) {
    EXPECT_GE(map.slip(z), 0.25);
    EXPECT_LE(map.slip(z), 1.0);
  }
  EXPECT_NEAR(map.slip(map.logit(0.8)), 0.8, 1e-12);
}

TEST(NmheModelTest, FlowIsPaperModelWithMappedSlipsAndConstantSlips) {
  const NmheModel model;
  const NmheModel::State x = sample_state();
  const NmheModel::Input u(0.2, -0.1);
  const NmheModel::Parameters p = sample_parameters();
  const model::TractorTrailerModel base;
  model::TractorTrailerModel::Parameters base_p;
  const SlipMap& map = model.slip_map();
  base_p << 1.2, 0.1, map.slip(x(6)), map.slip(x(7)), map.slip(x(8));
  const NmheModel::State f = model.flow(x, u, p);
  EXPECT_TRUE(f.head<6>().isApprox(base.flow(x.head<6>(), u, base_p), 1e-14));
  EXPECT_EQ(f.tail<3>(), Eigen::Vector3d::Zero());
}

TEST(NmheModelTest, JacobiansMatchCentralDifferences) {
  const NmheModel model;
  const NmheModel::State x = sample_state();
  const NmheModel::Input u(0.2, -0.1);
  const NmheModel::Parameters p = sample_parameters();
  NmheModel::State f;
  NmheModel::StateJacobian f_x;
  NmheModel::InputJacobian f_u;
  NmheModel::ParameterJacobian f_p;
  model.linearize(x, u, p, f, f_x, f_u, f_p);
  const double h = 1e-6;
  for (int j = 0; j < NmheModel::kStates; ++j) {
    NmheModel::State e = NmheModel::State::Zero();
    e(j) = h;
    const NmheModel::State column = (model.flow(x + e, u, p) - model.flow(x - e, u, p)) / (2 * h);
    EXPECT_TRUE(column.isApprox(f_x.col(j), 1e-6) || (column - f_x.col(j)).norm() < 1e-8) << "state " << j;
  }
  for (int j = 0; j < NmheModel::kInputs; ++j) {
    NmheModel::Input e = NmheModel::Input::Zero();
    e(j) = h;
    const NmheModel::State column = (model.flow(x, u + e, p) - model.flow(x, u - e, p)) / (2 * h);
    EXPECT_LT((column - f_u.col(j)).norm(), 1e-7) << "input " << j;
  }
  for (int j = 0; j < 2; ++j) {
    NmheModel::Parameters e = NmheModel::Parameters::Zero();
    e(j) = h;
    const NmheModel::State column = (model.flow(x, u, p + e) - model.flow(x, u, p - e)) / (2 * h);
    EXPECT_LT((column - f_p.col(j)).norm(), 1e-7) << "parameter " << j;
  }
}

TEST(NmheModelTest, ZeroWeightDropsResidualAndItsJacobian) {
  NmheModel::Parameters p = sample_parameters();
  p(static_cast<int>(kNodeSqrtWeight) + kResidualTractorX) = 0.0;
  p(static_cast<int>(kNodeSqrtWeight) + kResidualTractorY) = 0.0;
  Eigen::Matrix<double, kNodeResiduals, 1> y;
  Eigen::Matrix<double, kNodeResiduals, NmheModel::kStates> y_x;
  Eigen::Matrix<double, kNodeResiduals, NmheModel::kInputs> y_u;
  NmheProblem::stage_output(sample_state(), NmheModel::Input(0.2, -0.1), p, y, y_x, y_u);
  EXPECT_EQ(y(kResidualTractorX), 0.0);
  EXPECT_EQ(y_x.row(kResidualTractorX).norm(), 0.0);
  EXPECT_DOUBLE_EQ(y(kResidualTrailerX), 10.0 * -1.5);
  EXPECT_DOUBLE_EQ(y(kResidualTractorSteering), 10.0 * 0.2);
  EXPECT_DOUBLE_EQ(y_u(kResidualTrailerSteering, 1), 10.0);
}

}  // namespace
}  // namespace hitch::nmhe
