#include "hil/campaign/campaign_status.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <vector>

#include "hil/campaign/campaign_files.hpp"
#include "hil/campaign/campaign_merge.hpp"
#include "hil/campaign/campaign_report.hpp"
#include "hil/campaign/campaign_shard.hpp"
#include "hil/campaign/campaign_slurm.hpp"
#include "hil/campaign/json_access.hpp"

namespace hitch::hil::campaign {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

int integer(const json& j, std::initializer_list<const char*> keys) {
  return static_cast<int>(number_at(j, keys).value_or(0));
}

// The totals every campaign has, then whatever else the aggregates count (availability, ...).
std::string totals(const json& campaign) {
  const json& a = campaign["aggregates"];
  std::string out = fmt::format("runs: {} of {} done, {} completed, {} incomplete, {} unsafe\n", integer(a, {"runs"}),
                                integer(campaign, {"runs_planned"}), integer(a, {"completed"}),
                                integer(a, {"incomplete"}), integer(a, {"unsafe"}));
  static const std::set<std::string> kShown = {"runs", "completed", "incomplete", "unsafe", "fault_kinds"};
  for (const auto& [key, value] : a.items()) {
    if (kShown.count(key) != 0 || !value.is_object() || value.empty()) continue;
    // Its counts: numbers as they are, lists by their length, nested tables left to campaign.md.
    std::string counts;
    for (const auto& [name, item] : value.items()) {
      std::string shown;
      if (item.is_number() || item.is_string() || item.is_boolean()) shown = item.dump();
      if (item.is_array()) shown = std::to_string(item.size());
      if (shown.empty()) continue;
      if (!counts.empty()) counts.append(", ");
      counts.append(name + " " + shown);
    }
    if (!counts.empty()) out += fmt::format("{}: {}\n", key, counts);
  }
  return out;
}

std::vector<std::string> shard_folders(const fs::path& dir, int& declared_count) {
  std::vector<std::string> folders;
  if (fs::exists(dir / kShardFile)) folders.push_back(dir.string());
  const JsonFile slurm = read_json_file((dir / kSlurmFile).string());
  declared_count = slurm.json ? integer(*slurm.json, {"array"}) : 0;
  if (declared_count > 0) {
    for (int k = 0; k < declared_count; ++k) folders.push_back((dir / "shards" / std::to_string(k)).string());
    return folders;
  }
  std::error_code ec;
  std::vector<std::pair<int, std::string>> numbered;
  for (const auto& entry : fs::directory_iterator(dir / "shards", ec)) {
    const std::string name = entry.path().filename().string();
    const bool number = !name.empty() && name.size() < 10 &&
                        std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (entry.is_directory() && number) {
      numbered.emplace_back(std::stoi(name), entry.path().string());
    }
  }
  std::sort(numbered.begin(), numbered.end());
  for (const auto& [k, folder] : numbered) folders.push_back(folder);
  return folders;
}

}  // namespace

StatusReport campaign_status(const std::string& dir_text) {
  StatusReport report;
  const fs::path dir = dir_text;
  int declared_count = 0;
  const std::vector<std::string> folders = shard_folders(dir, declared_count);
  const JsonFile whole = read_json_file((dir / kCampaignFile).string());
  if (folders.empty()) {
    if (!whole.json) {
      report.exit_code = 2;
      report.error = dir_text + ": no campaign.json, shard.json or shards/K/shard.json (" + whole.error + ")";
      return report;
    }
    const json& c = *whole.json;
    report.text = fmt::format("campaign {}: {}, {:.1f} s\n", string_at(c, {"name"}, "?"), string_at(c, {"state"}, "?"),
                              number_at(c, {"wall_time_s"}).value_or(0.0)) +
                  totals(c);
    return report;
  }

  std::vector<ShardFile> shards;
  for (const auto& folder : folders) shards.push_back(read_shard(folder));
  const ShardFile* reference = nullptr;
  json records = json::array();
  std::set<int> seen;
  int complete = 0;
  std::string lines;
  for (const auto& shard : shards) {
    if (!shard.json) {
      lines += fmt::format("  {}: {}\n", shard.dir, fs::exists(shard.path) ? shard.error : "not started");
      continue;
    }
    if (reference == nullptr) reference = &shard;
    if (!seen.insert(shard.index).second) continue;
    const json& j = *shard.json;
    const json* runs = json_at(j, {"runs"});
    const int done = runs != nullptr && runs->is_array() ? static_cast<int>(runs->size()) : 0;
    int planned = 0;
    for (int k = shard.index; k < integer(j, {"runs_planned"}); k += shard.count) ++planned;
    if (shard.state == "complete") ++complete;
    if (runs != nullptr && runs->is_array()) {
      for (const auto& run : *runs) records.push_back(run);
    }
    lines += fmt::format("  shard {}/{}: {}, {} of {} runs, {} unsafe, {:.1f} s ({})\n", shard.index, shard.count,
                         shard.state, done, planned, integer(j, {"aggregates", "unsafe"}),
                         number_at(j, {"wall_time_s"}).value_or(0.0), shard.dir);
  }
  const int count = declared_count > 0 ? declared_count : (reference != nullptr ? reference->count : 0);
  if (reference == nullptr) {
    report.text = fmt::format("campaign in {}: {} shards, none started\n", dir_text, count) + lines;
    return report;
  }
  const json so_far = campaign_from_records(header_of(*reference->json), records, "running", Execution{});
  report.text = fmt::format("campaign {}: {} of {} shards complete{}\n", string_at(so_far, {"name"}, "?"), complete,
                            count, whole.json ? ", merged into " + (dir / kCampaignFile).string() : "") +
                totals(so_far) + lines;
  return report;
}

}  // namespace hitch::hil::campaign
