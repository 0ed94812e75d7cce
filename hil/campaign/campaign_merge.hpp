#pragma once
// `hitch campaign merge --out DIR SHARD...`: shards of one campaign (campaign_shard.hpp) into
// DIR/campaign.json and DIR/campaign.md, the same bytes as the campaign run on one machine apart
// from where and when it ran (jobs, wall_time_s, execution: campaign_report.hpp's
// without_execution). Each run's folder is linked into DIR/runs/NNNN (hard links, copies across
// filesystems), so DIR reads like a local campaign's.
//
// Refused, exit 2 with the file named and nothing written: a shard file missing, truncated, of
// another or newer schema, not complete (running or interrupted), of another spec, base, seed or
// shard count than the first, listed twice, or holding other runs than its K/N; a shard K of N
// that none of the files is.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace hitch::hil::campaign {

struct ShardFile {
  std::string dir;   // as given
  std::string path;  // DIR/shard.json, or the file given
  std::optional<nlohmann::json> json;
  std::string error;  // why it cannot be read; empty when json is set
  int index = -1;
  int count = 0;
  std::string state;  // complete, running, interrupted
};

// A folder (its shard.json) or a shard.json itself.
ShardFile read_shard(const std::string& dir_or_file);

struct MergeOutcome {
  int exit_code = 0;  // 0 merged, 2 refused (nothing written), 1 failed writing
  std::vector<std::string> errors;
  int shard_count = 0;             // N, when any shard could be read
  std::vector<int> failed_shards;  // K of each shard that is not a complete, valid part
  std::string json_path;
  std::string markdown_path;
  int runs = 0;
  int completed = 0;
  int unsafe = 0;
};

MergeOutcome merge_shards(const std::string& out_dir, const std::vector<std::string>& shard_dirs);

}  // namespace hitch::hil::campaign
