// The RK4 map and its forward sensitivities: exact derivatives of the discrete map (checked
// against finite differences of the integrator itself) and fourth-order accuracy.
#include <gtest/gtest.h>

#include <cmath>

#include "components/model/subsystem_models.hpp"
#include "components/model/tractor_trailer_model.hpp"
#include "components/ocp/rk4.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::ocp {
namespace {

using model::TractorModel;
using model::TractorTrailerModel;
using Integrator = Rk4Integrator<TractorTrailerModel>;

constexpr double kStep = 1e-6;
constexpr double kTolerance = 1e-8;

TractorTrailerModel::Parameters parameters() {
  TractorTrailerModel::Parameters p;
  p << 1.2, 0.08, 0.9, 0.85, 0.75;
  return p;
}

void expect_sensitivities_match_finite_differences(const Integrator& rk4) {
  TractorTrailerModel::State x;
  x << 0.5, -1.0, 0.6, -0.4, -1.2, 0.45;
  const TractorTrailerModel::Input u(0.4, -0.3);
  const auto p = parameters();
  TractorTrailerModel::State x_next;
  Integrator::StateJacobian a;
  Integrator::InputJacobian b;
  Integrator::ParameterJacobian c;
  rk4.step_with_sensitivities(x, u, p, x_next, a, b, c);
  EXPECT_LT((x_next - rk4.step(x, u, p)).cwiseAbs().maxCoeff(), 1e-14);

  for (int j = 0; j < 6; ++j) {
    auto plus = x, minus = x;
    plus(j) += kStep;
    minus(j) -= kStep;
    EXPECT_LT(((rk4.step(plus, u, p) - rk4.step(minus, u, p)) / (2 * kStep) - a.col(j)).cwiseAbs().maxCoeff(),
              kTolerance)
        << "state " << j;
  }
  for (int j = 0; j < 2; ++j) {
    auto plus = u, minus = u;
    plus(j) += kStep;
    minus(j) -= kStep;
    EXPECT_LT(((rk4.step(x, plus, p) - rk4.step(x, minus, p)) / (2 * kStep) - b.col(j)).cwiseAbs().maxCoeff(),
              kTolerance)
        << "input " << j;
  }
  for (int j = 0; j < 5; ++j) {
    auto plus = p, minus = p;
    plus(j) += kStep;
    minus(j) -= kStep;
    EXPECT_LT(((rk4.step(x, u, plus) - rk4.step(x, u, minus)) / (2 * kStep) - c.col(j)).cwiseAbs().maxCoeff(),
              kTolerance)
        << "parameter " << j;
  }
  TractorTrailerModel::State x_next_ab;
  Integrator::StateJacobian a_only;
  Integrator::InputJacobian b_only;
  rk4.step_with_sensitivities(x, u, p, x_next_ab, a_only, b_only);
  EXPECT_EQ((a_only - a).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((b_only - b).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Rk4SensitivityTest, OneStepMatchesFiniteDifferencesOfTheDiscreteMap) {
  expect_sensitivities_match_finite_differences(Integrator(TractorTrailerModel(), 0.2));
}

TEST(Rk4SensitivityTest, SubstepsChainTheSensitivitiesExactly) {
  expect_sensitivities_match_finite_differences(Integrator(TractorTrailerModel(), 0.6, 3));
}

// Constant steering turns the tractor on a circle: theta(t) = theta0 + w t with
// w = mu v tan(kappa delta) / L_t, x(t) = x0 + mu v / w (sin theta(t) - sin theta0).
double circle_position_error(int substeps) {
  const TractorModel tractor;
  const double interval_s = 2.0;
  Rk4Integrator<TractorModel> rk4(tractor, interval_s, substeps);
  TractorModel::Parameters p;
  p << 1.0, 0.0, 0.9, 0.85, 0.9;
  TractorModel::Input u;
  u << 0.5;
  const double w = 0.9 * std::tan(0.85 * 0.5) / 1.4;
  const auto x = rk4.step(model::BodyState(0, 0, 0.2), u, p);
  const double theta = 0.2 + w * interval_s;
  const double x_exact = 0.9 / w * (std::sin(theta) - std::sin(0.2));
  const double y_exact = -0.9 / w * (std::cos(theta) - std::cos(0.2));
  EXPECT_NEAR(x(2), theta, 1e-12);  // the yaw rate is constant: RK4 is exact on it
  return std::hypot(x(0) - x_exact, x(1) - y_exact);
}

TEST(Rk4SensitivityTest, ErrorOnACircleShrinksWithTheFourthPowerOfTheStep) {
  const double coarse = circle_position_error(2);
  const double fine = circle_position_error(4);
  EXPECT_LT(coarse, 1e-4);
  EXPECT_NEAR(coarse / fine, 16.0, 1.5);
}

TEST(Rk4SensitivityTest, SensitivitiesNeverAllocate) {
  const Integrator rk4(TractorTrailerModel(), 0.2);
  TractorTrailerModel::State x = TractorTrailerModel::State::Constant(0.1), x_next;
  Integrator::StateJacobian a;
  Integrator::InputJacobian b;
  Integrator::ParameterJacobian c;
  const auto p = parameters();
  hitch::testing::AllocationCounter counter;
  rk4.step_with_sensitivities(x, TractorTrailerModel::Input(0.1, 0.1), p, x_next, a, b, c);
  rk4.step_with_sensitivities(x_next, TractorTrailerModel::Input(0.1, 0.1), p, x, a, b);
  EXPECT_EQ(counter.allocations(), 0u);
}

}  // namespace
}  // namespace hitch::ocp
