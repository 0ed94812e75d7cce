#include <gtest/gtest.h>

#include "hil/campaign/campaign_files.hpp"
#include "hil/campaign/campaign_shard.hpp"
#include "hil/campaign/campaign_slurm.hpp"

namespace hitch::hil::campaign {
namespace {

TEST(ShardParseTest, KOfNCountsFromZero) {
  std::string error;
  const auto shard = parse_shard("3/4", error);
  ASSERT_TRUE(shard.has_value()) << error;
  EXPECT_EQ(shard->index, 3);
  EXPECT_EQ(shard->count, 4);
  EXPECT_TRUE(shard->holds(7));
  EXPECT_FALSE(shard->holds(8));
  EXPECT_EQ(shard->to_string(), "3/4");
}

TEST(ShardParseTest, OutOfRangeOrMalformedShardsAreRefusedSayingWhy) {
  std::string error;
  EXPECT_FALSE(parse_shard("5/4", error));
  EXPECT_EQ(error, "--shard 5/4: K must be in 0..3 (shards are counted from 0)");
  EXPECT_FALSE(parse_shard("4/4", error));
  EXPECT_FALSE(parse_shard("0/0", error));
  EXPECT_EQ(error, "--shard 0/0: N must be at least 1");
  for (const char* bad : {"", "1", "1/", "/4", "-1/4", "1/4x", "a/b", "1.5/4"}) {
    EXPECT_FALSE(parse_shard(bad, error)) << bad;
  }
}

TEST(SchemaProblemTest, NewerVersionIsToldApartFromAnotherSchema) {
  EXPECT_EQ(schema_problem({{"schema", "hitch.hil.campaign/1"}}, "hitch.hil.campaign/1"), "");
  EXPECT_NE(schema_problem({{"schema", "hitch.hil.campaign/2"}}, "hitch.hil.campaign/1").find("is newer than"),
            std::string::npos);
  EXPECT_NE(schema_problem({{"schema", "something/1"}}, "hitch.hil.campaign/1").find("is not hitch.hil.campaign/1"),
            std::string::npos);
  EXPECT_NE(schema_problem(nlohmann::json::object(), "hitch.hil.campaign/1").find("has no schema"), std::string::npos);
}

TEST(ShellQuoteTest, QuotesSingleQuotes) {
  EXPECT_EQ(shell_quote("/a b/c"), "'/a b/c'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
}

}  // namespace
}  // namespace hitch::hil::campaign
