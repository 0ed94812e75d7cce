#include "hil/campaign/suite_comparison.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <system_error>
#include <tuple>

#include "hil/campaign/campaign.hpp"

namespace hitch::hil::campaign {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The paper's field figures (NOTES.md, "Results to beat"): mean Euclidean error on the straight
// lines, distributed against decentralized, and the gap they make.
constexpr double kPaperStraightCooperative[2] = {3.33, 3.22};     // tractor, trailer [cm]
constexpr double kPaperStraightDecentralized[2] = {7.95, 5.42};
constexpr double kPaperCurveCooperative[2] = {36.20, 28.65};
constexpr double kReproducedGain = 0.30;  // the bar for "cooperation pays"
constexpr double kSameGain = 0.05;

std::string spec_text(const SuiteOptions& o) {
  std::string bases;
  for (const auto& s : o.scenarios) {
    bases += (bases.empty() ? "" : ", ") + json(fs::absolute(fs::path(o.suite_dir) / (s + ".yaml")).string()).dump();
  }
  std::string plants;
  for (const auto& p : o.plants) plants += (plants.empty() ? "" : ", ") + p;
  // common_seeds: both sets of a scenario see the same RTK noise, as in hil/campaigns/suite.yaml.
  return fmt::format(
      "# Written by hitch demo: a subset of hil/campaigns/suite.yaml.\n"
      "name: demo-suite\nseed: 1\nkeep_logs: none\ngrid:\n  common_seeds: true\n  axes:\n"
      "    base: [{}]\n    scenario.plant.model: [{}]\n    scenario.controller: [cooperative, decentralized]\n",
      bases, plants);
}

BodyFigures body_figures(const json& tracking) {
  BodyFigures b;
  b.straight_mean_m = tracking["straight"]["mean_m"].get<double>();
  b.straight_max_m = tracking["straight"]["max_m"].get<double>();
  b.curve_mean_m = tracking["curve"]["mean_m"].get<double>();
  b.curve_max_m = tracking["curve"]["max_m"].get<double>();
  return b;
}

// The first safe stop for another reason than the path's end, from a run's summary modes.
std::string early_stop(const json& summary) {
  if (!summary.is_object() || !summary.contains("modes")) return {};
  for (const auto& m : summary["modes"]) {
    if (m.value("mode", "") == "SAFE_STOP" && m.value("reason", "") != "path_complete") {
      return fmt::format("{} at {:.1f} s", m.value("reason", "?"), m.value("t_s", 0.0));
    }
  }
  return {};
}

std::string cm(double m) { return fmt::format("{:.1f}", 100.0 * m); }
std::string figures(const BodyFigures& b, bool curve) {
  return curve ? cm(b.curve_mean_m) + " / " + cm(b.curve_max_m) : cm(b.straight_mean_m) + " / " + cm(b.straight_max_m);
}

}  // namespace

std::vector<std::string> representative_suite_scenarios() {
  return {"paper-2", "headland-5", "s-bend", "soil-patch-curve", "cross-slope-10", "paper-3-loaded"};
}

std::vector<std::string> all_suite_scenarios() {
  return {"paper-0.5", "paper-1", "paper-2", "paper-3", "headland-5", "headland-8", "headland-12",
          "s-bend", "cross-slope-10", "soil-patch-curve", "paper-3-loaded"};
}

double cooperation_gain(double cooperative_m, double decentralized_m) noexcept {
  return decentralized_m > 0.0 ? (decentralized_m - cooperative_m) / decentralized_m : 0.0;
}

std::string cooperation_verdict(double straight_tractor, double straight_trailer, double curve_tractor,
                                double curve_trailer) {
  const double worst = std::min({straight_tractor, straight_trailer, curve_tractor, curve_trailer});
  const double best = std::max(std::min(straight_tractor, straight_trailer), std::min(curve_tractor, curve_trailer));
  if (worst < -kSameGain) return fmt::format("no: cooperative worse, by up to {:.0f} %", -100.0 * worst);
  if (best >= kReproducedGain) return fmt::format("yes: {:.0f} % better on both bodies, as in the paper", 100.0 * best);
  if (best > kSameGain) return fmt::format("partly: {:.0f} % better, short of the paper's 41-58 %", 100.0 * best);
  return "no: within 5 %, the two sets track alike";
}

SuiteComparison compare_on_suite(const SuiteOptions& options) {
  SuiteComparison out;
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) {
    out.exit_code = 1;
    out.errors.push_back(fmt::format("{}: cannot create: {}", options.out_dir, ec.message()));
    return out;
  }
  for (const auto& s : options.scenarios) {
    if (!fs::is_regular_file(fs::path(options.suite_dir) / (s + ".yaml"), ec)) {
      out.exit_code = 2;
      out.errors.push_back(fmt::format("{}/{}.yaml: no such scenario in the suite", options.suite_dir, s));
    }
  }
  if (out.exit_code != 0) return out;
  const std::string spec = (fs::path(options.out_dir) / "spec.yaml").string();
  std::ofstream(spec) << spec_text(options);
  CampaignOptions campaign;
  out.campaign_dir = (fs::path(options.out_dir) / "campaign").string();
  fs::remove_all(out.campaign_dir, ec);  // a fresh campaign each time, not a resume of an old one
  campaign.out_dir = out.campaign_dir;
  campaign.executable = options.executable;
  campaign.jobs = options.jobs;
  const auto outcome = run_campaign(spec, campaign, [](const Progress&) {});
  out.errors = outcome.errors;
  out.runs = outcome.runs;
  out.unsafe = outcome.unsafe;
  if (outcome.exit_code != 0 || outcome.json_path.empty()) {
    out.exit_code = outcome.exit_code == 2 ? 2 : 1;
    return out;
  }
  const json c = json::parse(std::ifstream(outcome.json_path), nullptr, false);
  if (c.is_discarded() || !c.contains("grid")) {
    out.exit_code = 1;
    out.errors.push_back(outcome.json_path + ": unreadable campaign");
    return out;
  }
  // Runs that stopped before the path's end, by their grid point.
  std::map<std::tuple<std::string, std::string, std::string>, std::string> stopped;
  for (const auto& run : c["runs"]) {
    const json& p = run["grid_point"];
    if (!p.is_object() || !run.contains("summary")) continue;
    const std::string why = early_stop(run["summary"]);
    if (!why.empty()) {
      stopped[{p.value("base", ""), p.value("scenario.plant.model", ""), p.value("scenario.controller", "")}] = why;
    }
  }
  for (const auto& combination : c["grid"]["combinations"]) {
    const json& v = combination["values"];
    if (!combination.contains("tracking")) {
      out.exit_code = 1;
      out.errors.push_back(fmt::format("{} {} {}: no completed run", v["base"].get<std::string>(),
                                       v["scenario.plant.model"].get<std::string>(),
                                       v["scenario.controller"].get<std::string>()));
      continue;
    }
    SuiteRow row;
    row.scenario = fs::path(v["base"].get<std::string>()).stem().string();
    row.plant = v["scenario.plant.model"].get<std::string>();
    row.controller = v["scenario.controller"].get<std::string>();
    row.tractor = body_figures(combination["tracking"]["tractor"]);
    row.trailer = body_figures(combination["tracking"]["trailer"]);
    if (const auto it = stopped.find({v["base"].get<std::string>(), row.plant, row.controller}); it != stopped.end()) {
      row.stopped_early = it->second;
    }
    out.rows.push_back(row);
  }
  if (outcome.completed != outcome.runs) out.exit_code = 1;
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::string suite_table(const SuiteComparison& s, const SuiteOptions& o) {
  std::string t = fmt::format(
      "\nThe scenario suite: {} of its {} scenarios on the {} plant, cooperative against decentralized, {} runs "
      "({} unsafe), {:.1f} s wall time\n(all of it: hitch campaign run --spec hil/campaigns/suite.yaml)\n\n",
      o.scenarios.size(), all_suite_scenarios().size(), fmt::format("{}", fmt::join(o.plants, " and ")), s.runs,
      s.unsafe, s.wall_time_s);
  t += "mean / max Euclidean error [cm]              tractor                    trailer          cooperative better by [%]\n";
  t += "  scenario          plant     set             straights       curves    straights       curves   straights     curves\n";
  t += fmt::format("  {:<17} {:<9} {:<13} {:>11}  {:>11}  {:>11}  {:>11}\n", "paper (field)", "-", "distributed",
                   fmt::format("{:.2f}", kPaperStraightCooperative[0]), fmt::format("{:.1f}", kPaperCurveCooperative[0]),
                   fmt::format("{:.2f}", kPaperStraightCooperative[1]), fmt::format("{:.1f}", kPaperCurveCooperative[1]));
  t += fmt::format("  {:<17} {:<9} {:<13} {:>11}  {:>11}  {:>11}  {:>11}   {:>4} {:>4}     -    -\n", "", "", "decentralized",
                   fmt::format("{:.2f}", kPaperStraightDecentralized[0]), "-",
                   fmt::format("{:.2f}", kPaperStraightDecentralized[1]), "-",
                   fmt::format("{:.0f}", 100.0 * cooperation_gain(kPaperStraightCooperative[0], kPaperStraightDecentralized[0])),
                   fmt::format("{:.0f}", 100.0 * cooperation_gain(kPaperStraightCooperative[1], kPaperStraightDecentralized[1])));
  // Pair each cooperative row with the decentralized row of the same scenario and plant.
  std::map<std::pair<std::string, std::string>, const SuiteRow*> decentralized;
  for (const auto& r : s.rows) {
    if (r.controller == "decentralized") decentralized[{r.scenario, r.plant}] = &r;
  }
  std::string verdicts;
  int reproduced = 0, pairs = 0;
  for (const auto& r : s.rows) {
    const bool cooperative = r.controller == "cooperative";
    std::string gains;
    if (cooperative) {
      const auto it = decentralized.find({r.scenario, r.plant});
      if (it != decentralized.end()) {
        const SuiteRow& d = *it->second;
        const double st = cooperation_gain(r.tractor.straight_mean_m, d.tractor.straight_mean_m);
        const double si = cooperation_gain(r.trailer.straight_mean_m, d.trailer.straight_mean_m);
        const double ct = cooperation_gain(r.tractor.curve_mean_m, d.tractor.curve_mean_m);
        const double ci = cooperation_gain(r.trailer.curve_mean_m, d.trailer.curve_mean_m);
        gains = fmt::format("{:>4.0f} {:>4.0f}  {:>4.0f} {:>4.0f}", 100 * st, 100 * si, 100 * ct, 100 * ci);
        const std::string verdict =
            !r.stopped_early.empty() ? "not compared: the cooperative run stopped early (" + r.stopped_early + ")"
            : !d.stopped_early.empty() ? "not compared: the decentralized run stopped early (" + d.stopped_early + ")"
                                       : cooperation_verdict(st, si, ct, ci);
        reproduced += verdict.rfind("yes", 0) == 0 ? 1 : 0;
        ++pairs;
        verdicts += fmt::format("  {:<17} {:<9} {}\n", r.scenario, r.plant, verdict);
      }
    }
    t += fmt::format("  {:<17} {:<9} {:<13} {:>11}  {:>11}  {:>11}  {:>11}   {}\n", cooperative ? r.scenario : "",
                     cooperative ? r.plant : "", r.controller, figures(r.tractor, false), figures(r.tractor, true),
                     figures(r.trailer, false), figures(r.trailer, true), gains);
  }
  t += fmt::format(
      "\nDoes hitch reproduce the paper's cooperation gap (cooperative {:.0f} % / {:.0f} % better than decentralized "
      "on straights, tractor / trailer)? Measured here, mean error, both bodies:\n",
      100.0 * cooperation_gain(kPaperStraightCooperative[0], kPaperStraightDecentralized[0]),
      100.0 * cooperation_gain(kPaperStraightCooperative[1], kPaperStraightDecentralized[1]));
  t += verdicts;
  t += fmt::format("Reproduced on {} of {} scenario(s). docs/demo.md says why the gap is small in this HIL.\n", reproduced,
                   pairs);
  return t;
}

}  // namespace hitch::hil::campaign
