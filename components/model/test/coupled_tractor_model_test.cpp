// The coupled tractor model: its Jacobians, its limit without a drawbar reaction, and the
// direction and size of the reaction it predicts.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "components/model/coupled_tractor_model.hpp"

namespace hitch::model {
namespace {

using Model = CoupledTractorModel;

Model::State state() {
  Model::State x;
  x << 1.0, -2.0, 0.4, -0.2, -2.6, 0.25;
  return x;
}

Model::Parameters parameters(double held_trailer_steer_rad) {
  Model::Parameters p;
  p << 2.0, 0.12, 0.9, 0.85, 0.7, held_trailer_steer_rad;  // v, beta, mu, kappa, eta, delta_i
  return p;
}

TEST(CoupledTractorModelTest, JacobiansMatchCentralDifferences) {
  const Model model(VehicleGeometry{}, DrawbarCoupling{});
  const Model::State x = state();
  const Model::Input u = Model::Input::Constant(0.3);
  const Model::Parameters p = parameters(-0.2);
  Model::State f;
  Model::StateJacobian f_x;
  Model::InputJacobian f_u;
  Model::ParameterJacobian f_p;
  model.linearize(x, u, p, f, f_x, f_u, f_p);
  EXPECT_LT((f - model.flow(x, u, p)).cwiseAbs().maxCoeff(), 1e-15);
  constexpr double h = 1e-6;
  for (int j = 0; j < Model::kStates; ++j) {
    Model::State plus = x, minus = x;
    plus(j) += h;
    minus(j) -= h;
    EXPECT_LT(((model.flow(plus, u, p) - model.flow(minus, u, p)) / (2 * h) - f_x.col(j)).cwiseAbs().maxCoeff(), 1e-7)
        << "state " << j;
  }
  const Model::Input up = u + Model::Input::Constant(h), um = u - Model::Input::Constant(h);
  EXPECT_LT(((model.flow(x, up, p) - model.flow(x, um, p)) / (2 * h) - f_u).cwiseAbs().maxCoeff(), 1e-7);
  for (int j = 0; j < Model::kParameters; ++j) {
    Model::Parameters plus = p, minus = p;
    plus(j) += h;
    minus(j) -= h;
    EXPECT_LT(((model.flow(x, u, plus) - model.flow(x, u, minus)) / (2 * h) - f_p.col(j)).cwiseAbs().maxCoeff(), 1e-7)
        << "parameter " << j;
  }
}

TEST(CoupledTractorModelTest, WithoutTrailerMassAndDragItIsTheKinematicCooperativeModel) {
  DrawbarCoupling none;
  none.trailer_mass_kg = 0.0;
  none.trailer_rolling_resistance_n = 0.0;
  const Model coupled(VehicleGeometry{}, none);
  const TractorInputModel kinematic(VehicleGeometry{});
  const Model::Input u = Model::Input::Constant(0.3);
  EXPECT_EQ(coupled.flow(state(), u, parameters(-0.2)), kinematic.flow(state(), u, parameters(-0.2)));
}

TEST(CoupledTractorModelTest, GainsFollowFromTheAxleStiffnessesAndTheHitchOverhang) {
  const DrawbarGains g = drawbar_gains(DrawbarCoupling{}, 1.4);
  // k_slip = (1 + 1.1 / 1.4) / 35600, k_yaw = (1.1 / 1.4 / 16250 + k_slip) / 1.4, m_c = 400 x 0.1 / 1.3.
  EXPECT_NEAR(g.slip_per_n, 5.0160e-5, 1e-8);
  EXPECT_NEAR(g.yaw_per_n, 7.0366e-5, 1e-8);
  EXPECT_NEAR(g.pin_mass_kg, 30.769, 1e-3);
}

TEST(CoupledTractorModelTest, ATrailerTurningLeftPushesTheTractorsTailRightAndTurnsItLeft) {
  DrawbarCoupling inertia_only;
  inertia_only.trailer_rolling_resistance_n = 0.0;
  const Model coupled(VehicleGeometry{}, inertia_only);
  const TractorInputModel kinematic(VehicleGeometry{});
  Model::State x = Model::State::Zero();  // both bodies heading east
  x(3) = -2.4;
  const Model::Input u = Model::Input::Zero();
  // The trailer's plan turns it left: its kinematic yaw rate is positive.
  const Model::Parameters p = parameters(0.2);
  ASSERT_GT(kinematic.flow(x, u, p)(5), 0.05);
  const double force = coupled.drawbar_lateral_n(x, coupled.freeze(u, p));
  EXPECT_LT(force, -1.0);
  const Model::State f = coupled.flow(x, u, p);
  const Model::State f0 = kinematic.flow(x, u, p);
  EXPECT_GT(f(2), f0(2));  // the tractor yaws left
  EXPECT_LT(f(1), 0.0);    // its rear axle slips right
  EXPECT_NEAR(f(2) - f0(2), -0.9 * 2.0 * coupled.gains().yaw_per_n * force, 1e-12);
  EXPECT_EQ(f.tail<3>(), f0.tail<3>());  // the trailer's half is eq. (1)
}

}  // namespace
}  // namespace hitch::model
