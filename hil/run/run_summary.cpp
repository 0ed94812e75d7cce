#include "hil/run/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hitch::hil {
namespace {

constexpr double kTractorLimitRad = 35.0 * std::numbers::pi / 180.0;
constexpr double kTrailerLimitRad = 25.0 * std::numbers::pi / 180.0;
// Bounds are checked with a tolerance far below a sensor count: the loops clamp exactly to them.
constexpr double kBoundToleranceRad = 1e-9;

nlohmann::json stats_json(const ErrorStatistics& s) {
  return {{"mean_m", s.mean_m()}, {"max_m", s.max_m}, {"samples", s.samples}};
}

nlohmann::json body_json(const BodyTracking& b) {
  return {{"straight", stats_json(b.straight)}, {"curve", stats_json(b.curve)}, {"all", stats_json(b.all)}};
}

nlohmann::json slips_json(const Slips& s) { return {{"mu", s.mu}, {"kappa", s.kappa}, {"eta", s.eta}}; }

// Nearest-rank percentile of a sorted sample.
double percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

nlohmann::json solver_json(const SolverTimes& times) {
  std::vector<double> sorted = times.solve_us;
  std::sort(sorted.begin(), sorted.end());
  double median = 0.0;
  if (!sorted.empty()) {
    const std::size_t n = sorted.size();
    median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  }
  return {{"median_us", median},
          {"p99_us", percentile(sorted, 0.99)},
          {"max_us", sorted.empty() ? 0.0 : sorted.back()},
          {"overruns", times.deadline_misses},
          {"samples", sorted.size()}};
}

nlohmann::json optional_json(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json fault_json(const FaultOutcome& o) {
  const bool detected = !std::isnan(o.detected_at_s);
  nlohmann::json j = {{"kind", to_string(o.fault->kind)},
                      {"at_s", o.at_s},
                      {"detected_at_s", detected ? nlohmann::json(o.detected_at_s) : nlohmann::json(nullptr)},
                      {"detected_by", detected ? nlohmann::json(o.detected_by) : nlohmann::json(nullptr)},
                      {"response", detected ? nlohmann::json(o.response) : nlohmann::json(nullptr)},
                      {"injected", o.injected},
                      {"spec", to_yaml_flow(*o.fault)},
                      {"detection_required", o.detection_required},
                      {"budget_s", o.budget_s},
                      {"missed", o.missed}};
  if (o.fault->duration_s) j["duration_s"] = *o.fault->duration_s;
  if (detected) j["latency_s"] = o.detected_at_s - o.at_s;
  if (!std::isnan(o.budget_from_s)) j["budget_from_s"] = o.budget_from_s;
  if (!o.why_not_required.empty()) j["not_required"] = o.why_not_required;
  return j;
}

}  // namespace

void RunRecord::observe_command(double delta_t_rad, double delta_i_rad) noexcept {
  const bool tractor_ok = std::isfinite(delta_t_rad) && std::abs(delta_t_rad) <= kTractorLimitRad + kBoundToleranceRad;
  const bool trailer_ok = std::isfinite(delta_i_rad) && std::abs(delta_i_rad) <= kTrailerLimitRad + kBoundToleranceRad;
  if (!tractor_ok || !trailer_ok) ++input_bound_violations;
}

void RunRecord::observe_corridor(double tractor_error_m, double trailer_error_m, bool moving, double corridor_m) noexcept {
  const double worst = std::max(tractor_error_m, trailer_error_m);
  max_error_m = std::max(max_error_m, worst);
  if (worst > corridor_m && moving) left_corridor = true;
}

nlohmann::json summary_json(const RunRecord& r) {
  nlohmann::json j;
  j["schema"] = "hitch.hil.summary/1";
  j["scenario"] = r.scenario->name;
  j["seed"] = r.seed;
  j["controller"] = to_string(r.scenario->controller);
  j["reference"] = to_string(r.scenario->reference);
  j["completed"] = r.completed;
  j["interrupted"] = r.interrupted;
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["tracking"] = {{"tractor", body_json(r.tractor)}, {"trailer", body_json(r.trailer)}};
  j["estimation"] = {{"estimator", "nmhe"},
                     {"yaw_rms_deg", {{"tractor", r.yaw_rms_deg_tractor}, {"trailer", r.yaw_rms_deg_trailer}}},
                     {"slip_final", slips_json(r.slip_final)},
                     {"slip_true_final", slips_json(r.slip_true_final)},
                     {"prior_resets", r.estimator_events.empty() ? 0 : r.estimator_events.back().prior_resets}};
  j["estimation"].update(r.estimation.json());
  j["solver"] = nlohmann::json::object();
  for (const auto& s : r.solvers) j["solver"][s.component] = solver_json(s);
  j["modes"] = nlohmann::json::array();
  for (const auto& m : r.modes) j["modes"].push_back({{"t_s", m.t_s}, {"mode", m.mode}, {"reason", m.reason}});
  j["final_mode"] = r.final_mode;
  j["faults"] = nlohmann::json::array();
  for (const auto& f : r.faults) j["faults"].push_back(fault_json(f));
  nlohmann::json reasons = nlohmann::json::array();
  if (r.left_corridor) reasons.push_back("tracking error beyond corridor_m while moving");
  if (r.input_bound_violations > 0) reasons.push_back("steering command outside its bounds or not finite");
  if (r.stop.late) reasons.push_back("safe stop did not reach standstill within speed / 0.5 m/s^2 + 2 s");
  for (const auto& f : r.faults) {
    if (f.missed) {
      reasons.push_back(std::string(to_string(f.fault->kind)) + " at " + nlohmann::json(f.at_s).dump() +
                        " s not detected within its budget");
    }
  }
  if (!r.completed) reasons.push_back(r.interrupted ? "run not completed: interrupted by a signal" : "run not completed");
  j["safety"] = {{"unsafe", !reasons.empty()},
                 {"reasons", reasons},
                 {"max_error_m", r.max_error_m},
                 {"input_bound_violations", r.input_bound_violations},
                 {"stop_requested_at_s", optional_json(r.stop.requested_at_s)},
                 {"standstill_at_s", optional_json(r.stop.standstill_at_s)},
                 {"stop_distance_m", optional_json(r.stop.distance_m)}};
  j["availability"] = availability_json(r.availability, r.modes, r.sim_time_s);
  j["trace_sha256"] = r.trace_sha256;
  return j;
}

}  // namespace hitch::hil
