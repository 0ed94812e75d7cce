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

json fault_kinds_json(const std::vector<RunResult>& results) {
  std::map<std::string, std::vector<double>> latencies;
  std::map<std::string, int> injected;
  std::map<std::string, int> not_injected;
  std::map<std::string, int> missed;
  std::map<std::string, std::map<std::string, int>> responses;
  for (const auto& r : results) {
    const json* faults = r.summary ? json_at(*r.summary, {"faults"}) : nullptr;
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

json grid_json(const CampaignSpec& spec, const std::vector<RunResult>& results) {
  json combinations = json::array();
  const int count = spec.run_count() / spec.repeat;
  for (int c = 0; c < count; ++c) {
    json values = json::object();
    int runs = 0, completed = 0, unsafe = 0, detected = 0, faults = 0;
    double sum_mean_m[2] = {0.0, 0.0};
    int mean_samples = 0;
    std::optional<double> max_error_m;
    int severity = -1;
    std::string severe_mode = "none";
    std::vector<double> latencies;
    for (const auto& r : results) {
      if (r.run->combination != c) continue;
      if (values.empty()) {
        for (const auto& [key, value] : r.run->grid_point) values[key] = scalar_to_json(YAML::Load(value));
      }
      ++runs;
      if (run_unsafe(r)) ++unsafe;
      if (!r.summary) continue;
      ++completed;
      const json& s = *r.summary;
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
    combinations.push_back({{"values", values},
                            {"runs", runs},
                            {"completed", completed},
                            {"unsafe", unsafe},
                            {"tracking_mean_m", mean},
                            {"tracking_max_m", max_error_m ? json(*max_error_m) : json(nullptr)},
                            {"most_severe_mode", severe_mode},
                            {"faults", faults},
                            {"detected", detected},
                            {"detection_latency_s", latency_json(latencies)}});
  }
  json axes = json::array();
  for (const auto& axis : spec.axes) axes.push_back(axis.key);
  json fixed = json::object();
  for (const auto& [key, value] : spec.grid_fixed) fixed[key] = scalar_to_json(YAML::Load(value));
  return {{"fault", fixed}, {"axes", axes}, {"repeat", spec.repeat}, {"combinations", combinations}};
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

json campaign_json(const CampaignSpec& spec, const std::vector<RunResult>& results, int jobs, double wall_time_s) {
  int completed = 0, unsafe = 0;
  std::map<std::string, int> reasons;
  json runs = json::array();
  for (const auto& r : results) {
    if (r.summary) ++completed;
    if (run_unsafe(r)) ++unsafe;
    if (!r.summary) ++reasons["incomplete"];
    const json* unsafe_reasons = r.summary ? json_at(*r.summary, {"safety", "reasons"}) : nullptr;
    if (r.summary && flag_at(*r.summary, {"safety", "unsafe"}) && unsafe_reasons != nullptr && unsafe_reasons->is_array()) {
      for (const auto& reason : *unsafe_reasons) {
        ++reasons[reason_category(reason.is_string() ? reason.get<std::string>() : reason.dump())];
      }
    }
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
    if (spec.is_grid) {
      run["combination"] = r.run->combination;
      json point = json::object();
      for (const auto& [key, value] : r.run->grid_point) point[key] = scalar_to_json(YAML::Load(value));
      run["grid_point"] = point;
    }
    runs.push_back(std::move(run));
  }
  json out = {{"schema", "hitch.hil.campaign/1"},
              {"name", spec.name},
              {"spec", spec.file},
              {"base", spec.base_file},
              {"seed", spec.seed},
              {"kind", spec.is_grid ? "grid" : "random"},
              {"jobs", jobs},
              {"wall_time_s", wall_time_s},
              {"aggregates",
               {{"runs", results.size()},
                {"completed", completed},
                {"incomplete", static_cast<int>(results.size()) - completed},
                {"unsafe", unsafe},
                {"unsafe_reasons", reasons},
                {"fault_kinds", fault_kinds_json(results)}}}};
  if (spec.is_grid) out["grid"] = grid_json(spec, results);
  out["runs"] = std::move(runs);
  return out;
}

}  // namespace hitch::hil::campaign
