// The coupled tractor model: its Jacobians, its limit without a drawbar reaction, and the
// direction and size of the reaction it predicts.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <cmath>

#include "components/model/coupled_tractor_model.hpp"

namespace hitch::model {
namespace {

using Model = CoupledTractorModel;

Model::State state() {
  Model::State x;
  x << 1.0, -2.0, 0.4, -0.2, -2.6, 0.25;
  return x;
}

// F_0 = 0 unless given: the model then predicts the whole force.
Model::Parameters parameters(double held_trailer_steer_rad, double baseline_n = 0.0, double yaw_acceleration_n = 0.0) {
  Model::Parameters p;
  // v, beta, mu, kappa, eta, delta_i, F_0, F_a
  p << 2.0, 0.12, 0.9, 0.85, 0.7, held_trailer_steer_rad, baseline_n, yaw_acceleration_n;
  return p;
}

// The kinematic cooperative tractor's parameters: the same without F_0.
TractorInputModel::Parameters kinematic_parameters(const Model::Parameters& p) { return p.head<kCommonParameters + 1>(); }

TEST(CoupledTractorModelTest, JacobiansMatchCentralDifferences) {
  const Model model(VehicleGeometry{}, DrawbarCoupling{});
  const Model::State x = state();
  const Model::Input u = Model::Input::Constant(0.3);
  const Model::Parameters p = parameters(-0.2, 25.0, -40.0);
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
  EXPECT_EQ(coupled.flow(state(), u, parameters(-0.2)), kinematic.flow(state(), u, kinematic_parameters(parameters(-0.2))));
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
  ASSERT_GT(kinematic.flow(x, u, kinematic_parameters(p))(5), 0.05);
  const double force = coupled.drawbar_lateral_n(x, coupled.freeze(u, p));
  EXPECT_LT(force, -1.0);
  const Model::State f = coupled.flow(x, u, p);
  const Model::State f0 = kinematic.flow(x, u, kinematic_parameters(p));
  EXPECT_GT(f(2), f0(2));  // the tractor yaws left
  EXPECT_LT(f(1), 0.0);    // its rear axle slips right
  EXPECT_NEAR(f(2) - f0(2), -0.9 * 2.0 * coupled.gains().yaw_per_n * force, 1e-12);
  EXPECT_EQ(f.tail<3>(), f0.tail<3>());  // the trailer's half is eq. (1)
}

TEST(CoupledTractorModelTest, ThePushOfNowIsNotPredictedAgainOnlyItsChange) {
  const Model coupled(VehicleGeometry{}, DrawbarCoupling{});
  const TractorInputModel kinematic(VehicleGeometry{});
  const double tractor_steer = 0.15;
  const double trailer_steer = -0.1;
  Model::Parameters p = parameters(trailer_steer);
  // Both bodies as the hitch angle of the parameters has them: beta = theta - psi.
  Model::State x = Model::State::Zero();
  x(2) = 0.3;
  x(5) = 0.3 - p(kHitchAngle);
  const Model::Input u = Model::Input::Constant(tractor_steer);
  const double now = coupled.baseline_drawbar_n(tractor_steer, trailer_steer, p.head<kCommonParameters>());
  EXPECT_NEAR(now, coupled.drawbar_lateral_n(x, coupled.freeze(u, p)), 1e-9);
  ASSERT_GT(std::abs(now), 5.0);  // a push worth predicting
  p(kBaselineDrawbarForce) = now;
  // Unchanged steering and hitch angle: the push is what it is now, the prediction eq. (8)'s.
  const Model::State f0 = kinematic.flow(x, u, kinematic_parameters(p));
  EXPECT_LT((coupled.flow(x, u, p) - f0).norm(), 1e-12);
  // The trailer's plan steering further: only the change of the push turns the tractor.
  Model::Parameters later = p;
  later(kHeldInput) = trailer_steer + 0.1;
  const Model::Frozen z = coupled.freeze(u, later);
  const double change = coupled.drawbar_change_n(x, z);
  EXPECT_NEAR(change, coupled.drawbar_lateral_n(x, z) - now, 1e-12);
  EXPECT_GT(std::abs(change), 1.0);
  const Model::State f = coupled.flow(x, u, later);
  EXPECT_NEAR(f(2) - kinematic.flow(x, u, kinematic_parameters(later))(2), -0.9 * 2.0 * coupled.gains().yaw_per_n * change,
              1e-12);
}

}  // namespace
}  // namespace hitch::model
