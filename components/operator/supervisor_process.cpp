#include "components/operator/supervisor_process.hpp"

#include <time.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>

#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "components/can_bus/dbc_parser.hpp"
#include "components/operator/controller_watch.hpp"
#include "components/operator/standby_stop.hpp"
#include "framework/can/socketcan_transport.hpp"
#include "framework/can/userspace_can_bus.hpp"

namespace hitch::operator_io {

namespace {

std::int64_t monotonic_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1000000000 + now.tv_nsec;
}

std::int64_t unix_ns() {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1000000000 + now.tv_nsec;
}

// One JSON object per line, to stderr and the log file, flushed at once: the supervisor's
// log is evidence after an incident.
class ProcessLog {
 public:
  explicit ProcessLog(const std::string& path) {
    if (!path.empty()) file_.open(path, std::ios::app);
  }
  bool ok() const { return !file_.fail(); }
  void write(nlohmann::json entry) {
    entry["t_mono_ns"] = monotonic_ns();
    const std::string line = entry.dump();
    std::fprintf(stderr, "%s\n", line.c_str());
    if (file_.is_open()) file_ << line << '\n' << std::flush;
  }

 private:
  std::ofstream file_;
};

const char* kind_name(hitch_msg_OperatorCommandKind kind) {
  switch (kind) {
    case hitch_msg_COMMAND_ENGAGE: return "engage";
    case hitch_msg_COMMAND_RESUME: return "resume";
    case hitch_msg_COMMAND_ACKNOWLEDGE: return "ack";
    case hitch_msg_COMMAND_STOP: return "stop";
    case hitch_msg_COMMAND_REQUEST_MODE: return "mode";
  }
  return "unknown";
}

struct Endpoints {
  dds_entity_t operator_reader = 0;
  dds_entity_t status_writer = 0;
  dds_entity_t event_writer = 0;
};

const dds::PortBinding* need(const dds::PortBinding* binding, const char* port, std::string& error) {
  if (binding == nullptr) error = std::string("supervisor: the dds section binds no port ") + port;
  return binding;
}

}  // namespace

std::optional<SupervisorProcessConfig> load_supervisor_config(const std::string& path, std::string& error) {
  auto settings = dds::load_dds_settings(path, error);
  if (!settings) return std::nullopt;
  try {
    const YAML::Node node = YAML::LoadFile(path)["supervisor"];
    if (!node || !node.IsMap()) {
      error = path + ": no 'supervisor' section";
      return std::nullopt;
    }
    SupervisorProcessConfig config;
    config.dds = *settings;
    const YAML::Node can = node["can"];
    if (!can || !can["transport"]) {
      error = path + ": supervisor.can.transport: required (userspace or socketcan)";
      return std::nullopt;
    }
    const std::string transport = can["transport"].as<std::string>();
    if (transport == "userspace" && can["socket"]) {
      config.can.kind = CanAccess::Kind::userspace;
      config.can.socket_path = can["socket"].as<std::string>();
      if (can["node"]) config.can.node_name = can["node"].as<std::string>();
    } else if (transport == "socketcan" && can["interface"]) {
      config.can.kind = CanAccess::Kind::socketcan;
      config.can.interface_name = can["interface"].as<std::string>();
    } else {
      error = path + ": supervisor.can: userspace needs socket, socketcan needs interface";
      return std::nullopt;
    }
    if (!node["dbc"]) {
      error = path + ": supervisor.dbc: required";
      return std::nullopt;
    }
    config.dbc_path = node["dbc"].as<std::string>();
    if (node["key_file"]) config.key_path = node["key_file"].as<std::string>();
    if (node["log"]) config.log_path = node["log"].as<std::string>();
    if (node["nominal_mode"]) config.nominal_mode = node["nominal_mode"].as<std::string>();
    if (node["loop_period_s"]) config.loop_period_s = node["loop_period_s"].as<double>();
    if (node["status_period_s"]) config.status_period_s = node["status_period_s"].as<double>();
    if (node["command_max_age_s"]) config.command_policy.max_age_s = node["command_max_age_s"].as<double>();
    if (!is_requestable_mode(config.nominal_mode.c_str())) {
      error = path + ": supervisor.nominal_mode: '" + config.nominal_mode + "' is not a supervisor mode";
      return std::nullopt;
    }
    if (!(config.loop_period_s >= 0.001 && config.loop_period_s <= 0.1)) {
      error = path + ": supervisor.loop_period_s: must be in [0.001, 0.1]";
      return std::nullopt;
    }
    if (!(config.status_period_s >= config.loop_period_s && config.status_period_s <= 10)) {
      error = path + ": supervisor.status_period_s: must be in [loop_period_s, 10]";
      return std::nullopt;
    }
    return config;
  } catch (const YAML::Exception& failure) {
    error = path + ": " + failure.what();
    return std::nullopt;
  }
}

int run_supervisor_process(const SupervisorProcessConfig& config, const std::atomic<bool>& stop, double run_for_s) {
  std::string error;
  ProcessLog log(config.log_path);
  auto fail = [&](const std::string& what) {
    log.write({{"event", "setup_failed"}, {"error", what}});
    return 2;
  };
  if (!log.ok()) return fail("cannot open log " + config.log_path);

  can_bus::CanDatabase database;
  if (!can_bus::load_dbc_file(config.dbc_path, database, error)) return fail(error);
  StandbyStop standby;
  if (!standby.init(database, error)) return fail(error);

  std::unique_ptr<can::CanTransport> can_bus;
  if (config.can.kind == CanAccess::Kind::userspace) {
    auto opened = can::UserspaceCanClient::connect(config.can.socket_path, config.can.node_name);
    if (!opened.client) return fail(opened.error);
    can_bus = std::move(opened.client);
  } else {
    auto opened = can::SocketCanTransport::open(can::SocketCanConfig{config.can.interface_name, {}, true});
    if (!opened.transport) return fail(opened.error);
    can_bus = std::move(opened.transport);
  }

  std::optional<CommandVerifier> verifier;
  if (!config.key_path.empty()) {
    CommandKey key;
    if (!load_key_file(config.key_path, key, error)) return fail(error);
    verifier.emplace(std::move(key), config.command_policy);
  }

  auto opened = dds::Participant::open(config.dds.domain_id, config.dds.partition);
  if (!opened.participant) return fail(opened.error);
  dds::Participant& participant = *opened.participant;
  const dds::DdsSettings& dds = config.dds;
  const auto* controller_port = need(dds.find_subscribe("supervisor.controller_command"), "supervisor.controller_command", error);
  const auto* operator_port = need(dds.find_subscribe("supervisor.operator_command"), "supervisor.operator_command", error);
  const auto* status_port = need(dds.find_publish("supervisor.status"), "supervisor.status", error);
  const auto* event_port = need(dds.find_publish("supervisor.events"), "supervisor.events", error);
  if (!controller_port || !operator_port || !status_port || !event_port) return fail(error);

  ControllerWatch watch;
  if (!watch.open(participant, controller_port->topic, dds.profile(*controller_port), error)) return fail(error);
  Endpoints endpoints;
  const dds_entity_t operator_topic =
      participant.topic(dds::TopicType<hitch_msg_OperatorCommand>::descriptor(), operator_port->topic, error);
  const dds_entity_t status_topic =
      participant.topic(dds::TopicType<hitch_msg_SupervisorStatus>::descriptor(), status_port->topic, error);
  const dds_entity_t event_topic = participant.topic(dds::TopicType<hitch_msg_Event>::descriptor(), event_port->topic, error);
  if (operator_topic < 0 || status_topic < 0 || event_topic < 0) return fail(error);
  endpoints.operator_reader = participant.reader(operator_topic, dds.profile(*operator_port), error);
  endpoints.status_writer = participant.writer(status_topic, dds.profile(*status_port), error);
  endpoints.event_writer = participant.writer(event_topic, dds.profile(*event_port), error);
  if (endpoints.operator_reader < 0 || endpoints.status_writer < 0 || endpoints.event_writer < 0) return fail(error);

  auto publish_event = [&](hitch_msg_EventSeverity severity, std::uint32_t code, const std::string& text) {
    hitch_msg_Event event{};
    event.stamp_ns = monotonic_ns();
    dds::copy_bounded(event.source, "supervisor");
    event.severity = severity;
    event.code = code;
    dds::copy_bounded(event.text, text.c_str());
    dds_write(endpoints.event_writer, &event);
  };

  bool engaged = false;
  bool standby_active = false;
  bool loss_latched = false;     // the controller was lost: resume needs an acknowledgement first
  bool operator_stopped = false;
  std::string loss_reason;
  std::string requested_mode = config.nominal_mode;
  StopCommand hold;
  ControllerState previous = ControllerState::kNotSeen;
  bool status_dirty = true;
  std::int64_t next_status_ns = 0;

  log.write({{"event", "started"}, {"domain_id", dds.domain_id}, {"partition", dds.partition},
             {"commands", verifier ? "authenticated" : "refused (no key_file)"}});
  const std::int64_t period_ns = static_cast<std::int64_t>(config.loop_period_s * 1e9);
  const std::int64_t start_ns = monotonic_ns();
  const std::int64_t end_ns = run_for_s > 0 ? start_ns + static_cast<std::int64_t>(run_for_s * 1e9) : INT64_MAX;
  std::int64_t wake_ns = start_ns;
  while (!stop.load(std::memory_order_relaxed) && wake_ns < end_ns) {
    const std::int64_t now = monotonic_ns();
    const ControllerState state = watch.poll(now);
    if (state != previous) {
      log.write({{"event", "controller_state"}, {"state", to_string(state)}, {"alive_writers", watch.alive_writers()}});
      status_dirty = true;
    }
    const bool lost = state == ControllerState::kLivelinessLost || state == ControllerState::kDeadlineMissed;
    if (lost && !loss_latched) {
      loss_latched = true;
      loss_reason = to_string(state);
      const double since_ms = watch.has_command() ? static_cast<double>(now - watch.last_command_ns()) * 1e-6 : -1;
      if (!standby_active) {
        hold = StopCommand{watch.last_command().tractor_steer_rad, watch.last_command().trailer_steer_rad};
      }
      standby_active = true;
      log.write({{"event", "controller_lost"}, {"reason", loss_reason}, {"since_last_command_ms", since_ms},
                 {"action", "standby stop: speed valve closed, steering held"},
                 {"hold_tractor_steer_rad", hold.tractor_steer_rad}, {"hold_trailer_steer_rad", hold.trailer_steer_rad}});
      publish_event(hitch_msg_EVENT_CRITICAL, 1, "controller lost (" + loss_reason + "): standby stop");
      status_dirty = true;
    }
    previous = state;

    for (;;) {
      hitch_msg_OperatorCommand command{};
      void* samples[1] = {&command};
      dds_sample_info_t info{};
      if (dds_take(endpoints.operator_reader, samples, &info, 1, 1) != 1) break;
      if (!info.valid_data) continue;
      const CommandVerdict verdict = verifier ? verifier->verify(command, unix_ns()) : CommandVerdict::kBadTag;
      command.operator_id[sizeof(command.operator_id) - 1] = '\0';
      command.mode[sizeof(command.mode) - 1] = '\0';
      std::string refusal;
      if (verdict != CommandVerdict::kAccepted) {
        refusal = verifier ? to_string(verdict) : "no key_file configured";
      } else {
        switch (command.kind) {
          case hitch_msg_COMMAND_ENGAGE:
            if (standby_active || state != ControllerState::kAlive) refusal = "controller not alive or vehicle stopped";
            else engaged = true;
            break;
          case hitch_msg_COMMAND_STOP:
            if (!standby_active) hold = StopCommand{watch.last_command().tractor_steer_rad, watch.last_command().trailer_steer_rad};
            standby_active = true;
            operator_stopped = true;
            break;
          case hitch_msg_COMMAND_ACKNOWLEDGE:
            if (state == ControllerState::kAlive) loss_latched = false;
            else refusal = "controller still lost";
            break;
          case hitch_msg_COMMAND_RESUME:
            if (loss_latched) refusal = "controller loss not acknowledged";
            else if (state != ControllerState::kAlive) refusal = "controller not alive";
            else standby_active = operator_stopped = false;
            break;
          case hitch_msg_COMMAND_REQUEST_MODE:
            requested_mode = command.mode;
            break;
        }
      }
      const bool accepted = refusal.empty();
      log.write({{"event", accepted ? "command_accepted" : "command_refused"}, {"command", kind_name(command.kind)},
                 {"mode", command.mode}, {"operator", command.operator_id}, {"sequence", command.sequence_number},
                 {"reason", accepted ? "" : refusal}});
      publish_event(accepted ? hitch_msg_EVENT_INFO : hitch_msg_EVENT_WARNING, accepted ? 10 : 11,
                    fmt::format("command {} #{} from {} {}{}", kind_name(command.kind), command.sequence_number, command.operator_id,
                                accepted ? "accepted" : "refused: ", refusal));
      status_dirty = true;
    }

    if (standby_active) standby.step(now, hold, *can_bus);
    can::CanReceived received;
    for (;;) {  // the supervisor only sends, but its receive queue must not fill
      const can::CanIoStatus got = can_bus->receive(received);
      if (got == can::CanIoStatus::kWouldBlock || got == can::CanIoStatus::kClosed || got == can::CanIoStatus::kIoError) break;
    }

    if (status_dirty || now >= next_status_ns) {
      hitch_msg_SupervisorStatus status{};
      status.stamp_ns = now;
      const char* mode = standby_active ? "STOPPED" : engaged ? requested_mode.c_str() : "IDLE";
      dds::copy_bounded(status.mode, mode);
      status.engaged = engaged;
      status.standby_stop_active = standby_active;
      if (loss_latched) {
        dds::copy_bounded(status.active_faults[status.active_fault_count], "controller_lost");
        dds::copy_bounded(status.reasons[status.active_fault_count], loss_reason.c_str());
        ++status.active_fault_count;
      }
      if (operator_stopped) {
        dds::copy_bounded(status.active_faults[status.active_fault_count], "operator_stop");
        dds::copy_bounded(status.reasons[status.active_fault_count], "stop commanded by the operator");
        ++status.active_fault_count;
      }
      dds_write(endpoints.status_writer, &status);
      status_dirty = false;
      next_status_ns = now + static_cast<std::int64_t>(config.status_period_s * 1e9);
    }

    wake_ns += period_ns;
    if (wake_ns < monotonic_ns()) wake_ns = monotonic_ns();  // overran: do not try to catch up
    const timespec wake{static_cast<time_t>(wake_ns / 1000000000), static_cast<long>(wake_ns % 1000000000)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr);
  }
  log.write({{"event", "stopped"}, {"stop_frames", standby.sent().frames}, {"stop_frames_refused", standby.sent().refused}});
  return 0;
}

}  // namespace hitch::operator_io
