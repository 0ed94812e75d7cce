// The estimator's model in ocp::Rk4Integrator's closed form (NmheModel::body_rates) against the
// stage form's chain rule through the four stages on the same model: the same discrete map and
// the same derivatives, for one and for several substeps, straight, turning and with a folded
// hitch.
#include <gtest/gtest.h>

#include "components/nmhe/nmhe_model.hpp"
#include "components/ocp/rk4.hpp"

namespace hitch::nmhe {
namespace {

struct Case {
  NmheModel::State x;
  NmheModel::Input u;
  double speed_mps;
  double hitch_rad;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  NmheModel::State x;
  x << 1.0, 2.0, 0.3, -1.5, 1.2, 0.2, 1.5, 0.8, 1.1;
  out.push_back({x, NmheModel::Input(0.2, -0.1), 1.2, 0.1});
  out.push_back({x, NmheModel::Input(0.0, 0.0), 1.0, 0.0});
  x << -30.0, 12.0, -2.9, -32.0, 11.0, 3.1, -3.0, 4.0, 0.0;
  out.push_back({x, NmheModel::Input(-0.6, 0.4), 2.5, -0.9});
  out.push_back({x, NmheModel::Input(0.5, 0.3), -1.0, 0.6});
  return out;
}

void expect_same_map(int substeps) {
  const SlipMap slips{0.25, 1.0};
  const NmheModel model({}, slips);
  static_assert(ocp::ConstantRateBodies<NmheModel>);
  const ocp::Rk4Integrator<NmheModel> closed_form(model, 0.05, substeps);
  const ocp::Rk4Integrator<NmheModel, false> reference(model, 0.05, substeps);
  for (const Case& c : cases()) {
    NmheModel::Parameters p = NmheModel::Parameters::Zero();
    p(kNodeSpeed) = c.speed_mps;
    p(kNodeHitchAngle) = c.hitch_rad;
    p.segment<kNodeResiduals>(kNodeSqrtWeight).setConstant(10.0);
    NmheModel::State x1, x2;
    NmheModel::StateJacobian a1, a2;
    NmheModel::InputJacobian b1, b2;
    NmheModel::ParameterJacobian c1, c2;
    closed_form.step_with_sensitivities(c.x, c.u, p, x1, a1, b1, c1);
    reference.step_with_sensitivities(c.x, c.u, p, x2, a2, b2, c2);
    EXPECT_LT((x1 - x2).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((a1 - a2).cwiseAbs().maxCoeff(), 1e-13) << "A\n" << a1 << "\n\n" << a2;
    EXPECT_LT((b1 - b2).cwiseAbs().maxCoeff(), 1e-13) << "B\n" << b1 << "\n\n" << b2;
    EXPECT_LT((c1 - c2).cwiseAbs().maxCoeff(), 1e-13) << "C\n" << c1 << "\n\n" << c2;
    EXPECT_LT((closed_form.step(c.x, c.u, p) - x2).cwiseAbs().maxCoeff(), 1e-13);
    NmheModel::State x3;
    NmheModel::StateJacobian a3;
    NmheModel::InputJacobian b3;
    closed_form.step_with_sensitivities(c.x, c.u, p, x3, a3, b3);
    EXPECT_EQ(x3, x1);
    EXPECT_EQ(a3, a1);
    EXPECT_EQ(b3, b1);
  }
}

TEST(NmheIntegratorTest, ClosedFormIsTheGenericRk4MapWithItsDerivatives) { expect_same_map(1); }

TEST(NmheIntegratorTest, ClosedFormChainsSubstepsAsTheGenericRk4) { expect_same_map(3); }

}  // namespace
}  // namespace hitch::nmhe
