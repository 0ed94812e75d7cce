// The model's values: paper eq. (1) by hand, and the subsystem views agreeing with the whole.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "components/model/subsystem_models.hpp"
#include "components/model/tractor_trailer_model.hpp"

namespace hitch::model {
namespace {

TractorTrailerModel::Parameters parameters(double v, double beta, double mu, double kappa, double eta) {
  TractorTrailerModel::Parameters p;
  p << v, beta, mu, kappa, eta;
  return p;
}

TEST(TractorTrailerModelTest, DefaultGeometryIsThePapers) {
  const VehicleGeometry geometry;
  EXPECT_DOUBLE_EQ(geometry.tractor_wheelbase_m, 1.4);
  EXPECT_DOUBLE_EQ(geometry.trailer_length_m, 1.3);
  EXPECT_DOUBLE_EQ(geometry.drawbar_length_m, 1.1);
  EXPECT_DOUBLE_EQ(geometry.drawbar_lateral_m, 0.20);
}

TEST(TractorTrailerModelTest, StraightDrivingMovesBothBodiesAtSlipScaledSpeedWithoutTurning) {
  const TractorTrailerModel model;
  TractorTrailerModel::State x;
  x << 0, 0, std::numbers::pi / 6, -2, 0, std::numbers::pi / 6;
  const auto f = model.flow(x, TractorTrailerModel::Input::Zero(), parameters(2.0, 0.0, 0.8, 1, 1));
  EXPECT_NEAR(f(0), 1.6 * std::cos(std::numbers::pi / 6), 1e-15);
  EXPECT_NEAR(f(1), 1.6 * std::sin(std::numbers::pi / 6), 1e-15);
  EXPECT_NEAR(f(2), 0.0, 1e-15);
  EXPECT_NEAR(f(3), 1.6 * std::cos(std::numbers::pi / 6), 1e-15);
  EXPECT_NEAR(f(5), 0.0, 1e-15);
}

TEST(TractorTrailerModelTest, YawRatesFollowEquationOne) {
  const TractorTrailerModel model;
  const double delta_t = 0.3, delta_i = -0.1, beta = 0.05;
  const double mu = 0.9, kappa = 0.85, eta = 0.7, v = 1.2;
  const auto f = model.flow(TractorTrailerModel::State::Zero(), TractorTrailerModel::Input(delta_t, delta_i),
                            parameters(v, beta, mu, kappa, eta));
  EXPECT_NEAR(f(2), mu * v * std::tan(kappa * delta_t) / 1.4, 1e-15);
  const double joint = eta * delta_i + beta;
  EXPECT_NEAR(f(5), mu * v / 1.3 * (std::sin(joint) - 1.1 / 1.4 * std::tan(kappa * delta_t) * std::cos(joint)),
              1e-15);
}

TEST(TractorTrailerModelTest, TrailerSteeringNeverReachesTheTractor) {
  const TractorTrailerModel model;
  TractorTrailerModel::State f;
  TractorTrailerModel::StateJacobian f_x;
  TractorTrailerModel::InputJacobian f_u;
  TractorTrailerModel::ParameterJacobian f_p;
  model.linearize(TractorTrailerModel::State::Constant(0.3), TractorTrailerModel::Input(0.2, 0.3),
                  parameters(1, 0.1, 0.9, 0.9, 0.9), f, f_x, f_u, f_p);
  EXPECT_EQ(f_u.col(1).head<3>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((f_x.topRightCorner<3, 3>().cwiseAbs().maxCoeff()), 0.0);
}

TEST(SubsystemModelsTest, ViewsReproduceTheWholeModelsRows) {
  const TractorTrailerModel whole;
  TractorTrailerModel::State x;
  x << 1, 2, 0.3, 0.2, 1.5, 0.25;
  const TractorTrailerModel::Input u(0.2, -0.15);
  const auto p = parameters(1.1, 0.07, 0.95, 0.8, 0.85);
  const auto f = whole.flow(x, u, p);

  TractorModel::Input u1;
  u1 << u(0);
  EXPECT_LT((TractorModel().flow(x.head<3>(), u1, p) - f.head<3>()).cwiseAbs().maxCoeff(), 1e-15);

  TrailerModel::Input u2;
  u2 << u(1);
  TrailerModel::Parameters p2;
  p2 << p, u(0);
  EXPECT_LT((TrailerModel().flow(x.tail<3>(), u2, p2) - f.tail<3>()).cwiseAbs().maxCoeff(), 1e-15);

  TractorInputModel::Parameters p_held;
  p_held << p, u(1);
  EXPECT_LT((TractorInputModel().flow(x, u1, p_held) - f).cwiseAbs().maxCoeff(), 1e-15);
}

}  // namespace
}  // namespace hitch::model
