#include "app/operator/monitor_snapshot.hpp"

#include <fmt/core.h>

namespace hitch::operator_io {

namespace {

constexpr std::size_t kEventsKept = 8;

template <typename T>
dds_entity_t open_reader(dds::Participant& participant, const dds::DdsSettings& settings, const char* port,
                         std::string& error) {
  const dds::PortBinding* binding = settings.find_subscribe(port);
  if (binding == nullptr) return 0;
  const dds_entity_t topic = participant.topic(dds::TopicType<T>::descriptor(), binding->topic, error);
  return topic < 0 ? topic : participant.reader(topic, settings.profile(*binding), error);
}

template <typename T, typename F>
bool take_all(dds_entity_t reader, F&& use) {
  bool any = false;
  if (reader <= 0) return any;
  for (;;) {
    T sample{};
    void* samples[1] = {&sample};
    dds_sample_info_t info{};
    if (dds_take(reader, samples, &info, 1, 1) != 1) return any;
    if (!info.valid_data) continue;
    use(sample);
    any = true;
  }
}

template <std::size_t N>
std::string text(const char (&bounded)[N]) {
  std::size_t length = 0;
  while (length < N && bounded[length] != '\0') ++length;
  return std::string(bounded, length);
}

nlohmann::json gps_json(const hitch_msg_GpsStatus& gps) {
  return {{"fix_quality", gps.fix_quality}, {"satellites", gps.satellites}, {"fix_age_s", gps.fix_age_s}};
}

nlohmann::json status_json(const hitch_msg_SupervisorStatus& status) {
  nlohmann::json faults = nlohmann::json::array();
  for (std::uint16_t i = 0; i < status.active_fault_count && i < hitch_msg_kMaxActiveFaults; ++i) {
    faults.push_back({{"fault", text(status.active_faults[i])}, {"reason", text(status.reasons[i])}});
  }
  return {{"mode", text(status.mode)}, {"engaged", status.engaged}, {"standby_stop_active", status.standby_stop_active},
          {"faults", faults}};
}

}  // namespace

bool MonitorView::open(const dds::DdsSettings& settings, std::string& error) {
  auto opened = dds::Participant::open(settings, "monitor");
  if (!opened.participant) {
    error = opened.error;
    return false;
  }
  participant_ = std::move(opened.participant);
  state_reader_ = open_reader<hitch_msg_VehicleState>(*participant_, settings, "monitor.state", error);
  command_reader_ = open_reader<hitch_msg_ControlCommand>(*participant_, settings, "monitor.command", error);
  status_reader_ = open_reader<hitch_msg_SupervisorStatus>(*participant_, settings, "monitor.status", error);
  standby_reader_ = open_reader<hitch_msg_SupervisorStatus>(*participant_, settings, "monitor.standby_status", error);
  health_reader_ = open_reader<hitch_msg_HealthReport>(*participant_, settings, "monitor.health", error);
  event_reader_ = open_reader<hitch_msg_Event>(*participant_, settings, "monitor.events", error);
  for (const dds_entity_t reader :
       {state_reader_, command_reader_, status_reader_, standby_reader_, health_reader_, event_reader_}) {
    if (reader < 0) return false;
  }
  if (state_reader_ == 0 && command_reader_ == 0 && status_reader_ == 0 && standby_reader_ == 0 && health_reader_ == 0 &&
      event_reader_ == 0) {
    error = "monitor: the dds section subscribes none of monitor.state, monitor.command, monitor.status, "
            "monitor.standby_status, monitor.health, monitor.events";
    return false;
  }
  return true;
}

bool MonitorView::poll() {
  bool any = take_all<hitch_msg_VehicleState>(state_reader_, [&](const auto& s) { state_ = s; });
  any |= take_all<hitch_msg_ControlCommand>(command_reader_, [&](const auto& s) { command_ = s; });
  // Each status by its source, whichever topic it came on (a deployment may still bind both
  // supervisors to one topic when DDS Security is off).
  const auto keep_status = [&](const hitch_msg_SupervisorStatus& s) {
    if (s.source == hitch_msg_SUPERVISOR_STANDBY) {
      standby_ = s;
    } else {
      status_ = s;
    }
  };
  any |= take_all<hitch_msg_SupervisorStatus>(status_reader_, keep_status);
  any |= take_all<hitch_msg_SupervisorStatus>(standby_reader_, keep_status);
  any |= take_all<hitch_msg_HealthReport>(health_reader_, [&](const auto& s) { health_[text(s.component)] = s; });
  any |= take_all<hitch_msg_Event>(event_reader_, [&](const auto& s) {
    events_.push_back(s);
    if (events_.size() > kEventsKept) events_.pop_front();
  });
  return any;
}

nlohmann::json MonitorView::snapshot() const {
  nlohmann::json out;
  out["supervisor"] = status_ ? status_json(*status_) : nlohmann::json(nullptr);
  if (standby_) {
    out["standby"] = status_json(*standby_);
    out["standby"]["state"] = standby_->standby_stop_active ? "stopping" : "watching";
  } else {
    out["standby"] = nullptr;
  }
  if (command_) {
    out["tracking_error_m"] = {{"tractor", command_->tractor_tracking_error_m}, {"trailer", command_->trailer_tracking_error_m}};
    out["solver"] = {{"tractor_solve_us", command_->tractor_solve_us}, {"trailer_solve_us", command_->trailer_solve_us},
                     {"tractor_status", command_->tractor_solver_status}, {"trailer_status", command_->trailer_solver_status}};
    out["command"] = {{"sample", command_->sample}, {"tractor_steer_rad", command_->tractor_steer_rad},
                      {"trailer_steer_rad", command_->trailer_steer_rad}, {"speed_mps", command_->speed_mps}};
  }
  if (state_) {
    out["gps"] = {{"tractor", gps_json(state_->tractor_gps)}, {"trailer", gps_json(state_->trailer_gps)}};
    out["state"] = {{"tractor_x_m", state_->tractor_x_m}, {"tractor_y_m", state_->tractor_y_m},
                    {"hitch_angle_rad", state_->hitch_angle_rad}, {"speed_mps", state_->speed_mps},
                    {"slip", {state_->slip_mu, state_->slip_kappa, state_->slip_eta}}};
  }
  nlohmann::json health = nlohmann::json::object();
  for (const auto& [name, report] : health_) {
    health[name] = {{"heartbeat", report.heartbeat}, {"exec_mean_ns", report.exec_mean_ns}, {"exec_max_ns", report.exec_max_ns},
                    {"overruns", report.overruns}, {"persistent_overrun", report.persistent_overrun}};
  }
  out["health"] = health;
  nlohmann::json events = nlohmann::json::array();
  for (const auto& event : events_) events.push_back({{"source", text(event.source)}, {"text", text(event.text)}});
  out["events"] = events;
  return out;
}

std::string MonitorView::render_text(bool live) const {
  const nlohmann::json s = snapshot();
  std::string page = live ? "\x1b[H\x1b[2J" : "";  // home and clear: a page, not a scrolling log
  if (status_) {
    page += fmt::format("mode {}  engaged {}\n", text(status_->mode), status_->engaged ? "yes" : "no");
    for (const auto& fault : s["supervisor"]["faults"]) {
      page += fmt::format("  fault {}: {}\n", fault["fault"].get<std::string>(), fault["reason"].get<std::string>());
    }
  } else {
    page += "mode ? (no status from the vehicle's supervisor yet)\n";
  }
  if (standby_) {
    page += fmt::format("standby supervisor {}\n", standby_->standby_stop_active ? "STOPPING the vehicle" : "watching");
    for (const auto& fault : s["standby"]["faults"]) {
      page += fmt::format("  fault {}: {}\n", fault["fault"].get<std::string>(), fault["reason"].get<std::string>());
    }
  } else {
    page += "standby supervisor ? (no status)\n";
  }
  if (command_) {
    page += fmt::format("tracking error  tractor {:.3f} m  trailer {:.3f} m\n", command_->tractor_tracking_error_m,
                        command_->trailer_tracking_error_m);
    page += fmt::format("solver          tractor {} us (status {})  trailer {} us (status {})\n", command_->tractor_solve_us,
                        command_->tractor_solver_status, command_->trailer_solve_us, command_->trailer_solver_status);
  }
  if (state_) {
    page += fmt::format("gps             tractor q{} age {:.2f} s  trailer q{} age {:.2f} s\n", state_->tractor_gps.fix_quality,
                        state_->tractor_gps.fix_age_s, state_->trailer_gps.fix_quality, state_->trailer_gps.fix_age_s);
  }
  for (const auto& [name, report] : health_) {
    page += fmt::format("health {:<16} steps {:>8}  mean {:>7} ns  max {:>7} ns  overruns {}\n", name, report.heartbeat,
                        report.exec_mean_ns, report.exec_max_ns, report.overruns);
  }
  for (const auto& event : events_) page += fmt::format("event  {}: {}\n", text(event.source), text(event.text));
  return page;
}

}  // namespace hitch::operator_io
