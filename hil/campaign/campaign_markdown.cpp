// campaign.md from campaign.json (campaign_report.hpp): the same figures, as tables.
#include <fmt/core.h>

#include <filesystem>
#include <string>

#include "hil/campaign/campaign_availability.hpp"
#include "hil/campaign/campaign_report.hpp"
#include "hil/campaign/json_access.hpp"

namespace hitch::hil::campaign {
namespace {

using nlohmann::json;

std::string seconds(const json& value) { return value.is_number() ? fmt::format("{:.3f}", value.get<double>()) : "-"; }
std::string centimetres(const json& value) {
  return value.is_number() ? fmt::format("{:.1f}", 100.0 * value.get<double>()) : "-";
}
std::string text(const json& value) { return value.is_string() ? value.get<std::string>() : value.dump(); }

// "Ran 2 jobs at a time on vm, 98.7 s wall time." or, merged from shards, "Ran in 8 shards on
// a, b (16 jobs in all), the longest shard 120.3 s wall time."
std::string ran_line(const json& campaign) {
  std::string hosts;
  if (const json* names = json_at(campaign, {"execution", "hosts"}); names != nullptr && names->is_array()) {
    for (const auto& name : *names) {
      if (!hosts.empty()) hosts.append(", ");
      hosts.append(text(name));
    }
  }
  if (hosts.empty()) hosts = "an unnamed host";
  const json* shards = json_at(campaign, {"execution", "shards"});
  const std::size_t shard_count = shards != nullptr && shards->is_array() ? shards->size() : 0;
  const int jobs = static_cast<int>(number_at(campaign, {"jobs"}).value_or(1));
  const double wall_s = number_at(campaign, {"wall_time_s"}).value_or(0.0);
  if (shard_count > 1) {
    return fmt::format("Ran in {} shards on {} ({} jobs in all), the longest shard {:.1f} s wall time.\n\n", shard_count,
                       hosts, jobs, wall_s);
  }
  return fmt::format("Ran {} jobs at a time on {}, {:.1f} s wall time.\n\n", jobs, hosts, wall_s);
}

std::string led_to(const json& histogram) {
  std::string out;
  for (const auto& [mode, count] : histogram.items()) {
    out += fmt::format("{}{} {}", out.empty() ? "" : ", ", mode, count.get<int>());
  }
  return out.empty() ? "-" : out;
}

void fault_kind_table(const json& kinds, std::string& md) {
  md += "## Detection per fault kind (completed runs)\n\n";
  if (kinds.empty()) {
    md += "No fault was injected.\n\n";
    return;
  }
  md += "| fault kind | injected | not injected (run over) | detected | missed (budget) | latency p50 [s] | p99 [s] | "
        "max [s] | led to |\n";
  md += "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n";
  for (const auto& [kind, k] : kinds.items()) {
    const json& latency = k["detection_latency_s"];
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", kind, k["injected"].get<int>(),
                      k["not_injected"].get<int>(), k["detected"].get<int>(), k["missed"].get<int>(),
                      seconds(latency["p50"]), seconds(latency["p99"]), seconds(latency["max"]), led_to(k["led_to"]));
  }
  md += "\n`not injected`: the run had stopped before the fault's time. `missed`: the run's summary says detection "
        "was required and did not come within the fault's budget. `led to`: the fault's `response` mode.\n\n";
}

void grid_table(const json& grid, std::string& md) {
  const std::string fault = grid["fault"].empty() ? std::string("no fault") : grid["fault"].dump();
  md += fmt::format("## Grid: {} (each combination {} time(s))\n\n", fault, grid["repeat"].get<int>());
  std::string header = "|", rule = "|";
  for (const auto& axis : grid["axes"]) {
    header += fmt::format(" {} |", axis.get<std::string>());
    rule += " ---: |";
  }
  md += header + " runs | unsafe | mean error tractor / trailer [cm] | max error [cm] | most severe mode | detected | latency p50 [s] | max [s] |\n";
  md += rule + " ---: | ---: | ---: | ---: | --- | ---: | ---: | ---: |\n";
  for (const auto& c : grid["combinations"]) {
    std::string row = "|";
    for (const auto& axis : grid["axes"]) row += fmt::format(" {} |", text(c["values"][axis.get<std::string>()]));
    const json& mean = c["tracking_mean_m"];
    const std::string mean_cell =
        mean.is_object() ? centimetres(mean["tractor"]) + " / " + centimetres(mean["trailer"]) : std::string("-");
    md += row + fmt::format(" {} | {} | {} | {} | {} | {}/{} | {} | {} |\n", c["runs"].get<int>(), c["unsafe"].get<int>(),
                            mean_cell, centimetres(c["tracking_max_m"]), text(c["most_severe_mode"]),
                            c["detected"].get<int>(), c["faults"].get<int>(), seconds(c["detection_latency_s"]["p50"]),
                            seconds(c["detection_latency_s"]["max"]));
  }
  md += "\n";
}

// A grid without a fault compares scenarios and controllers: mean and max error per body on the
// straights and the curves, per combination (a base scenario shown by its file's stem).
void segment_tracking_table(const json& grid, std::string& md) {
  if (!grid["fault"].empty()) return;
  md += "## Tracking per combination: mean / max Euclidean error [cm]\n\n|";
  std::string rule = "|";
  for (const auto& axis : grid["axes"]) {
    md += fmt::format(" {} |", axis.get<std::string>());
    rule += " --- |";
  }
  md += " tractor straights | tractor curves | trailer straights | trailer curves |\n" + rule + " ---: | ---: | ---: | ---: |\n";
  for (const auto& c : grid["combinations"]) {
    std::string row = "|";
    for (const auto& axis : grid["axes"]) {
      const std::string key = axis.get<std::string>();
      std::string value = text(c["values"][key]);
      if (key == "base") value = std::filesystem::path(value).stem().string();
      row += fmt::format(" {} |", value);
    }
    if (!c.contains("tracking")) continue;
    for (const char* body : {"tractor", "trailer"}) {
      for (const char* part : {"straight", "curve"}) {
        const json& t = c["tracking"][body][part];
        row += fmt::format(" {} / {} |", centimetres(t["mean_m"]), centimetres(t["max_m"]));
      }
    }
    md += row + "\n";
  }
  md += "\n";
}

void run_lists(const json& runs, std::string& md) {
  std::string incomplete, unsafe;
  int unsafe_listed = 0;
  constexpr int kListed = 50;
  for (const auto& run : runs) {
    const std::string dir = run["dir"].get<std::string>();
    if (!run["completed"].get<bool>()) {
      incomplete += fmt::format("| {} | {} | {} | `{}/hitch.log` |\n", run["index"].get<int>(), run["seed"].get<std::uint64_t>(),
                                string_at(run, {"incomplete_reason"}, "-"), dir);
    } else if (run["unsafe"].get<bool>() && unsafe_listed++ < kListed) {
      std::string reasons;
      if (const json* listed = json_at(run, {"summary", "safety", "reasons"}); listed != nullptr && listed->is_array()) {
        for (const auto& r : *listed) reasons += (reasons.empty() ? "" : "; ") + text(r);
      }
      unsafe += fmt::format("| {} | {} | {} | `{}/scenario.yaml` |\n", run["index"].get<int>(), run["seed"].get<std::uint64_t>(),
                            reasons.empty() ? "-" : reasons, dir);
    }
  }
  if (!incomplete.empty()) {
    md += "## Incomplete runs\n\n| run | seed | why | log |\n| ---: | ---: | --- | --- |\n" + incomplete + "\n";
  }
  if (!unsafe.empty()) {
    md += fmt::format("## Unsafe runs (first {})\n\n| run | seed | reasons | reproduce with |\n| ---: | ---: | --- | --- |\n",
                      kListed) + unsafe + "\n";
  }
}

}  // namespace

std::string campaign_markdown(const json& campaign) {
  const json& a = campaign["aggregates"];
  std::string md = fmt::format("# Campaign {}\n\n", campaign["name"].get<std::string>());
  md += fmt::format("Spec `{}`, base scenario `{}`, campaign seed {}.\n"
                    "Run k is in `runs/kkkk/`; `hitch hil run --scenario runs/kkkk/scenario.yaml --out DIR` "
                    "reproduces it alone.\n\n",
                    campaign["spec"].get<std::string>(), campaign["base"].get<std::string>(),
                    campaign["seed"].get<std::uint64_t>());
  // Where and when it ran: the one line that differs between a local run and a merge of shards.
  md += ran_line(campaign);
  if (string_at(campaign, {"state"}, "complete") != "complete") {
    md += fmt::format("**{}: {} of {} runs finished.** `hitch campaign run --resume DIR` runs the others.\n\n",
                      string_at(campaign, {"state"}, ""), a["runs"].get<int>(),
                      static_cast<int>(number_at(campaign, {"runs_planned"}).value_or(0)));
  }
  md += "| runs | completed | incomplete | unsafe |\n| ---: | ---: | ---: | ---: |\n";
  md += fmt::format("| {} | {} | {} | {} |\n\n", a["runs"].get<int>(), a["completed"].get<int>(),
                    a["incomplete"].get<int>(), a["unsafe"].get<int>());
  if (!a["unsafe_reasons"].empty()) {
    md += "## Unsafe reasons\n\n| reason | runs |\n| --- | ---: |\n";
    for (const auto& [reason, count] : a["unsafe_reasons"].items()) md += fmt::format("| {} | {} |\n", reason, count.get<int>());
    md += "\n";
  }
  fault_kind_table(a["fault_kinds"], md);
  if (a.contains("availability")) availability_markdown(a["availability"], md);
  if (campaign.contains("grid")) {
    grid_table(campaign["grid"], md);
    segment_tracking_table(campaign["grid"], md);
  }
  run_lists(campaign["runs"], md);
  return md;
}

}  // namespace hitch::hil::campaign
