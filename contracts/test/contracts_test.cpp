#include <gtest/gtest.h>

#include <string>

#include "contracts/controller_set.hpp"
#include "contracts/fix_quality.hpp"
#include "contracts/mode.hpp"
#include "contracts/solve_status.hpp"

namespace hitch::contracts {
namespace {

TEST(ContractsTest, EveryModeRunsItsControllerSet) {
  EXPECT_EQ(controller_set_of(Mode::kIdle), ControllerSet::kNone);
  EXPECT_EQ(controller_set_of(Mode::kCooperative), ControllerSet::kCooperative);
  EXPECT_EQ(controller_set_of(Mode::kCentralized), ControllerSet::kCentralized);
  EXPECT_EQ(controller_set_of(Mode::kDecentralized), ControllerSet::kDecentralized);
  EXPECT_EQ(controller_set_of(Mode::kSafeStop), ControllerSet::kSafeStop);
  EXPECT_EQ(controller_set_of(Mode::kStopped), ControllerSet::kHold);
}

TEST(ContractsTest, OnlyTrackingModesRunATrackingSet) {
  for (int m = 0; m < kModeCount; ++m) {
    const auto mode = static_cast<Mode>(m);
    const auto set = tracking_set_of(controller_set_of(mode));
    EXPECT_EQ(set.has_value(), is_tracking(mode)) << to_string(mode);
    if (set) {
      EXPECT_EQ(tracking_mode(*set), mode) << to_string(mode);
    }
  }
}

TEST(ContractsTest, TrackingSetNamesRoundTripAndOthersAreRefused) {
  for (const TrackingSet set : kTrackingSets) {
    EXPECT_EQ(parse_tracking_set(to_string(set)), set);
    EXPECT_EQ(std::string(to_string(set)), to_string(controller_set_of(tracking_mode(set))));
  }
  EXPECT_EQ(std::string(to_string(TrackingSet::kDecentralized)), "decentralized");
  EXPECT_FALSE(parse_tracking_set("safe_stop").has_value());
  EXPECT_FALSE(parse_tracking_set("Cooperative").has_value());
  EXPECT_FALSE(parse_tracking_set("").has_value());
}

TEST(ContractsTest, FixRankOrdersTheGgaCodesByGoodness) {
  EXPECT_EQ(rank_of(FixQuality::kRtkFixed), FixRank::kRtkFixed);
  EXPECT_EQ(rank_of(FixQuality::kRtkFloat), FixRank::kRtkFloat);
  EXPECT_EQ(rank_of(FixQuality::kPps), FixRank::kSingle);
  EXPECT_EQ(rank_of(FixQuality::kEstimated), FixRank::kNone);
  EXPECT_GT(rank_of(FixQuality::kRtkFixed), rank_of(FixQuality::kRtkFloat));  // GGA 4 over 5
  for (const FixRank rank : kFixRanks) {
    EXPECT_EQ(rank_of(gga_quality_of(rank)), rank) << to_string(rank);
    EXPECT_EQ(parse_fix_rank(to_string(rank)), rank);
  }
  EXPECT_FALSE(parse_fix_rank("rtk").has_value());
}

TEST(ContractsTest, SolveStatusNames) {
  EXPECT_EQ(std::string(to_string(SolveStatus::kSuccess)), "success");
  EXPECT_EQ(std::string(to_string(SolveStatus::kTimeout)), "timeout");
  EXPECT_EQ(std::string(to_string(static_cast<SolveStatus>(200))), "unknown");
}

}  // namespace
}  // namespace hitch::contracts
