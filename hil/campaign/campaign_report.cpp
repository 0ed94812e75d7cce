#include "hil/campaign/campaign_report.hpp"

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <string_view>

#include "hil/campaign/campaign_availability.hpp"
#include "hil/campaign/json_access.hpp"

namespace hitch::hil::campaign {
namespace {

using nlohmann::json;

constexpr std::array<const char*, 6> kModesBySeverity = {"IDLE",          "COOPERATIVE", "CENTRALIZED",
                                                         "DECENTRALIZED", "SAFE_STOP",   "STOPPED"};

// Nearest-rank percentile of sorted values.
double percentile(const std::vector<double>& sorted, double p) {
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

json latency_json(std::vector<double> latencies) {
  if (latencies.empty()) return {{"p50", nullptr}, {"p99", nullptr}, {"max", nullptr}, {"samples", 0}};
  std::sort(latencies.begin(), latencies.end());
  return {{"p50", percentile(latencies, 0.5)},
          {"p99", percentile(latencies, 0.99)},
          {"max", latencies.back()},
          {"samples", latencies.size()}};
}

json scalar_to_json(const YAML::Node& node) {
  const std::string& text = node.Scalar();
  if (node.Tag() != "?") return text;  // quoted: a string whatever it looks like
  if (text == "true") return true;
  if (text == "false") return false;
  if (text == "null" || text == "~" || text.empty()) return nullptr;
  std::istringstream in(text);
  long long integer = 0;
  if ((in >> integer) && in.eof()) return integer;
  std::istringstream in_double(text);
  double number = 0.0;
  if ((in_double >> number) && in_double.eof()) return number;
  return text;
}

json yaml_to_json(const YAML::Node& node) {
  if (node.IsMap()) {
    json out = json::object();
    for (const auto& entry : node) out[entry.first.Scalar()] = yaml_to_json(entry.second);
    return out;
  }
  if (node.IsSequence()) {
    json out = json::array();
    for (const auto& item : node) out.push_back(yaml_to_json(item));
    return out;
  }
  if (node.IsScalar()) return scalar_to_json(node);
  return nullptr;
}

// "gps_jump at 25.857 s not detected within its budget" -> "gps_jump not detected within its
// budget": the aggregate counts runs per kind of reason; each run's own list keeps the times.
// (By hand, not std::regex: GCC 12's <regex> trips -Wmaybe-uninitialized in the sanitizer build.)
std::string reason_category(const std::string& reason) {
  constexpr std::string_view kAt = " at ";
  constexpr std::string_view kNumber = "-+0123456789.eE";
  std::string out;
  std::size_t i = 0;
  while (i < reason.size()) {
    if (reason.compare(i, kAt.size(), kAt) == 0) {
      std::size_t j = i + kAt.size();
      while (j < reason.size() && kNumber.find(reason[j]) != std::string_view::npos) ++j;
      if (j > i + kAt.size() && reason.compare(j, 2, " s") == 0) {
        i = j + 2;
        continue;
      }
    }
    out += reason[i++];
  }
  return out;
}

bool run_unsafe(const RunResult& r) { return !r.summary || flag_at(*r.summary, {"safety", "unsafe"}); }

const json* summary_of(const json& record) {
  const json* summary = json_at(record, {"summary"});
  return summary != nullptr && summary->is_object() ? summary : nullptr;
}

json fault_kinds_json(const json& records) {
  std::map<std::string, std::vector<double>> latencies;
  std::map<std::string, int> injected;
  std::map<std::string, int> not_injected;
  std::map<std::string, int> missed;
  std::map<std::string, std::map<std::string, int>> responses;
  for (const auto& record : records) {
    const json* summary = summary_of(record);
    const json* faults = summary != nullptr ? json_at(*summary, {"faults"}) : nullptr;
    if (faults == nullptr || !faults->is_array()) continue;
    for (const auto& fault : *faults) {
      const std::string kind = string_at(fault, {"kind"}, "unknown");
      // A fault whose time came after the run had stopped was never injected.
      if (const json* was = json_at(fault, {"injected"}); was != nullptr && was->is_boolean() && !was->get<bool>()) {
        ++not_injected[kind];
        continue;
      }
      ++injected[kind];
      if (flag_at(fault, {"missed"})) ++missed[kind];
      const auto at_s = number_at(fault, {"at_s"});
      const auto detected_s = number_at(fault, {"detected_at_s"});
      if (at_s && detected_s) latencies[kind].push_back(*detected_s - *at_s);
      ++responses[kind][string_at(fault, {"response"}, "none")];
    }
  }
  json out = json::object();
  for (const auto& [kind, count] : not_injected) out[kind]["not_injected"] = count;
  for (const auto& [kind, count] : injected) {
    out[kind].update({{"injected", count},
                 {"not_injected", not_injected[kind]},
                 {"missed", missed[kind]},
                 {"detected", latencies[kind].size()},
                 {"detection_latency_s", latency_json(latencies[kind])},
                 {"led_to", responses[kind]}});
  }
  for (auto& [kind, k] : out.items()) {
    if (!k.contains("injected")) {
      k.update({{"injected", 0}, {"missed", 0}, {"detected", 0}, {"detection_latency_s", latency_json({})},
                {"led_to", json::object()}});
    }
  }
  return out;
}

// Per body, straights and curves: the mean of the runs' mean errors and the largest maximum.
json segment_tracking_json(int c, const json& records) {
  json out = json::object();
  for (const char* body : {"tractor", "trailer"}) {
    for (const char* part : {"straight", "curve"}) {
      double sum_m = 0.0;
      int samples = 0;
      std::optional<double> max_m;
      for (const auto& record : records) {
        const json* combination = json_at(record, {"combination"});
        if (combination == nullptr || !combination->is_number_integer() || combination->get<int>() != c) continue;
        const json* summary = summary_of(record);
        if (summary == nullptr) continue;
        if (const auto mean = number_at(*summary, {"tracking", body, part, "mean_m"})) {
          sum_m += *mean;
          ++samples;
        }
        if (const auto m = number_at(*summary, {"tracking", body, part, "max_m"})) max_m = std::max(max_m.value_or(*m), *m);
      }
      out[body][part] = {{"mean_m", samples > 0 ? json(sum_m / samples) : json(nullptr)},
                         {"max_m", max_m ? json(*max_m) : json(nullptr)}};
    }
  }
  return out;
}

json combination_json(const json& values, int c, const json& records) {
  int runs = 0, completed = 0, unsafe = 0, detected = 0, faults = 0;
  double sum_mean_m[2] = {0.0, 0.0};
  int mean_samples = 0;
  std::optional<double> max_error_m;
  int severity = -1;
  std::string severe_mode = "none";
  std::vector<double> latencies;
  for (const auto& record : records) {
    const json* combination = json_at(record, {"combination"});
    if (combination == nullptr || !combination->is_number_integer() || combination->get<int>() != c) continue;
    ++runs;
    if (flag_at(record, {"unsafe"})) ++unsafe;
    const json* summary = summary_of(record);
    if (summary == nullptr) continue;
    ++completed;
    const json& s = *summary;
    const auto tractor_mean = number_at(s, {"tracking", "tractor", "all", "mean_m"});
    const auto trailer_mean = number_at(s, {"tracking", "trailer", "all", "mean_m"});
    if (tractor_mean && trailer_mean) {
      sum_mean_m[0] += *tractor_mean;
      sum_mean_m[1] += *trailer_mean;
      ++mean_samples;
    }
    for (const char* body : {"tractor", "trailer"}) {
      if (const auto m = number_at(s, {"tracking", body, "all", "max_m"})) max_error_m = std::max(max_error_m.value_or(*m), *m);
    }
    const std::string mode = most_severe_mode(s);
    if (mode_severity(mode) > severity) {
      severity = mode_severity(mode);
      severe_mode = mode;
    }
    if (const json* run_faults = json_at(s, {"faults"}); run_faults != nullptr && run_faults->is_array()) {
      for (const auto& fault : *run_faults) {
        ++faults;
        const auto at_s = number_at(fault, {"at_s"});
        const auto detected_s = number_at(fault, {"detected_at_s"});
        if (at_s && detected_s) {
          ++detected;
          latencies.push_back(*detected_s - *at_s);
        }
      }
    }
  }
  json mean = nullptr;
  if (mean_samples > 0) mean = {{"tractor", sum_mean_m[0] / mean_samples}, {"trailer", sum_mean_m[1] / mean_samples}};
  return {{"values", values},
          {"runs", runs},
          {"completed", completed},
          {"unsafe", unsafe},
          {"tracking_mean_m", mean},
          {"tracking_max_m", max_error_m ? json(*max_error_m) : json(nullptr)},
          {"tracking", segment_tracking_json(c, records)},
          {"most_severe_mode", severe_mode},
          {"faults", faults},
          {"detected", detected},
          {"detection_latency_s", latency_json(latencies)}};
}

json grid_json(const json& grid_header, const json& records) {
  json combinations = json::array();
  int c = 0;
  for (const auto& values : grid_header["points"]) combinations.push_back(combination_json(values, c++, records));
  return {{"fault", grid_header["fault"]},
          {"axes", grid_header["axes"]},
          {"repeat", grid_header["repeat"]},
          {"combinations", combinations}};
}

// The values of grid combination c: the same order as scenario_draw (first axis slowest).
json grid_points(const CampaignSpec& spec) {
  json points = json::array();
  const int count = spec.repeat > 0 ? spec.run_count() / spec.repeat : 0;
  for (int c = 0; c < count; ++c) {
    json values = json::object();
    int rest = c;
    for (auto a = spec.axes.size(); a-- > 0;) {
      const auto& axis = spec.axes[a];
      const int n = static_cast<int>(axis.values.size());
      values[axis.key] = scalar_to_json(YAML::Load(axis.values[static_cast<std::size_t>(rest % n)]));
      rest /= n;
    }
    points.push_back(std::move(values));
  }
  return points;
}

}  // namespace

int mode_severity(const std::string& mode) noexcept {
  for (std::size_t i = 0; i < kModesBySeverity.size(); ++i) {
    if (mode == kModesBySeverity[i]) return static_cast<int>(i);
  }
  return -1;
}

std::string most_severe_mode(const json& summary) {
  std::string worst = "none";
  const json* modes = json_at(summary, {"modes"});
  if (modes == nullptr || !modes->is_array()) return worst;
  for (const auto& change : *modes) {
    // The end of the path (SAFE_STOP or STOPPED with reason path_complete, then STOPPED) is the
    // normal end of a run, not a mode a fault led to.
    if (string_at(change, {"reason"}, "") == "path_complete") break;
    const std::string mode = string_at(change, {"mode"}, "");
    if (mode_severity(mode) > mode_severity(worst)) worst = mode;
  }
  return worst;
}

json yaml_text_to_json(const std::string& yaml_text) { return yaml_to_json(YAML::Load(yaml_text)); }

json campaign_header(const CampaignSpec& spec, const json& identity) {
  json header = {{"schema", "hitch.hil.campaign/1"},
                 {"name", spec.name},
                 {"spec", spec.file},
                 {"base", spec.base_file},
                 {"seed", spec.seed},
                 {"kind", spec.is_grid ? "grid" : "random"},
                 {"runs_planned", spec.run_count()},
                 {"identity", identity}};
  if (spec.is_grid) {
    json axes = json::array();
    for (const auto& axis : spec.axes) axes.push_back(axis.key);
    json fixed = json::object();
    for (const auto& [key, value] : spec.grid_fixed) fixed[key] = scalar_to_json(YAML::Load(value));
    header["grid"] = {{"fault", fixed}, {"axes", axes}, {"repeat", spec.repeat}, {"points", grid_points(spec)}};
  }
  return header;
}

json header_of(const json& campaign) {
  json header = json::object();
  for (const char* key : {"schema", "name", "spec", "base", "seed", "kind", "runs_planned", "identity", "shard"}) {
    if (const json* value = json_at(campaign, {key})) header[key] = *value;
  }
  if (const json* grid = json_at(campaign, {"grid"}); grid != nullptr && grid->is_object()) {
    json points = json::array();
    if (const json* combinations = json_at(*grid, {"combinations"}); combinations != nullptr && combinations->is_array()) {
      for (const auto& c : *combinations) points.push_back(c.contains("values") ? c["values"] : json::object());
    }
    header["grid"] = {{"fault", grid->contains("fault") ? (*grid)["fault"] : json::object()},
                      {"axes", grid->contains("axes") ? (*grid)["axes"] : json::array()},
                      {"repeat", grid->contains("repeat") ? (*grid)["repeat"] : json(1)},
                      {"points", points}};
  }
  return header;
}

json run_record(const RunResult& r, bool is_grid) {
  json run = {{"index", r.run->index},
              {"dir", r.dir},
              {"seed", r.run->seed},
              {"completed", r.summary.has_value()},
              {"unsafe", run_unsafe(r)},
              {"exit", r.child.describe()},
              {"wall_time_s", r.child.wall_time_s},
              {"scenario", yaml_text_to_json(r.run->scenario_yaml)},
              {"summary", r.summary ? *r.summary : json(nullptr)}};
  if (!r.incomplete_reason.empty()) run["incomplete_reason"] = r.incomplete_reason;
  if (is_grid) {
    run["combination"] = r.run->combination;
    json point = json::object();
    for (const auto& [key, value] : r.run->grid_point) point[key] = scalar_to_json(YAML::Load(value));
    run["grid_point"] = point;
  }
  return run;
}

json campaign_from_records(const json& header, json records, const std::string& state, const Execution& execution) {
  std::sort(records.begin(), records.end(), [](const json& a, const json& b) {
    return number_at(a, {"index"}).value_or(0.0) < number_at(b, {"index"}).value_or(0.0);
  });
  int completed = 0, unsafe = 0;
  std::map<std::string, int> reasons;
  for (const auto& record : records) {
    const json* summary = summary_of(record);
    if (summary != nullptr) ++completed;
    if (flag_at(record, {"unsafe"})) ++unsafe;
    if (summary == nullptr) ++reasons["incomplete"];
    const json* unsafe_reasons = summary != nullptr ? json_at(*summary, {"safety", "reasons"}) : nullptr;
    if (summary != nullptr && flag_at(*summary, {"safety", "unsafe"}) && unsafe_reasons != nullptr &&
        unsafe_reasons->is_array()) {
      for (const auto& reason : *unsafe_reasons) {
        ++reasons[reason_category(reason.is_string() ? reason.get<std::string>() : reason.dump())];
      }
    }
  }
  json out = header;
  out.erase("grid");
  out["state"] = state;
  out["jobs"] = execution.jobs;
  out["wall_time_s"] = execution.wall_time_s;
  out["execution"] = {{"hosts", execution.hosts}, {"shards", execution.shards}};
  out["aggregates"] = {{"runs", records.size()},
                       {"completed", completed},
                       {"incomplete", static_cast<int>(records.size()) - completed},
                       {"unsafe", unsafe},
                       {"unsafe_reasons", reasons},
                       {"fault_kinds", fault_kinds_json(records)},
                       {"availability", availability_json(records)}};
  if (const json* grid = json_at(header, {"grid"}); grid != nullptr && grid->is_object()) out["grid"] = grid_json(*grid, records);
  out["runs"] = std::move(records);
  return out;
}

json without_execution(json campaign) {
  for (const char* key : {"jobs", "wall_time_s", "execution"}) campaign.erase(key);
  if (campaign.contains("runs") && campaign["runs"].is_array()) {
    for (auto& run : campaign["runs"]) {
      if (!run.is_object()) continue;
      run.erase("wall_time_s");
      if (!run.contains("summary") || !run["summary"].is_object()) continue;
      json& summary = run["summary"];
      summary.erase("wall_time_s");
      if (!summary.contains("solver") || !summary["solver"].is_object()) continue;
      // Measured solve times (max_us, median_us, p99_us): wall time, not the simulation's.
      for (auto& [solver, figures] : summary["solver"].items()) {
        if (!figures.is_object()) continue;
        for (auto it = figures.begin(); it != figures.end();) {
          const std::string& key = it.key();
          it = key.size() > 3 && key.compare(key.size() - 3, 3, "_us") == 0 ? figures.erase(it) : std::next(it);
        }
      }
    }
  }
  return campaign;
}

json campaign_json(const CampaignSpec& spec, const std::vector<RunResult>& results, int jobs, double wall_time_s) {
  json records = json::array();
  for (const auto& r : results) records.push_back(run_record(r, spec.is_grid));
  Execution execution;
  execution.jobs = jobs;
  execution.wall_time_s = wall_time_s;
  return campaign_from_records(campaign_header(spec, json::object()), std::move(records), "complete", execution);
}

}  // namespace hitch::hil::campaign
