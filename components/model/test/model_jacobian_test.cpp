// Analytic Jacobians of every model view against central finite differences.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "components/model/subsystem_models.hpp"
#include "components/model/tractor_trailer_model.hpp"

namespace hitch::model {
namespace {

// Central differences with step 1e-6: truncation ~1e-12 * |f'''|, round-off ~1e-10.
constexpr double kStep = 1e-6;
constexpr double kTolerance = 1e-7;

template <class Model>
void expect_jacobians_match_finite_differences(const Model& model, const typename Model::State& x,
                                               const typename Model::Input& u,
                                               const typename Model::Parameters& p) {
  typename Model::State f;
  typename Model::StateJacobian f_x;
  typename Model::InputJacobian f_u;
  typename Model::ParameterJacobian f_p;
  model.linearize(x, u, p, f, f_x, f_u, f_p);
  EXPECT_LT((f - model.flow(x, u, p)).cwiseAbs().maxCoeff(), 1e-15);
  for (int j = 0; j < Model::kStates; ++j) {
    typename Model::State plus = x, minus = x;
    plus(j) += kStep;
    minus(j) -= kStep;
    const typename Model::State column = (model.flow(plus, u, p) - model.flow(minus, u, p)) / (2 * kStep);
    EXPECT_LT((column - f_x.col(j)).cwiseAbs().maxCoeff(), kTolerance) << "state " << j;
  }
  for (int j = 0; j < Model::kInputs; ++j) {
    typename Model::Input plus = u, minus = u;
    plus(j) += kStep;
    minus(j) -= kStep;
    const typename Model::State column = (model.flow(x, plus, p) - model.flow(x, minus, p)) / (2 * kStep);
    EXPECT_LT((column - f_u.col(j)).cwiseAbs().maxCoeff(), kTolerance) << "input " << j;
  }
  for (int j = 0; j < Model::kParameters; ++j) {
    typename Model::Parameters plus = p, minus = p;
    plus(j) += kStep;
    minus(j) -= kStep;
    const typename Model::State column = (model.flow(x, u, plus) - model.flow(x, u, minus)) / (2 * kStep);
    EXPECT_LT((column - f_p.col(j)).cwiseAbs().maxCoeff(), kTolerance) << "parameter " << j;
  }
}

CommonParameters common_parameters() {
  CommonParameters p;
  p << 1.3, 0.12, 0.9, 0.85, 0.7;  // v, beta, mu, kappa, eta
  return p;
}

TEST(TractorTrailerModelTest, JacobiansMatchFiniteDifferences) {
  TractorTrailerModel model;
  TractorTrailerModel::State x;
  x << 1.0, -2.0, 0.4, 0.1, -2.5, 0.3;
  TractorTrailerModel::Input u(0.3, -0.2);
  expect_jacobians_match_finite_differences(model, x, u, common_parameters());
  u << -0.6, 0.43;
  x(2) = -2.9;
  x(5) = 3.1;
  expect_jacobians_match_finite_differences(model, x, u, common_parameters());
}

TEST(TractorModelTest, JacobiansMatchFiniteDifferences) {
  TractorModel model;
  TractorModel::Input u;
  u << 0.35;
  expect_jacobians_match_finite_differences(model, BodyState(2.0, 1.0, -0.7), u, common_parameters());
}

TEST(TrailerModelTest, JacobiansMatchFiniteDifferencesIncludingHeldTractorSteering) {
  TrailerModel model;
  TrailerModel::Input u;
  u << -0.25;
  TrailerModel::Parameters p;
  p << common_parameters(), 0.4;
  expect_jacobians_match_finite_differences(model, BodyState(-1.0, 3.0, 1.2), u, p);
}

TEST(TractorInputModelTest, JacobiansMatchFiniteDifferencesIncludingHeldTrailerSteering) {
  TractorInputModel model;
  TractorInputModel::State x;
  x << 0.5, 0.2, 0.1, -0.6, 0.1, -0.05;
  TractorInputModel::Input u;
  u << 0.2;
  TractorInputModel::Parameters p;
  p << common_parameters(), -0.3;
  expect_jacobians_match_finite_differences(model, x, u, p);
}

}  // namespace
}  // namespace hitch::model
