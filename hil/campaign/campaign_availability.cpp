#include "hil/campaign/campaign_availability.hpp"

#include <fmt/core.h>

#include <map>
#include <set>

#include "hil/campaign/json_access.hpp"
#include "hil/campaign/ride_through_class.hpp"

namespace hitch::hil::campaign {
namespace {

using nlohmann::json;

struct Tally {
  int runs = 0;
  int finished = 0;
  int stopped = 0;  // ended in a stop other than the path's end
  std::map<std::string, int> stop_reasons;
  int ride_through_runs = 0;
  int ride_through_finished = 0;

  json to_json() const {
    return {{"runs", runs},
            {"finished", finished},
            {"stopped", stopped},
            {"stop_reasons", stop_reasons},
            {"ride_through_runs", ride_through_runs},
            {"ride_through_finished", ride_through_finished}};
  }
};

// How a run ended: finished, or stopped for `reason` ("incomplete" when hitch hil run failed,
// "not_stopped" when it ran out of time while tracking).
struct Ending {
  bool finished = false;
  bool stopped = false;
  std::string reason;
};

Ending ending_of(const json* summary) {
  Ending e;
  if (summary == nullptr) {
    e.reason = "incomplete";
    return e;
  }
  e.finished = flag_at(*summary, {"availability", "finished_path"});
  if (e.finished) return e;
  const json* reason = json_at(*summary, {"availability", "stop_reason"});
  e.stopped = reason != nullptr && reason->is_string();
  e.reason = e.stopped ? reason->get<std::string>() : "not_stopped";
  return e;
}

void count(Tally& t, const Ending& e, bool ride_through) {
  ++t.runs;
  if (e.finished) ++t.finished;
  if (!e.finished) {
    if (e.stopped) ++t.stopped;
    ++t.stop_reasons[e.reason];
  }
  if (ride_through) {
    ++t.ride_through_runs;
    if (e.finished) ++t.ride_through_finished;
  }
}

std::string percent(int part, int whole) { return whole > 0 ? fmt::format("{:.1f} %", 100.0 * part / whole) : "-"; }

std::string reasons_cell(const json& reasons) {
  std::string out;
  for (const auto& [reason, n] : reasons.items()) out += fmt::format("{}{} {}", out.empty() ? "" : ", ", reason, n.get<int>());
  return out.empty() ? "-" : out;
}

}  // namespace

json availability_json(const json& records) {
  Tally overall;
  std::map<std::string, Tally> kinds;
  json defects = json::array();
  for (const auto& r : records) {
    static const json kNoScenario = json::object();
    const json* scenario_at = json_at(r, {"scenario"});
    const json& scenario = scenario_at != nullptr ? *scenario_at : kNoScenario;
    const bool ride_through = all_ride_through(scenario);
    const json* summary = json_at(r, {"summary"});
    const Ending e = ending_of(summary != nullptr && summary->is_object() ? summary : nullptr);
    count(overall, e, ride_through);
    std::set<std::string> seen;
    json fault_specs = json::array();
    if (const json* faults = json_at(scenario, {"faults"}); faults != nullptr && faults->is_array()) {
      for (const auto& f : *faults) {
        const std::string kind = string_at(f, {"kind"}, "unknown");
        fault_specs.push_back(f.dump());
        if (seen.insert(kind).second) count(kinds[kind], e, ride_through);
      }
    }
    if (ride_through && !e.finished) {
      const std::string dir = string_at(r, {"dir"}, "runs/?");
      const json* seed = json_at(r, {"seed"});
      defects.push_back({{"index", r.contains("index") ? r["index"] : json(nullptr)},
                         {"dir", dir},
                         {"seed", seed != nullptr ? *seed : json(nullptr)},
                         {"stop_reason", e.reason},
                         {"faults", fault_specs},
                         {"reproduce", fmt::format("hitch hil run --scenario {}/scenario.yaml --out OUT", dir)}});
    }
  }
  json per_kind = json::object();
  for (const auto& [kind, t] : kinds) per_kind[kind] = t.to_json();
  json out = overall.to_json();
  out["fault_kinds"] = per_kind;
  out["ride_through_defects"] = defects;
  return out;
}

void availability_markdown(const json& a, std::string& md) {
  md += "## Availability\n\n";
  md += "Finished: the run ended STOPPED at the path's end. Ride-through: every fault of the run is in the "
        "availability contract's ride-through column (docs/hil-interface.md); such a run must finish.\n\n";
  md += "| fault kind | runs | finished | stopped | stop reasons | ride-through runs | finished | share |\n";
  md += "| --- | ---: | ---: | ---: | --- | ---: | ---: | ---: |\n";
  const auto row = [&md](const std::string& name, const json& t) {
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", name, t["runs"].get<int>(), t["finished"].get<int>(),
                      t["stopped"].get<int>(), reasons_cell(t["stop_reasons"]), t["ride_through_runs"].get<int>(),
                      t["ride_through_finished"].get<int>(),
                      percent(t["ride_through_finished"].get<int>(), t["ride_through_runs"].get<int>()));
  };
  row("**all runs**", a);
  for (const auto& [kind, t] : a["fault_kinds"].items()) row(kind, t);
  md += "\nA run with faults of several kinds counts once under each.\n\n";
  const json& defects = a["ride_through_defects"];
  if (defects.empty()) {
    md += "Every ride-through run finished the path.\n\n";
    return;
  }
  md += fmt::format("### Ride-through runs that did not finish ({})\n\n", defects.size());
  md += "| run | seed | stop reason | faults | reproduce with |\n| ---: | ---: | --- | --- | --- |\n";
  for (const auto& d : defects) {
    std::string faults;
    for (const auto& f : d["faults"]) faults += (faults.empty() ? "" : "<br>") + f.get<std::string>();
    md += fmt::format("| {} | {} | {} | `{}` | `{}` |\n", d["index"].dump(), d["seed"].dump(),
                      d["stop_reason"].get<std::string>(), faults, d["reproduce"].get<std::string>());
  }
  md += "\n";
}

}  // namespace hitch::hil::campaign
