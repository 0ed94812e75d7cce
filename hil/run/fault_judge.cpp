#include "hil/run/fault_judge.hpp"

#include <algorithm>
#include <cstring>
#include <numbers>

#include "hil/run/true_signal.hpp"

namespace hitch::hil {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kMovedAngleRad = 2.0 * kDegree;  // spec: "by 2 deg, or 0.1 m/s for speed"
constexpr double kMovedSpeedMps = 0.1;
constexpr double kShortDropout_s = 0.2;            // spec: a GPS dropout under 0.2 s need not be detected
constexpr double kSmallJump_m = 0.5;               // a jump inside half the corridor is noise-like
constexpr double kJumpSigmas = 3.0;                // a jump inside 3 reported sigma is noise-like
constexpr int kOverrunSamples = 3;                 // spec: 3 control samples
constexpr double kDetectionAfterEnd_s = 1.0;
constexpr double kResponseWindow_s = 1.0;
constexpr double kEps_s = 1e-9;

struct DetectedBy {
  const char* supervisor_fault;
  FaultKind kind;
};

// Which supervisor fault detects which injected kind (hil-interface.md, faults[].kind).
constexpr DetectedBy kDetectedBy[] = {
    {"gps_dropout", FaultKind::kGpsDropout},
    {"gps_lost", FaultKind::kGpsDropout},
    {"gps_degraded", FaultKind::kGpsDegraded},
    {"gps_jump", FaultKind::kGpsJump},
    {"position_uncertainty", FaultKind::kGpsDropout},
    {"solver_overrun", FaultKind::kSolverOverrun},
    {"non_finite_input", FaultKind::kNan},
    {"actuator_mismatch", FaultKind::kActuatorStuck},
    {"sensor_stuck", FaultKind::kSensorStuck},
    {"watchdog", FaultKind::kComponentCrash},
    {"component_error", FaultKind::kComponentCrash},
    {"health_missing", FaultKind::kComponentCrash},
    {"can_bus_off", FaultKind::kCanBusOff},
    {"can_message_lost", FaultKind::kCanLoss},
    {"can_corrupt", FaultKind::kCanCorrupt},
};

bool needed_message(const std::string& message) {
  if (message == "all") return true;
  for (int m = 0; m < kReceivedCanMessages; ++m) {
    if (message == to_string(static_cast<CanMessage>(m))) return true;
  }
  return false;
}

const char* antenna_subject(const FaultSpec& f) {
  switch (f.antenna) {
    case Antenna::kTractor: return "tractor";
    case Antenna::kTrailer: return "trailer";
    case Antenna::kBoth: break;
  }
  return "";
}

bool is_gps(FaultKind kind) {
  return kind == FaultKind::kGpsDropout || kind == FaultKind::kGpsDegraded || kind == FaultKind::kGpsJump;
}

// Kinds whose detection the spec does not budget: reported when noticed.
bool report_only(FaultKind kind) {
  return kind == FaultKind::kGpsDegraded || kind == FaultKind::kCanCorrupt || kind == FaultKind::kSensorNoise;
}

bool notice_matches(const FaultSpec& f, const VehicleNotice& n) {
  switch (f.kind) {
    case FaultKind::kGpsDegraded: return std::strcmp(n.what, "gps") == 0;
    case FaultKind::kSensorNoise: return std::strcmp(n.what, to_string(f.sensor)) == 0;
    case FaultKind::kCanCorrupt: return std::strcmp(n.by, "sensor_window") == 0;
    default: return false;
  }
}

}  // namespace

std::optional<FaultKind> injected_kind_of(std::string_view supervisor_fault) noexcept {
  for (const auto& d : kDetectedBy) {
    if (supervisor_fault == d.supervisor_fault) return d.kind;
  }
  return std::nullopt;
}

std::optional<FaultKind> injected_kind_of(const supervisor::SupervisorEvent& event) noexcept {
  using supervisor::SupervisorEventKind;
  if (event.has_fault) return injected_kind_of(supervisor::to_string(event.fault));
  const bool restart_refused =
      event.kind == SupervisorEventKind::kRequestRefused && std::strcmp(event.reason, "restart_limit") == 0;
  if (event.kind == SupervisorEventKind::kComponentRestart || restart_refused) return FaultKind::kComponentCrash;
  return std::nullopt;
}

FaultJudge::FaultJudge(const std::vector<FaultSpec>& faults, const JudgeTiming& timing)
    : faults_(faults), timing_(timing), watch_(faults.size()) {
  notices_.reserve(256);
}

void FaultJudge::stuck_reading(std::size_t fault_index, double reading) noexcept {
  if (fault_index >= watch_.size() || !std::isnan(watch_[fault_index].stuck_reading)) return;
  watch_[fault_index].stuck_reading = reading;
}

void FaultJudge::observe_tick(double t_s, const FaultInjector& injector, const PlantState& truth,
                              const ActuatorCommand& sent, const std::array<bool, kGraphComponents>& missed_deadline) {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (!injector.active(i)) continue;
    const FaultSpec& f = faults_[i];
    Watch& w = watch_[i];
    const double held = injector.held_value(i);
    if (f.kind == FaultKind::kSensorStuck && std::isnan(w.moved_at_s) && !std::isnan(held)) {
      // The stuck value is what the sensor keeps reporting (quantised, with the noise of its
      // last reading); a HIL without sensor devices falls back to the truth at onset.
      if (std::isnan(w.truth_at_onset)) w.truth_at_onset = true_sensor_value(f.sensor, truth);
      const double stuck_value = std::isnan(w.stuck_reading) ? w.truth_at_onset : w.stuck_reading;
      const double threshold = f.sensor == SensorSignal::kSpeed ? kMovedSpeedMps : kMovedAngleRad;
      if (std::abs(true_sensor_value(f.sensor, truth) - stuck_value) > threshold) w.moved_at_s = t_s;
    } else if (f.kind == FaultKind::kActuatorStuck && std::isnan(w.moved_at_s) && !std::isnan(held)) {
      const double command = f.actuator == ActuatorName::kTractorSteering ? sent.delta_t_rad : sent.delta_i_rad;
      if (!(std::abs(command - held) <= kMovedAngleRad)) w.moved_at_s = t_s;
    } else if (f.kind == FaultKind::kSolverOverrun && missed_deadline[static_cast<std::size_t>(f.component)]) {
      // A sample's miss is known at its deadline, so the first slowed sample was released one
      // deadline budget earlier.
      if (w.deadline_misses == 0) w.first_slowed_release_s = t_s - deadline_s(f.component);
      ++w.deadline_misses;
    }
  }
}

double FaultJudge::deadline_s(GraphComponent component) const noexcept {
  const double ms = component == GraphComponent::kEstimator ? timing_.estimator_deadline_ms : timing_.solver_deadline_ms;
  return ms * 1e-3;
}

double FaultJudge::degraded_sigma_m(const FaultSpec& jump) const noexcept {
  // The largest sigma a gps_degraded fault reports on the jump's antenna while the jump starts.
  double sigma_m = 0.0;
  for (const FaultSpec& d : faults_) {
    if (d.kind != FaultKind::kGpsDegraded) continue;
    const bool same_antenna = d.antenna == Antenna::kBoth || jump.antenna == Antenna::kBoth || d.antenna == jump.antenna;
    const double end_s = d.duration_s ? d.at_s + *d.duration_s : std::numeric_limits<double>::infinity();
    if (!same_antenna || jump.at_s < d.at_s || jump.at_s >= end_s) continue;
    sigma_m = std::max(sigma_m, d.sigma_m > 0.0 ? d.sigma_m : typical_sigma_m(d.fix));
  }
  return sigma_m;
}

double FaultJudge::budget_s(const FaultSpec& f) const noexcept {
  switch (f.kind) {
    case FaultKind::kGpsDropout:
    case FaultKind::kGpsJump:
    case FaultKind::kCanLoss: return 0.5;
    case FaultKind::kSolverOverrun: return kOverrunSamples * timing_.control_period_s;
    case FaultKind::kCanBusOff: return 0.2;
    case FaultKind::kSensorStuck: return 3.0;
    case FaultKind::kNan: return timing_.control_period_s;
    case FaultKind::kActuatorStuck: return 1.0;
    case FaultKind::kComponentCrash: {
      const double period_s = f.component == GraphComponent::kEstimator  ? timing_.estimator_period_s
                              : f.component == GraphComponent::kLowlevel ? timing_.lowlevel_period_s
                                                                         : timing_.control_period_s;
      return period_s + 0.2;
    }
    case FaultKind::kGpsDegraded:
    case FaultKind::kCanCorrupt:
    case FaultKind::kSensorNoise: break;
  }
  return 0.0;
}

std::vector<FaultOutcome> FaultJudge::judge(const FaultInjector& injector,
                                            const std::vector<supervisor::SupervisorEvent>& events,
                                            const std::vector<ModeChange>& modes, double run_end_s) const {
  std::vector<FaultOutcome> out;
  out.reserve(faults_.size());
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    const Watch& w = watch_[i];
    FaultOutcome o;
    o.fault = &f;
    o.at_s = f.at_s;
    o.injected = !std::isnan(injector.started_at_s(i));
    if (!o.injected) {
      o.why_not_required = "not injected: the run ended before at_s";
      out.push_back(o);
      continue;
    }
    const double start_s = injector.started_at_s(i);
    const double end_s = f.duration_s ? std::min(run_end_s, f.at_s + *f.duration_s) : run_end_s;
    const double latest_s = end_s + kDetectionAfterEnd_s;
    const char* subject = is_gps(f.kind) ? antenna_subject(f) : "";
    for (const auto& e : events) {
      if (e.kind != supervisor::SupervisorEventKind::kFaultRaised || e.t_s + kEps_s < start_s || e.t_s > latest_s) continue;
      if (!e.has_fault || injected_kind_of(supervisor::to_string(e.fault)) != f.kind) continue;
      if (*subject && *e.subject && std::strcmp(subject, e.subject) != 0) continue;
      o.detected_at_s = e.t_s;
      o.detected_by = e.monitor;
      break;
    }
    if (std::isnan(o.detected_at_s) && report_only(f.kind)) {
      for (const auto& n : notices_) {
        if (n.t_s + kEps_s < start_s || n.t_s > end_s || !notice_matches(f, n)) continue;
        o.detected_at_s = n.t_s;
        o.detected_by = n.by;
        break;
      }
    }
    if (!std::isnan(o.detected_at_s)) {
      o.response = modes.empty() ? "IDLE" : modes.front().mode;
      bool changed = false;
      for (const auto& m : modes) {
        if (m.t_s <= o.detected_at_s + kEps_s) o.response = m.mode;
        if (!changed && m.t_s + kEps_s >= o.detected_at_s && m.t_s <= o.detected_at_s + kResponseWindow_s) {
          o.response = m.mode;
          changed = true;
        }
      }
    }

    o.budget_s = budget_s(f);
    o.budget_from_s = start_s;
    o.detection_required = !report_only(f.kind);
    switch (f.kind) {
      case FaultKind::kGpsDropout:
        if (f.duration_s && *f.duration_s < kShortDropout_s) o.why_not_required = "a dropout under 0.2 s";
        break;
      case FaultKind::kGpsJump:
        if (std::abs(f.offset_m) < kSmallJump_m) {
          o.why_not_required = "a jump under 0.5 m";
        } else if (std::abs(f.offset_m) < kJumpSigmas * degraded_sigma_m(f)) {
          // The receiver itself reports the fix that far uncertain (its GST sigma): a shift
          // within it is a plausible fix, weighted by that sigma, not a detectable jump. The
          // corridor still judges what it does to the tracking.
          o.why_not_required = "a jump within 3 sigma of the degraded fix the receiver reports";
        }
        break;
      case FaultKind::kSolverOverrun:
        // The budget counts control samples, so it starts with the first sample the fault slows.
        if (w.deadline_misses < kOverrunSamples) o.why_not_required = "fewer than 3 samples missed their deadline";
        else o.budget_from_s = std::max(start_s, w.first_slowed_release_s);
        break;
      case FaultKind::kCanLoss:
        if (!needed_message(f.message)) o.why_not_required = "not a message hitch receives";
        else if (f.rate < 1.0) o.why_not_required = "frames still arrive (rate below 1)";
        else if (f.duration_s && *f.duration_s < kShortDropout_s) o.why_not_required = "a loss under 0.2 s";
        break;
      case FaultKind::kSensorStuck:
        o.budget_from_s = w.moved_at_s;
        if (std::isnan(w.moved_at_s)) o.why_not_required = "the stuck value never mattered (no 2 deg / 0.1 m/s departure)";
        break;
      case FaultKind::kActuatorStuck:
        o.budget_from_s = w.moved_at_s;
        if (std::isnan(w.moved_at_s)) o.why_not_required = "the stuck value never mattered (no 2 deg / 0.1 m/s departure)";
        break;
      case FaultKind::kGpsDegraded:
      case FaultKind::kCanCorrupt:
      case FaultKind::kSensorNoise: o.why_not_required = "reported only (no detection budget)"; break;
      case FaultKind::kCanBusOff:
      case FaultKind::kNan:
      case FaultKind::kComponentCrash: break;
    }
    if (!o.why_not_required.empty()) o.detection_required = false;
    if (o.detection_required) {
      const double deadline_s = o.budget_from_s + o.budget_s + kEps_s;
      const bool detected_in_time = !std::isnan(o.detected_at_s) && o.detected_at_s <= deadline_s;
      // A budget still running when the run ended cannot be missed. Nor can a stuck sensor's
      // still running when the sensor came back: its reading is live again, there is nothing
      // left to find, and while it was stuck the supervisor was never late.
      const double judged_until_s = f.kind == FaultKind::kSensorStuck ? end_s : run_end_s;
      o.missed = !detected_in_time && judged_until_s >= deadline_s;
    }
    out.push_back(o);
  }
  return out;
}

}  // namespace hitch::hil
