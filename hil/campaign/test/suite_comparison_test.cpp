// The demo's suite table: the cooperation gain and the verdict against the paper's gap, and a
// table built from rows names every scenario with its gains and verdict.
#include <gtest/gtest.h>

#include "hil/campaign/suite_comparison.hpp"

namespace hitch::hil::campaign {
namespace {

TEST(SuiteComparisonTest, GainIsTheDecentralizedErrorsShareCooperationRemoves) {
  EXPECT_NEAR(cooperation_gain(3.33, 7.95), 0.581, 1e-3);  // the paper's tractor on straights
  EXPECT_NEAR(cooperation_gain(0.06, 0.05), -0.2, 1e-12);
  EXPECT_EQ(cooperation_gain(0.01, 0.0), 0.0);
}

TEST(SuiteComparisonTest, VerdictFollowsThePapersBarOnBothBodies) {
  EXPECT_EQ(cooperation_verdict(0.02, 0.01, 0.35, 0.31).rfind("yes: 31 %", 0), 0u);
  EXPECT_EQ(cooperation_verdict(0.40, 0.35, 0.01, 0.0).rfind("yes: 35 %", 0), 0u);
  EXPECT_EQ(cooperation_verdict(0.02, 0.01, 0.35, 0.10).rfind("partly: 10 %", 0), 0u);
  EXPECT_EQ(cooperation_verdict(0.02, 0.01, 0.04, -0.03).rfind("no: within 5 %", 0), 0u);
  EXPECT_EQ(cooperation_verdict(0.50, 0.50, 0.40, -0.11).rfind("no: cooperative worse, by up to 11 %", 0), 0u);
}

TEST(SuiteComparisonTest, TablePairsEachCooperativeRowWithItsDecentralizedRow) {
  SuiteComparison s;
  SuiteRow cooperative{"s-bend", "dynamic", "cooperative", {0.01, 0.1, 0.02, 0.2}, {0.01, 0.1, 0.02, 0.2}, ""};
  SuiteRow decentralized{"s-bend", "dynamic", "decentralized", {0.01, 0.1, 0.04, 0.2}, {0.01, 0.1, 0.04, 0.2}, ""};
  s.rows = {cooperative, decentralized};
  s.runs = 2;
  SuiteOptions o;
  o.scenarios = {"s-bend"};
  const std::string table = suite_table(s, o);
  EXPECT_NE(table.find("1.0 / 10.0"), std::string::npos) << table;
  EXPECT_NE(table.find("   0    0    50   50"), std::string::npos) << table;
  EXPECT_NE(table.find("s-bend            dynamic   yes: 50 % better on both bodies"), std::string::npos) << table;
  EXPECT_NE(table.find("Reproduced on 1 of 1 scenario(s)"), std::string::npos) << table;
  EXPECT_NE(table.find("7.95"), std::string::npos);  // the paper's decentralized figure beside
}

TEST(SuiteComparisonTest, ARunThatStoppedBeforeThePathsEndIsNotCompared) {
  SuiteComparison s;
  SuiteRow cooperative{"cross-slope-10", "dynamic", "cooperative", {0.01, 0.1, 0.02, 0.2}, {0.01, 0.1, 0.02, 0.2}, ""};
  SuiteRow decentralized{"cross-slope-10", "dynamic", "decentralized", {0.1, 0.3, 0.0, 0.0}, {0.1, 0.3, 0.0, 0.0},
                         "jackknife at 14.6 s"};
  s.rows = {cooperative, decentralized};
  SuiteOptions o;
  o.scenarios = {"cross-slope-10"};
  const std::string table = suite_table(s, o);
  EXPECT_NE(table.find("not compared: the decentralized run stopped early (jackknife at 14.6 s)"), std::string::npos)
      << table;
  EXPECT_NE(table.find("Reproduced on 0 of 1 scenario(s)"), std::string::npos) << table;
}

}  // namespace
}  // namespace hitch::hil::campaign
