// The closed-form RK4 (rk4.hpp, ConstantRateBodies) against the stage form on the same model:
// the same discrete map and the same derivatives, on every view of eq. (1) the NMPCs use, for
// one and for several substeps, straight, turning and with a folded hitch.
#include <gtest/gtest.h>

#include <vector>

#include "components/model/subsystem_models.hpp"
#include "components/model/tractor_trailer_model.hpp"
#include "components/ocp/rk4.hpp"

namespace hitch::ocp {
namespace {

constexpr double kSameMapTolerance = 1e-13;

template <class Model>
void expect_same_map(const typename Model::State& x, const typename Model::Input& u,
                     const typename Model::Parameters& p, int substeps) {
  static_assert(ConstantRateBodies<Model>);
  const Rk4Integrator<Model> closed_form(Model{}, 0.2, substeps);
  const Rk4Integrator<Model, false> stages(Model{}, 0.2, substeps);
  typename Model::State x1, x2, x3;
  typename Rk4Integrator<Model>::StateJacobian a1, a2, a3;
  typename Rk4Integrator<Model>::InputJacobian b1, b2, b3;
  typename Rk4Integrator<Model>::ParameterJacobian c1, c2;
  closed_form.step_with_sensitivities(x, u, p, x1, a1, b1, c1);
  stages.step_with_sensitivities(x, u, p, x2, a2, b2, c2);
  EXPECT_LT((x1 - x2).cwiseAbs().maxCoeff(), kSameMapTolerance);
  EXPECT_LT((a1 - a2).cwiseAbs().maxCoeff(), kSameMapTolerance) << "A\n" << a1 << "\n\n" << a2;
  EXPECT_LT((b1 - b2).cwiseAbs().maxCoeff(), kSameMapTolerance) << "B\n" << b1 << "\n\n" << b2;
  EXPECT_LT((c1 - c2).cwiseAbs().maxCoeff(), kSameMapTolerance) << "C\n" << c1 << "\n\n" << c2;
  EXPECT_LT((closed_form.step(x, u, p) - x2).cwiseAbs().maxCoeff(), kSameMapTolerance);
  closed_form.step_with_sensitivities(x, u, p, x3, a3, b3);
  EXPECT_EQ(x3, x1);
  EXPECT_EQ(a3, a1);
  EXPECT_EQ(b3, b1);
}

struct Case {
  Eigen::Matrix<double, 6, 1> x;
  Eigen::Vector2d u;
  model::CommonParameters p;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  Case c;
  c.x << 1.0, 2.0, 0.3, -1.5, 1.2, 0.2;
  c.u << 0.2, -0.1;
  c.p << 1.2, 0.1, 0.9, 0.8, 0.95;
  out.push_back(c);
  c.u << 0.0, 0.0;
  c.p << 1.0, 0.0, 1.0, 1.0, 1.0;
  out.push_back(c);
  c.x << -30.0, 12.0, -2.9, -32.0, 11.0, 3.1;
  c.u << -0.6, 0.4;
  c.p << 2.5, -0.9, 0.3, 0.5, 0.7;
  out.push_back(c);
  c.u << 0.5, 0.3;
  c.p << -1.0, 0.6, 0.6, 0.25, 1.0;
  out.push_back(c);
  return out;
}

void expect_every_view_same_map(int substeps) {
  for (const Case& c : cases()) {
    expect_same_map<model::TractorTrailerModel>(c.x, c.u, c.p, substeps);
    model::TractorModel::Parameters tractor_p = c.p;
    expect_same_map<model::TractorModel>(c.x.head<3>(), c.u.head<1>(), tractor_p, substeps);
    model::TrailerModel::Parameters trailer_p;
    trailer_p << c.p, c.u(0);  // the tractor's steering held
    expect_same_map<model::TrailerModel>(c.x.tail<3>(), c.u.tail<1>(), trailer_p, substeps);
    model::TractorInputModel::Parameters whole_p;
    whole_p << c.p, c.u(1);  // the trailer's steering held
    expect_same_map<model::TractorInputModel>(c.x, c.u.head<1>(), whole_p, substeps);
  }
}

TEST(Rk4ClosedFormTest, IsTheStageFormMapWithItsDerivativesOnEveryView) { expect_every_view_same_map(1); }

TEST(Rk4ClosedFormTest, ChainsSubstepsAsTheStageForm) { expect_every_view_same_map(3); }

}  // namespace
}  // namespace hitch::ocp
