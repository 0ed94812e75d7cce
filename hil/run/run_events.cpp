#include "hil/run/run_events.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "hil/run/fault_judge.hpp"
#include "contracts/supervisor/mode.hpp"

namespace hitch::hil {
namespace {

struct Line {
  double t_s;
  nlohmann::json json;
};

nlohmann::json supervisor_json(const supervisor::SupervisorEvent& e) {
  using supervisor::SupervisorEventKind;
  nlohmann::json j = {{"t_s", e.t_s}, {"source", "supervisor"}};
  if (e.kind == SupervisorEventKind::kModeChange) {
    j["event"] = e.from == e.to ? "mode_refused" : "mode";
    j["from"] = supervisor::to_string(e.from);
    j["mode"] = supervisor::to_string(e.to);
    j["reason"] = e.reason;
  } else if (e.kind == SupervisorEventKind::kComponentRestart || e.kind == SupervisorEventKind::kRequestRefused) {
    j["event"] = supervisor::to_string(e.kind);  // component_restart, request_refused
    j["reason"] = e.reason;
  } else {
    j["event"] = e.kind == SupervisorEventKind::kFaultRaised    ? "fault_raised"
                 : e.kind == SupervisorEventKind::kFaultCleared ? "fault_cleared"
                                                                : "fault_released";
    j["action"] = supervisor::to_string(e.action);
  }
  if (e.has_fault) j["fault"] = supervisor::to_string(e.fault);
  j["monitor"] = e.monitor;
  if (const auto kind = injected_kind_of(e)) {
    j["injected_kind"] = to_string(*kind);
  }
  if (*e.subject) j["subject"] = e.subject;
  if (std::isfinite(e.value)) j["value"] = e.value;
  if (std::isfinite(e.threshold)) j["threshold"] = e.threshold;
  return j;
}

}  // namespace

bool write_events_jsonl(const std::string& path, const std::vector<supervisor::SupervisorEvent>& events,
                        const FaultInjector& injector, const std::vector<FaultOutcome>& outcomes,
                        const std::vector<EstimatorEvent>& estimator_events) {
  std::vector<Line> lines;
  lines.reserve(events.size() + injector.events().size() + outcomes.size() + estimator_events.size());
  for (const auto& e : estimator_events) {
    lines.push_back({e.t_s,
                     {{"t_s", e.t_s},
                      {"source", "estimator"},
                      {"event", "prior_reset"},
                      {"reason", "arrival cost not usable (covariance not finite or not positive definite, or the QP failed)"},
                      {"prior_resets", e.prior_resets}}});
  }
  for (const auto& e : events) lines.push_back({e.t_s, supervisor_json(e)});
  for (const auto& e : injector.events()) {
    const FaultSpec& f = injector.faults()[e.fault_index];
    lines.push_back({e.t_s,
                     {{"t_s", e.t_s},
                      {"source", "hil"},
                      {"event", e.edge == InjectionEdge::kStart ? "fault_start" : "fault_end"},
                      {"index", e.fault_index},
                      {"kind", to_string(f.kind)},
                      {"fault", to_yaml_flow(f)}}});
  }
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const FaultOutcome& o = outcomes[i];
    if (std::isnan(o.detected_at_s)) continue;
    lines.push_back({o.detected_at_s,
                     {{"t_s", o.detected_at_s},
                      {"source", "hil"},
                      {"event", "detection"},
                      {"index", i},
                      {"kind", to_string(o.fault->kind)},
                      {"detected_by", o.detected_by},
                      {"response", o.response},
                      {"latency_s", o.detected_at_s - o.at_s}}});
  }
  std::stable_sort(lines.begin(), lines.end(), [](const Line& a, const Line& b) { return a.t_s < b.t_s; });
  std::ofstream out(path);
  for (const auto& line : lines) out << line.json.dump() << '\n';
  return static_cast<bool>(out);
}

}  // namespace hitch::hil
