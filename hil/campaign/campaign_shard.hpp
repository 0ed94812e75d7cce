#pragma once
// A shard K/N of a campaign is the runs k with k mod N = K, each with the seed and scenario it has
// in the whole campaign, so a run is the same wherever it runs. A shard writes shard.json: the
// campaign.json document (campaign_report.hpp) over its own runs, with schema
// hitch.hil.campaign-shard/1 and `shard: {index, count}`.
#include <optional>
#include <string>

namespace hitch::hil::campaign {

inline constexpr const char* kShardSchema = "hitch.hil.campaign-shard/1";
inline constexpr const char* kShardFile = "shard.json";
inline constexpr const char* kCampaignFile = "campaign.json";

struct Shard {
  int index = 0;
  int count = 1;
  bool holds(int run) const noexcept { return run % count == index; }
  std::string to_string() const;  // "K/N"
};

// "K/N" with 0 <= K < N; otherwise nullopt and error says why.
std::optional<Shard> parse_shard(const std::string& text, std::string& error);

}  // namespace hitch::hil::campaign
