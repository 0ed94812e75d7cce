// The two reference QPs of /work/shared/bench (README there gives their optimal objective,
// u_0 and active input bounds), read by qp_json and solved by both backends.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>

#include "components/ocp/qp_json.hpp"
#include "components/ocp/riccati_ipm.hpp"
#include "components/ocp/sparse_ldl_ipm.hpp"
#include "components/ocp/test/qp_test_problems.hpp"

namespace hitch::ocp {
namespace {

std::string reference_folder() {
  const char* root = std::getenv("HITCH_SOURCE_DIR");
  return root == nullptr ? std::string() : std::string(root) + "/../shared/bench";
}

struct Reference {
  const char* file;
  double objective;
  double u0_deg[2];
  int active_input_bounds;
};

constexpr Reference kInactive{"ocp-qp-inactive.json", -1.8749039028, {-6.872, -18.654}, 0};
constexpr Reference kActive{"ocp-qp-active.json", -6.8388076902, {-12.217, -25.000}, 4};

// An input bound counts as active when its multiplier is clearly positive and the gap is nil.
int active_input_bounds(const OcpQp<6, 2>& qp, const QpSolution<6, 2>& sol) {
  int active = 0;
  for (int k = 0; k < qp.horizon(); ++k) {
    const auto kk = static_cast<std::size_t>(k);
    for (int j = 0; j < 2; ++j) {
      const double u = sol.u[kk][j];
      if (sol.lam_lbu[kk][j] > 1e-6 && std::abs(u - qp.stages[kk].lbu[j]) < 1e-8) ++active;
      if (sol.lam_ubu[kk][j] > 1e-6 && std::abs(u - qp.stages[kk].ubu[j]) < 1e-8) ++active;
    }
  }
  return active;
}

template <typename Solver>
class ReferenceQpTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (reference_folder().empty() || !std::filesystem::is_directory(reference_folder())) {
      GTEST_SKIP() << "reference QPs not found: HITCH_SOURCE_DIR/../shared/bench is absent "
                      "(HITCH_SOURCE_DIR=" << (std::getenv("HITCH_SOURCE_DIR") ? std::getenv("HITCH_SOURCE_DIR") : "unset")
                   << ")";
    }
  }

  void expect_reference(const Reference& ref) {
    const auto file = read_reference_qp_json(reference_folder() + "/" + ref.file);
    ASSERT_TRUE(file.qp.has_value()) << file.error;
    const OcpQp<6, 2>& qp = *file.qp;
    ASSERT_EQ(qp.horizon(), 15);
    Solver solver(15);
    QpSolution<6, 2> sol(15);
    ASSERT_EQ(solver.solve(qp, sol, SolveBudget{}), SolveStatus::kSuccess) << ref.file;
    EXPECT_NEAR(sol.objective, ref.objective, 1e-8 * std::abs(ref.objective)) << ref.file;
    constexpr double kDegPerRad = 180.0 / std::numbers::pi;
    EXPECT_NEAR(sol.u[0][0] * kDegPerRad, ref.u0_deg[0], 5e-4) << ref.file;
    EXPECT_NEAR(sol.u[0][1] * kDegPerRad, ref.u0_deg[1], 5e-4) << ref.file;
    EXPECT_EQ(active_input_bounds(qp, sol), ref.active_input_bounds) << ref.file;
    EXPECT_LT(test::kkt_violation(qp, sol).max(), 1e-7) << ref.file;
    last_solution_ = sol;
  }

  QpSolution<6, 2> last_solution_{15};
};

using ReferenceBackends = ::testing::Types<RiccatiIpmSolver<6, 2>, SparseLdlIpmSolver<6, 2>>;
TYPED_TEST_SUITE(ReferenceQpTest, ReferenceBackends);

TYPED_TEST(ReferenceQpTest, InactiveQpReachesReferenceObjectiveWithNoActiveBound) {
  this->expect_reference(kInactive);
}

TYPED_TEST(ReferenceQpTest, ActiveQpReachesReferenceObjectiveWithTrailerSteeringSaturated) {
  this->expect_reference(kActive);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(this->last_solution_.u[static_cast<std::size_t>(k)][1], -25.0 * std::numbers::pi / 180.0, 1e-8)
        << "delta_i at k=" << k;
  }
}

TEST(ReferenceQpJsonTest, FixedStageZeroStateBecomesInitialState) {
  if (!std::filesystem::is_directory(reference_folder())) {
    GTEST_SKIP() << "reference QPs not found: HITCH_SOURCE_DIR/../shared/bench is absent";
  }
  const auto file = read_reference_qp_json(reference_folder() + "/ocp-qp-active.json");
  ASSERT_TRUE(file.qp.has_value()) << file.error;
  EXPECT_TRUE(file.qp->initial_state_fixed);
  EXPECT_EQ(file.qp->initial_state, (Eigen::Matrix<double, 6, 1>::Zero()));
  EXPECT_EQ(file.qp->stages[0].lbx[0], -kInfinity);  // not also a soft bound
  EXPECT_NEAR(file.qp->stages[3].ubu[1], 25.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_EQ(file.qp->stages[15].Q(0, 0), 5.0);
}

TEST(ReferenceQpJsonTest, MissingFileGivesAnError) {
  const auto file = read_reference_qp_json("/nonexistent/ocp-qp.json");
  EXPECT_FALSE(file.qp.has_value());
  EXPECT_NE(file.error.find("cannot open"), std::string::npos);
}

TEST(ReferenceQpJsonTest, MalformedDocumentsGiveErrorsNotCrashes) {
  for (const char* text :
       {"", "{", "[]", R"({"format":"other"})", R"({"format":"hitch.bench.ocp_qp/1","N":1})",
        R"({"format":"hitch.bench.ocp_qp/1","N":1,"nx":[6,6],"nu":[2,0],"stages":[{},{}]})"}) {
    const auto file = parse_reference_qp_json(text);
    EXPECT_FALSE(file.qp.has_value()) << text;
    EXPECT_FALSE(file.error.empty()) << text;
  }
}

}  // namespace
}  // namespace hitch::ocp
