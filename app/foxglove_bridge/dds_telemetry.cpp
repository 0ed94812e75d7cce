#include "app/foxglove_bridge/dds_telemetry.hpp"

#include <algorithm>
#include <chrono>

#include <nlohmann/json.hpp>

#include "components/gps/enu.hpp"
#include "components/model/tractor_trailer_model.hpp"
#include "framework/dds/topics.hpp"

namespace hitch::foxglove_bridge {
namespace {

using nlohmann::json;

// Indices into foxglove::vehicle_channels().
enum Channel : std::size_t {
  kVehicleState = 0,
  kControlCommand = 1,
  kSupervisorStatus = 2,
  kPlanTractor = 3,
  kPlanTrailer = 4,
  kHealth = 5,
  kEvents = 6,
  kTf = 7,
  kScene = 8,
  kGpsTractor = 9,
  kGpsTrailer = 10,
  kLog = 11,
};

std::uint64_t wall_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

template <std::size_t N>
std::string text(const char (&bounded)[N]) {
  std::size_t length = 0;
  while (length < N && bounded[length] != '\0') ++length;
  return std::string(bounded, length);
}

template <typename T>
dds_entity_t open_reader(dds::Participant& participant, const dds::DdsSettings& settings, const char* port,
                         std::string& error) {
  const dds::PortBinding* binding = settings.find_subscribe(port);
  if (binding == nullptr) return 0;
  const dds_entity_t topic = participant.topic(dds::TopicType<T>::descriptor(), binding->topic, error);
  return topic < 0 ? topic : participant.reader(topic, settings.profile(*binding), error);
}

template <typename T, typename F>
std::size_t take_all(dds_entity_t reader, F&& use) {
  std::size_t taken = 0;
  if (reader <= 0) return taken;
  for (;;) {
    T sample{};
    void* samples[1] = {&sample};
    dds_sample_info_t info{};
    if (dds_take(reader, samples, &info, 1, 1) != 1) return taken;
    if (!info.valid_data) continue;
    use(sample);
    ++taken;
  }
}

json gps_json(const hitch_msg_GpsStatus& g) {
  return {{"fix_quality", g.fix_quality}, {"satellites", g.satellites}, {"fix_age_s", g.fix_age_s}};
}

json state_json(const hitch_msg_VehicleState& s) {
  json std_dev = json::array();
  for (double d : s.std_dev) std_dev.push_back(d);
  return {{"stamp_ns", s.stamp_ns},
          {"sample", s.sample},
          {"tractor_x_m", s.tractor_x_m},
          {"tractor_y_m", s.tractor_y_m},
          {"tractor_yaw_rad", s.tractor_yaw_rad},
          {"trailer_x_m", s.trailer_x_m},
          {"trailer_y_m", s.trailer_y_m},
          {"trailer_yaw_rad", s.trailer_yaw_rad},
          {"hitch_angle_rad", s.hitch_angle_rad},
          {"speed_mps", s.speed_mps},
          {"slip_mu", s.slip_mu},
          {"slip_kappa", s.slip_kappa},
          {"slip_eta", s.slip_eta},
          {"std_dev", std_dev},
          {"estimator_status", s.estimator_status},
          {"tractor_gps", gps_json(s.tractor_gps)},
          {"trailer_gps", gps_json(s.trailer_gps)}};
}

json command_json(const hitch_msg_ControlCommand& c) {
  return {{"stamp_ns", c.stamp_ns},
          {"sample", c.sample},
          {"tractor_steer_rad", c.tractor_steer_rad},
          {"trailer_steer_rad", c.trailer_steer_rad},
          {"speed_mps", c.speed_mps},
          {"tractor_tracking_error_m", c.tractor_tracking_error_m},
          {"trailer_tracking_error_m", c.trailer_tracking_error_m},
          {"tractor_solve_us", c.tractor_solve_us},
          {"trailer_solve_us", c.trailer_solve_us},
          {"tractor_solver_status", c.tractor_solver_status},
          {"trailer_solver_status", c.trailer_solver_status}};
}

json status_json(const hitch_msg_SupervisorStatus& s) {
  json faults = json::array();
  json reasons = json::array();
  for (std::uint16_t i = 0; i < s.active_fault_count && i < hitch_msg_kMaxActiveFaults; ++i) {
    faults.push_back(text(s.active_faults[i]));
    reasons.push_back(text(s.reasons[i]));
  }
  return {{"source", s.source == hitch_msg_SUPERVISOR_STANDBY ? "SUPERVISOR_STANDBY" : "SUPERVISOR_GRAPH"},
          {"stamp_ns", s.stamp_ns},
          {"mode", text(s.mode)},
          {"active_faults", faults},
          {"reasons", reasons},
          {"engaged", s.engaged},
          {"standby_stop_active", s.standby_stop_active}};
}

json plan_json(const hitch_msg_Plan& p) {
  json steer = json::array();
  for (std::uint16_t i = 0; i < p.steps && i < hitch_msg_kPlanMaxSteps; ++i) steer.push_back(p.steer_rad[i]);
  return {{"source", p.source == hitch_msg_PLAN_TRAILER ? "PLAN_TRAILER" : "PLAN_TRACTOR"},
          {"sample", p.sample},
          {"stamp_ns", p.stamp_ns},
          {"step_s", p.step_s},
          {"steer_rad", steer},
          {"solver_status", p.solver_status}};
}

json health_json(const hitch_msg_HealthReport& h) {
  return {{"component", text(h.component)},
          {"stamp_ns", h.stamp_ns},
          {"period_ns", h.period_ns},
          {"exec_last_ns", h.exec_last_ns},
          {"exec_mean_ns", h.exec_mean_ns},
          {"exec_max_ns", h.exec_max_ns},
          {"overruns", h.overruns},
          {"cycle_slips", h.cycle_slips},
          {"watchdog_expiries", h.watchdog_expiries},
          {"persistent_overrun", h.persistent_overrun},
          {"heartbeat", h.heartbeat},
          {"lifecycle_state", h.lifecycle_state}};
}

const char* severity_name(hitch_msg_EventSeverity s) {
  switch (s) {
    case hitch_msg_EVENT_INFO: return "EVENT_INFO";
    case hitch_msg_EVENT_WARNING: return "EVENT_WARNING";
    case hitch_msg_EVENT_ERROR: return "EVENT_ERROR";
    case hitch_msg_EVENT_CRITICAL: return "EVENT_CRITICAL";
  }
  return "EVENT_INFO";
}

foxglove::LogLevel log_level(hitch_msg_EventSeverity s) {
  switch (s) {
    case hitch_msg_EVENT_INFO: return foxglove::LogLevel::kInfo;
    case hitch_msg_EVENT_WARNING: return foxglove::LogLevel::kWarning;
    case hitch_msg_EVENT_ERROR: return foxglove::LogLevel::kError;
    case hitch_msg_EVENT_CRITICAL: return foxglove::LogLevel::kFatal;
  }
  return foxglove::LogLevel::kInfo;
}

}  // namespace

std::vector<foxglove::Point2> DdsTelemetry::predict(const hitch_msg_VehicleState& s, bool trailer) const {
  std::vector<foxglove::Point2> points;
  const PlanSteps& tractor_plan = tractor_steps_;
  const PlanSteps& trailer_plan = trailer_steps_;
  const std::size_t steps = std::min(tractor_plan.steer_rad.size(), trailer_plan.steer_rad.size());
  const double step_s = tractor_plan.step_s;
  if (steps == 0 || !(step_s > 0.0) || !(step_s < 10.0)) return points;
  const model::TractorTrailerModel vehicle;
  model::TractorTrailerModel::State x;
  x << s.tractor_x_m, s.tractor_y_m, s.tractor_yaw_rad, s.trailer_x_m, s.trailer_y_m, s.trailer_yaw_rad;
  model::TractorTrailerModel::Parameters p;
  p << s.speed_mps, s.hitch_angle_rad, s.slip_mu, s.slip_kappa, s.slip_eta;
  constexpr int kSubsteps = 10;  // explicit Euler inside each plan step: a drawing, not a solve
  const double h = step_s / kSubsteps;
  points.push_back({x(trailer ? 3 : 0), x(trailer ? 4 : 1)});
  for (std::size_t k = 0; k < steps; ++k) {
    model::TractorTrailerModel::Input u;
    u << tractor_plan.steer_rad[k], trailer_plan.steer_rad[k];
    for (int i = 0; i < kSubsteps; ++i) x += h * vehicle.flow(x, u, p);
    if (!x.allFinite()) break;
    points.push_back({x(trailer ? 3 : 0), x(trailer ? 4 : 1)});
  }
  return points;
}

bool DdsTelemetry::open(const dds::DdsSettings& settings, const SceneSettings& scene, std::string& error) {
  scene_ = scene;
  auto opened = dds::Participant::open(settings, "bridge");
  if (!opened.participant) {
    error = opened.error;
    return false;
  }
  participant_ = std::move(opened.participant);
  state_ = open_reader<hitch_msg_VehicleState>(*participant_, settings, "monitor.state", error);
  command_ = open_reader<hitch_msg_ControlCommand>(*participant_, settings, "monitor.command", error);
  status_ = open_reader<hitch_msg_SupervisorStatus>(*participant_, settings, "monitor.status", error);
  standby_status_ = open_reader<hitch_msg_SupervisorStatus>(*participant_, settings, "monitor.standby_status", error);
  health_ = open_reader<hitch_msg_HealthReport>(*participant_, settings, "monitor.health", error);
  events_ = open_reader<hitch_msg_Event>(*participant_, settings, "monitor.events", error);
  tractor_plan_ = open_reader<hitch_msg_Plan>(*participant_, settings, "trailer.tractor_plan", error);
  trailer_plan_ = open_reader<hitch_msg_Plan>(*participant_, settings, "tractor.trailer_plan", error);
  const dds_entity_t readers[] = {state_, command_, status_, standby_status_, health_, events_, tractor_plan_, trailer_plan_};
  bool any = false;
  for (const dds_entity_t reader : readers) {
    if (reader < 0) return false;
    any = any || reader > 0;
  }
  if (!any) {
    error = "foxglove: the dds section subscribes none of monitor.state, monitor.command, monitor.status, "
            "monitor.standby_status, monitor.health, monitor.events, trailer.tractor_plan, tractor.trailer_plan";
    return false;
  }
  return true;
}

std::size_t DdsTelemetry::poll(const ChannelSink& sink) {
  std::size_t taken = 0;
  const gps::LocalEnuFrame frame(gps::Geodetic{scene_.datum_lat_deg, scene_.datum_lon_deg, scene_.datum_height_m});
  // Plans first, so the scene of a state drawn below has the newest ones.
  for (const auto& [reader, channel] : {std::pair{tractor_plan_, kPlanTractor}, std::pair{trailer_plan_, kPlanTrailer}}) {
    taken += take_all<hitch_msg_Plan>(reader, [&](const hitch_msg_Plan& p) {
      sink(channel, wall_ns(), plan_json(p).dump(), false);
      PlanSteps& steps = p.source == hitch_msg_PLAN_TRAILER ? trailer_steps_ : tractor_steps_;
      steps.steer_rad.assign(p.steer_rad, p.steer_rad + std::min<std::size_t>(p.steps, hitch_msg_kPlanMaxSteps));
      steps.step_s = p.step_s;
    });
  }
  taken += take_all<hitch_msg_VehicleState>(state_, [&](const hitch_msg_VehicleState& s) {
    const std::uint64_t ns = wall_ns();
    sink(kVehicleState, ns, state_json(s).dump(), false);
    const foxglove::Pose2 tractor{s.tractor_x_m, s.tractor_y_m, s.tractor_yaw_rad};
    const foxglove::Pose2 trailer{s.trailer_x_m, s.trailer_y_m, s.trailer_yaw_rad};
    sink(kTf, ns, foxglove::frame_transforms(ns, tractor, trailer).dump(), false);
    sink(kScene, ns,
         foxglove::scene_bodies(ns, tractor, scene_.tractor_box, trailer, scene_.trailer_box, predict(s, false),
                                predict(s, true))
             .dump(),
         false);
    const std::pair<const foxglove::Pose2*, const hitch_msg_GpsStatus*> antennas[] = {{&tractor, &s.tractor_gps},
                                                                                       {&trailer, &s.trailer_gps}};
    for (std::size_t a = 0; a < 2; ++a) {
      const gps::Geodetic g = frame.to_geodetic({antennas[a].first->x_m, antennas[a].first->y_m, scene_.antenna_height_m});
      sink(a == 0 ? kGpsTractor : kGpsTrailer, ns,
           foxglove::location_fix(ns, a == 0 ? "tractor" : "trailer", g.lat_deg, g.lon_deg, g.height_m).dump(), false);
    }
  });
  taken += take_all<hitch_msg_ControlCommand>(command_, [&](const hitch_msg_ControlCommand& c) {
    sink(kControlCommand, wall_ns(), command_json(c).dump(), false);
  });
  // Both supervisors' statuses on the one channel, told apart by their source field.
  for (const dds_entity_t reader : {status_, standby_status_}) {
    taken += take_all<hitch_msg_SupervisorStatus>(reader, [&](const hitch_msg_SupervisorStatus& s) {
      sink(kSupervisorStatus, wall_ns(), status_json(s).dump(), true);
    });
  }
  taken += take_all<hitch_msg_HealthReport>(health_, [&](const hitch_msg_HealthReport& h) {
    sink(kHealth, wall_ns(), health_json(h).dump(), false);
  });
  taken += take_all<hitch_msg_Event>(events_, [&](const hitch_msg_Event& e) {
    const std::uint64_t ns = wall_ns();
    const std::string source = text(e.source);
    const std::string message = text(e.text);
    sink(kEvents, ns,
         json({{"stamp_ns", e.stamp_ns}, {"source", source}, {"severity", severity_name(e.severity)}, {"code", e.code},
               {"text", message}})
             .dump(),
         false);
    sink(kLog, ns, foxglove::log(ns, log_level(e.severity), message, source).dump(), false);
  });
  return taken;
}

}  // namespace hitch::foxglove_bridge
