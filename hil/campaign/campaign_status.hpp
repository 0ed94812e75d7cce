#pragma once
// `hitch campaign status DIR`: how far a campaign is, from its files while it runs. DIR is a
// campaign's folder (its campaign.json, rewritten every few seconds while it runs), a shard's
// folder (shard.json), or the folder of `hitch campaign slurm` (its shards/K/shard.json, and
// slurm/slurm.json for the shard count, so shards not started yet are listed too). The totals
// are the campaign's aggregates (campaign_report.hpp) over every run finished so far.
#include <string>

namespace hitch::hil::campaign {

struct StatusReport {
  int exit_code = 0;  // 0 shown, 2 DIR holds no campaign
  std::string text;
  std::string error;
};

StatusReport campaign_status(const std::string& dir);

}  // namespace hitch::hil::campaign
