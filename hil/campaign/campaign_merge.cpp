#include "hil/campaign/campaign_merge.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "hil/campaign/campaign_files.hpp"
#include "hil/campaign/campaign_report.hpp"
#include "hil/campaign/campaign_shard.hpp"
#include "hil/campaign/json_access.hpp"

namespace hitch::hil::campaign {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// What must be equal in every shard of one campaign.
constexpr const char* kSameInEveryShard[] = {"name", "seed", "runs_planned", "kind", "identity"};

std::string runs_done(const json& shard) {
  const json* runs = json_at(shard, {"runs"});
  return fmt::format("{} of its runs finished", runs != nullptr && runs->is_array() ? runs->size() : 0);
}

// The runs shard K/N must hold: k < runs_planned with k mod N = K, each once.
std::string runs_problem(const ShardFile& shard) {
  const json& j = *shard.json;
  const int planned = static_cast<int>(number_at(j, {"runs_planned"}).value_or(-1));
  std::set<int> expected;
  for (int k = shard.index; k >= 0 && k < planned; k += shard.count) expected.insert(k);
  std::set<int> held;
  const json* runs = json_at(j, {"runs"});
  if (runs == nullptr || !runs->is_array()) return "runs: missing";
  for (const auto& run : *runs) {
    const json* index = json_at(run, {"index"});
    if (index == nullptr || !index->is_number_integer()) return "runs: a run without an index";
    if (!held.insert(index->get<int>()).second) return fmt::format("runs: run {} twice", index->get<int>());
  }
  if (held == expected) return "";
  for (int k : expected) {
    if (held.count(k) == 0) return fmt::format("runs: run {} of shard {}/{} is missing", k, shard.index, shard.count);
  }
  for (int k : held) {
    if (expected.count(k) == 0) return fmt::format("runs: run {} is not one of shard {}/{}'s", k, shard.index, shard.count);
  }
  return "runs: not those of the shard";
}

// DIR/runs/NNNN from the shard's folder: hard links, or copies where links cannot be made.
bool link_run(const fs::path& from, const fs::path& to, std::string& error) {
  std::error_code ec;
  if (fs::exists(to, ec) && fs::equivalent(from, to, ec)) return true;
  fs::remove_all(to, ec);
  fs::create_directories(to.parent_path(), ec);
  fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::create_hard_links, ec);
  if (ec) {
    fs::remove_all(to, ec);
    fs::copy(from, to, fs::copy_options::recursive, ec);
  }
  if (ec) error = fmt::format("cannot copy {} to {}: {}", from.string(), to.string(), ec.message());
  return !ec;
}

}  // namespace

ShardFile read_shard(const std::string& dir_or_file) {
  ShardFile shard;
  shard.dir = dir_or_file;
  const bool is_file = fs::is_regular_file(dir_or_file);
  shard.path = is_file ? dir_or_file : (fs::path(dir_or_file) / kShardFile).string();
  if (is_file) shard.dir = fs::path(dir_or_file).parent_path().string();
  JsonFile read = read_json_file(shard.path);
  if (!read.json) {
    shard.error = read.error;
    return shard;
  }
  if (const std::string problem = schema_problem(*read.json, kShardSchema); !problem.empty()) {
    shard.error = shard.path + ": " + problem;
    return shard;
  }
  const json* index = json_at(*read.json, {"shard", "index"});
  const json* count = json_at(*read.json, {"shard", "count"});
  if (index == nullptr || count == nullptr || !index->is_number_integer() || !count->is_number_integer() ||
      count->get<int>() < 1 || index->get<int>() < 0 || index->get<int>() >= count->get<int>()) {
    shard.error = shard.path + ": shard: not {index, count} with 0 <= index < count";
    return shard;
  }
  shard.index = index->get<int>();
  shard.count = count->get<int>();
  shard.state = string_at(*read.json, {"state"}, "");
  shard.json = std::move(read.json);
  return shard;
}

MergeOutcome merge_shards(const std::string& out_dir, const std::vector<std::string>& shard_dirs) {
  MergeOutcome outcome;
  std::vector<ShardFile> shards;
  for (const auto& dir : shard_dirs) shards.push_back(read_shard(dir));
  const ShardFile* reference = nullptr;
  std::map<int, const ShardFile*> by_index;
  for (const auto& shard : shards) {
    if (!shard.json) {
      outcome.errors.push_back(shard.error);
      continue;
    }
    if (reference == nullptr) reference = &shard;
    for (const char* key : kSameInEveryShard) {
      const json* mine = json_at(*shard.json, {key});
      const json* theirs = json_at(*reference->json, {key});
      if (mine == nullptr || theirs == nullptr || *mine != *theirs) {
        outcome.errors.push_back(fmt::format("{}: {}: differs from {}'s: not a shard of the same campaign (same spec, "
                                             "base scenario and seed)",
                                             shard.path, key, reference->path));
      }
    }
    if (shard.count != reference->count) {
      outcome.errors.push_back(fmt::format("{}: shard: {}/{} is not one of {} shards like {}", shard.path, shard.index,
                                           shard.count, reference->count, reference->path));
      continue;
    }
    if (const auto [it, fresh] = by_index.emplace(shard.index, &shard); !fresh) {
      outcome.errors.push_back(fmt::format("{}: shard {}/{} listed twice (also {})", shard.path, shard.index, shard.count,
                                           it->second->path));
      continue;
    }
    if (shard.state != "complete") {
      outcome.errors.push_back(fmt::format("{}: shard {}/{} is {} ({}): finish it with `hitch campaign run --resume {}`",
                                           shard.path, shard.index, shard.count,
                                           shard.state.empty() ? "of no known state" : shard.state, runs_done(*shard.json),
                                           shard.dir));
    } else if (const std::string problem = runs_problem(shard); !problem.empty()) {
      outcome.errors.push_back(shard.path + ": " + problem);
    }
  }
  if (reference == nullptr) {
    outcome.exit_code = 2;
    if (outcome.errors.empty()) outcome.errors.push_back("no shard folders given");
    return outcome;
  }
  outcome.shard_count = reference->count;
  for (int k = 0; k < reference->count; ++k) {
    const auto it = by_index.find(k);
    if (it == by_index.end()) {
      outcome.errors.push_back(fmt::format("missing shard {}/{}: none of the {} shard folders given is it", k,
                                           reference->count, shard_dirs.size()));
    }
    if (it == by_index.end() || it->second->state != "complete" || !runs_problem(*it->second).empty()) {
      outcome.failed_shards.push_back(k);
    }
  }
  if (!outcome.errors.empty()) {
    outcome.exit_code = 2;
    return outcome;
  }

  std::error_code ec;
  fs::create_directories(out_dir, ec);
  json records = json::array();
  Execution execution;
  execution.jobs = 0;
  for (const auto& [k, shard] : by_index) {
    const json& j = *shard->json;
    for (const auto& run : j["runs"]) {
      std::string error;
      const std::string dir = string_at(run, {"dir"}, "");
      if (!link_run(fs::path(shard->dir) / dir, fs::path(out_dir) / dir, error)) {
        outcome.errors.push_back(error);
        outcome.exit_code = 1;
        return outcome;
      }
      records.push_back(run);
    }
    execution.jobs += static_cast<int>(number_at(j, {"jobs"}).value_or(1));
    execution.wall_time_s = std::max(execution.wall_time_s, number_at(j, {"wall_time_s"}).value_or(0.0));
    if (const json* hosts = json_at(j, {"execution", "hosts"}); hosts != nullptr && hosts->is_array()) {
      for (const auto& host : *hosts) {
        if (std::find(execution.hosts.begin(), execution.hosts.end(), host) == execution.hosts.end()) {
          execution.hosts.push_back(host);
        }
      }
    }
    if (const json* entries = json_at(j, {"execution", "shards"}); entries != nullptr && entries->is_array()) {
      for (const auto& entry : *entries) execution.shards.push_back(entry);
    }
  }
  json header = header_of(*reference->json);
  header["schema"] = "hitch.hil.campaign/1";
  header.erase("shard");
  const json campaign = campaign_from_records(header, std::move(records), "complete", execution);
  outcome.json_path = (fs::path(out_dir) / kCampaignFile).string();
  outcome.markdown_path = (fs::path(out_dir) / "campaign.md").string();
  if (!write_file_atomically(outcome.json_path, campaign.dump(1) + "\n") ||
      !write_file_atomically(outcome.markdown_path, campaign_markdown(campaign))) {
    outcome.errors.push_back("cannot write " + outcome.json_path + " or " + outcome.markdown_path);
    outcome.exit_code = 1;
    return outcome;
  }
  outcome.runs = campaign["aggregates"]["runs"].get<int>();
  outcome.completed = campaign["aggregates"]["completed"].get<int>();
  outcome.unsafe = campaign["aggregates"]["unsafe"].get<int>();
  return outcome;
}

}  // namespace hitch::hil::campaign
