#include "supervisor/standby/supervisor_process.hpp"

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <cstring>
#include <fstream>
#include <memory>

#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "contracts/dbc/dbc_parser.hpp"
#include "supervisor/standby/controller_watch.hpp"
#include "supervisor/standby/standby_stop.hpp"
#include "framework/can/socketcan_transport.hpp"
#include "framework/can/userspace_can_bus.hpp"
#include "framework/dds/security_refusals.hpp"
#include "framework/dds/writer_identity.hpp"
#include "framework/runtime/clock.hpp"

namespace hitch::operator_io {

namespace {

std::int64_t monotonic_ns() noexcept { return rt::MonotonicClock{}.now_ns(); }

// One JSON object per line, to stderr and the log file, flushed at once: the supervisor's
// log is evidence after an incident.
class ProcessLog {
 public:
  explicit ProcessLog(const std::string& path) {
    if (path.empty()) return;
    // Its directory is made as a log directory is (out/ of a fresh clone); a failure shows as
    // the open's.
    std::error_code ignored;
    if (const auto parent = std::filesystem::path(path).parent_path(); !parent.empty()) {
      std::filesystem::create_directories(parent, ignored);
    }
    file_.open(path, std::ios::app);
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

namespace {

// The process's state and its loop, one method per concern.
class SupervisorLoop {
 public:
  explicit SupervisorLoop(const SupervisorProcessConfig& config) : config_(config), log_(config.log_path) {}
  bool setup(std::string& error);
  void run(const std::atomic<bool>& stop, double run_for_s);

 private:
  void watch_controller(std::int64_t now_ns);
  void log_standstill(std::int64_t now_ns);
  void handle_commands();
  void report_security_refusals();
  std::string apply(const hitch_msg_OperatorCommand& command);
  void publish_status(std::int64_t now_ns);
  void publish_event(hitch_msg_EventSeverity severity, std::uint32_t code, const std::string& text);
  StopCommand last_commanded() const {
    return StopCommand{watch_.last_command().tractor_steer_rad, watch_.last_command().trailer_steer_rad};
  }

  const SupervisorProcessConfig& config_;
  ProcessLog log_;
  can_bus::CanDatabase database_;
  StandbyStop standby_;
  std::unique_ptr<can::CanTransport> can_bus_;
  std::optional<CommandVerifier> verifier_;
  std::unique_ptr<dds::Participant> participant_;
  ControllerWatch watch_;
  dds_entity_t operator_reader_ = 0;
  dds_entity_t status_writer_ = 0;
  dds_entity_t event_writer_ = 0;

  ControllerState state_ = ControllerState::kNotSeen;
  bool engaged_ = false;
  bool standby_active_ = false;
  bool loss_latched_ = false;  // the controller was lost: resume needs an acknowledgement first
  bool operator_stopped_ = false;
  std::string loss_reason_;
  std::string requested_mode_;
  StopCommand hold_;
  std::int64_t stop_began_ns_ = -1;  // when the current standby stop began; -1 while none
  bool standstill_logged_ = false;
  bool status_dirty_ = true;
  std::int64_t next_status_ns_ = 0;
};

bool SupervisorLoop::setup(std::string& error) {
  if (!log_.ok()) {
    error = "cannot open log " + config_.log_path;
    return false;
  }
  requested_mode_ = config_.nominal_mode;
  if (!can_bus::load_dbc_file(config_.dbc_path, database_, error) || !standby_.init(database_, error)) return false;
  if (config_.can.kind == CanAccess::Kind::userspace) {
    auto opened = can::UserspaceCanClient::connect(config_.can.socket_path, config_.can.node_name);
    error = opened.error;
    can_bus_ = std::move(opened.client);
  } else {
    auto opened = can::SocketCanTransport::open(standby_socketcan_config(database_, config_.can.interface_name));
    error = opened.error;
    can_bus_ = std::move(opened.transport);
  }
  if (!can_bus_) return false;
  // As hitch run without --key: no key file, every operator command refused (and said so). A
  // key file that exists but is unreadable or shared is still a setup error.
  std::error_code missing;
  if (!config_.key_path.empty() && !std::filesystem::exists(config_.key_path, missing)) {
    log_.write({{"event", "no_operator_key"}, {"key_file", config_.key_path}, {"commands", "all refused"}});
  } else if (!config_.key_path.empty()) {
    CommandKey key;
    if (!load_key_file(config_.key_path, key, error)) return false;
    verifier_.emplace(std::move(key), config_.command_policy);
  }
  dds::SecurityRefusals::watch();  // before the participant: no refusal goes unseen
  auto opened = dds::Participant::open(config_.dds, "standby");
  if (!opened.participant) {
    error = opened.error;
    return false;
  }
  participant_ = std::move(opened.participant);
  const dds::DdsSettings& dds = config_.dds;
  const auto* controller_port = need(dds.find_subscribe("supervisor.controller_command"), "supervisor.controller_command", error);
  const auto* operator_port = need(dds.find_subscribe("supervisor.operator_command"), "supervisor.operator_command", error);
  const auto* status_port = need(dds.find_publish("supervisor.status"), "supervisor.status", error);
  const auto* event_port = need(dds.find_publish("supervisor.events"), "supervisor.events", error);
  if (!controller_port || !operator_port || !status_port || !event_port) return false;
  if (status_port->topic == dds::TopicType<hitch_msg_SupervisorStatus>::kName) {
    error = std::string("supervisor: supervisor.status: the topic ") + status_port->topic +
            " is the vehicle graph's status; the standby writes its own (" + dds::kStandbyStatusTopic + ")";
    return false;
  }
  if (!watch_.open(*participant_, controller_port->topic, dds.profile(*controller_port), error)) return false;
  dds::Participant& participant = *participant_;
  const dds_entity_t operator_topic =
      participant.topic(dds::TopicType<hitch_msg_OperatorCommand>::descriptor(), operator_port->topic, error);
  const dds_entity_t status_topic =
      participant.topic(dds::TopicType<hitch_msg_SupervisorStatus>::descriptor(), status_port->topic, error);
  const dds_entity_t event_topic = participant.topic(dds::TopicType<hitch_msg_Event>::descriptor(), event_port->topic, error);
  if (operator_topic < 0 || status_topic < 0 || event_topic < 0) return false;
  operator_reader_ = participant.reader(operator_topic, dds.profile(*operator_port), error);
  status_writer_ = participant.writer(status_topic, dds.profile(*status_port), error);
  event_writer_ = participant.writer(event_topic, dds.profile(*event_port), error);
  return operator_reader_ > 0 && status_writer_ > 0 && event_writer_ > 0;
}

void SupervisorLoop::publish_event(hitch_msg_EventSeverity severity, std::uint32_t code, const std::string& text) {
  hitch_msg_Event event{};
  event.stamp_ns = monotonic_ns();
  dds::copy_bounded(event.source, "supervisor");
  event.severity = severity;
  event.code = code;
  dds::copy_bounded(event.text, text.c_str());
  dds_write(event_writer_, &event);
}

void SupervisorLoop::watch_controller(std::int64_t now_ns) {
  const ControllerState state = watch_.poll(now_ns);
  if (state != state_) {
    log_.write({{"event", "controller_state"}, {"state", to_string(state)}, {"alive_writers", watch_.alive_writers()}});
    status_dirty_ = true;
  }
  state_ = state;
  const bool lost = state == ControllerState::kLivelinessLost || state == ControllerState::kDeadlineMissed;
  if (!lost || loss_latched_) return;
  loss_latched_ = true;
  loss_reason_ = to_string(state);
  const double since_ms = watch_.has_command() ? static_cast<double>(now_ns - watch_.last_command_ns()) * 1e-6 : -1;
  if (!standby_active_) hold_ = last_commanded();
  standby_active_ = true;
  log_.write({{"event", "controller_lost"}, {"reason", loss_reason_}, {"since_last_command_ms", since_ms},
              {"action", "standby stop: speed valve closed, steering held"},
              {"hold_tractor_steer_rad", hold_.tractor_steer_rad}, {"hold_trailer_steer_rad", hold_.trailer_steer_rad}});
  publish_event(hitch_msg_EVENT_CRITICAL, 1, "controller lost (" + loss_reason_ + "): standby stop");
  status_dirty_ = true;
}

// Applies an authenticated command; returns why it is refused, or "" when it took effect.
std::string SupervisorLoop::apply(const hitch_msg_OperatorCommand& command) {
  const bool alive = state_ == ControllerState::kAlive;
  switch (command.kind) {
    case hitch_msg_COMMAND_ENGAGE:
      if (standby_active_ || !alive) return "controller not alive or vehicle stopped";
      engaged_ = true;
      return "";
    case hitch_msg_COMMAND_STOP:
      if (!standby_active_) hold_ = last_commanded();
      standby_active_ = operator_stopped_ = true;
      return "";
    case hitch_msg_COMMAND_ACKNOWLEDGE:
      if (!alive) return "controller still lost";
      loss_latched_ = false;
      return "";
    case hitch_msg_COMMAND_RESUME:
      if (loss_latched_) return "controller loss not acknowledged";
      if (!alive) return "controller not alive";
      standby_active_ = operator_stopped_ = false;
      return "";
    case hitch_msg_COMMAND_REQUEST_MODE:
      requested_mode_ = command.mode;
      return "";
  }
  return "unknown command";
}

void SupervisorLoop::handle_commands() {
  for (;;) {
    hitch_msg_OperatorCommand command{};
    void* samples[1] = {&command};
    dds_sample_info_t info{};
    if (dds_take(operator_reader_, samples, &info, 1, 1) != 1) return;
    if (!info.valid_data) continue;
    // With DDS Security, who wrote it comes first: the operator whose certificate's grant
    // allowed the writer's operator partition (framework/dds/writer_identity.hpp).
    const dds::OperatorWriter writer =
        dds::check_operator_writer(operator_reader_, info.publication_handle, config_.dds.partition, participant_->subject(),
                                   command.operator_id, sizeof(command.operator_id));
    const std::string& identity_refusal = writer.refusal;
    const std::string& subject = writer.subject;
    const CommandVerdict verdict = !identity_refusal.empty() ? CommandVerdict::kAccepted
                                   : verifier_               ? verifier_->verify(command, unix_time_ns())
                                                             : CommandVerdict::kBadTag;
    command.operator_id[sizeof(command.operator_id) - 1] = '\0';
    command.mode[sizeof(command.mode) - 1] = '\0';
    const std::string refusal = !identity_refusal.empty() ? identity_refusal
                                : verdict != CommandVerdict::kAccepted ? (verifier_ ? to_string(verdict) : "no key_file configured")
                                                                       : apply(command);
    const bool accepted = refusal.empty();
    const std::string who = subject.empty() ? std::string(command.operator_id) : std::string(command.operator_id) + " (" + subject + ")";
    log_.write({{"event", accepted ? "command_accepted" : "command_refused"}, {"command", kind_name(raw_kind(command))},
                {"mode", command.mode}, {"operator", command.operator_id}, {"subject", subject},
                {"sequence", command.sequence_number}, {"reason", refusal}});
    publish_event(accepted ? hitch_msg_EVENT_INFO : hitch_msg_EVENT_WARNING, accepted ? 10 : 11,
                  fmt::format("command {} #{} from {} {}{}", kind_name(raw_kind(command)), command.sequence_number, who,
                              accepted ? "accepted" : "refused: ", refusal));
    status_dirty_ = true;
  }
}

// A participant refused at the DDS Security handshake (a revoked or expired operator, a
// certificate of another CA) never reaches the reader: its refusal is reported by subject.
void SupervisorLoop::report_security_refusals() {
  for (const dds::SecurityRefusal& refusal : dds::SecurityRefusals::take()) {
    log_.write({{"event", "participant_refused"}, {"subject", refusal.subject}, {"reason", refusal.reason}});
    publish_event(hitch_msg_EVENT_WARNING, 12, "participant " + refusal.subject + " refused: " + refusal.reason);
  }
}

void SupervisorLoop::publish_status(std::int64_t now_ns) {
  if (!status_dirty_ && now_ns < next_status_ns_) return;
  hitch_msg_SupervisorStatus status{};
  status.source = hitch_msg_SUPERVISOR_STANDBY;
  status.stamp_ns = now_ns;
  dds::copy_bounded(status.mode, standby_active_ ? "STOPPED" : engaged_ ? requested_mode_.c_str() : "IDLE");
  status.engaged = engaged_;
  status.standby_stop_active = standby_active_;
  auto add_fault = [&status](const char* fault, const char* reason) {
    dds::copy_bounded(status.active_faults[status.active_fault_count], fault);
    dds::copy_bounded(status.reasons[status.active_fault_count], reason);
    ++status.active_fault_count;
  };
  if (loss_latched_) add_fault("controller_lost", loss_reason_.c_str());
  if (operator_stopped_) add_fault("operator_stop", "stop commanded by the operator");
  dds_write(status_writer_, &status);
  status_dirty_ = false;
  next_status_ns_ = now_ns + static_cast<std::int64_t>(config_.status_period_s * 1e9);
}

// The evidence that a standby stop worked: the first valid vehicle speed below 0.05 m/s after it
// began, logged once per stop.
void SupervisorLoop::log_standstill(std::int64_t now_ns) {
  if (!standby_active_) {
    stop_began_ns_ = -1;
    standstill_logged_ = false;
    return;
  }
  if (stop_began_ns_ < 0) stop_began_ns_ = now_ns;
  const std::optional<double> speed = standby_.vehicle_speed_mps(now_ns);
  if (standstill_logged_ || !speed || std::abs(*speed) >= 0.05) return;
  standstill_logged_ = true;
  log_.write({{"event", "standstill"}, {"after_stop_s", static_cast<double>(now_ns - stop_began_ns_) * 1e-9},
              {"vehicle_speed_mps", *speed}});
}

void SupervisorLoop::run(const std::atomic<bool>& stop, double run_for_s) {
  log_.write({{"event", "started"}, {"domain_id", config_.dds.domain_id}, {"partition", config_.dds.partition},
              {"commands", verifier_ ? "authenticated" : "refused (no key_file)"}});
  const std::int64_t period_ns = static_cast<std::int64_t>(config_.loop_period_s * 1e9);
  const std::int64_t start_ns = monotonic_ns();
  const std::int64_t end_ns = run_for_s > 0 ? start_ns + static_cast<std::int64_t>(run_for_s * 1e9) : INT64_MAX;
  std::int64_t wake_ns = start_ns;
  while (!stop.load(std::memory_order_relaxed) && wake_ns < end_ns) {
    const std::int64_t now = monotonic_ns();
    watch_controller(now);
    handle_commands();
    report_security_refusals();
    if (standby_active_) standby_.step(now, hold_, *can_bus_);
    standby_.heartbeat(now, *can_bus_);
    can::CanReceived received;
    for (;;) {  // every frame read, so the receive queue never fills
      const can::CanIoStatus got = can_bus_->receive(received);
      if (got == can::CanIoStatus::kWouldBlock || got == can::CanIoStatus::kClosed || got == can::CanIoStatus::kIoError) break;
      if (got == can::CanIoStatus::kOk) standby_.observe(received.frame, now);
    }
    log_standstill(now);
    publish_status(now);
    wake_ns += period_ns;
    if (wake_ns < monotonic_ns()) wake_ns = monotonic_ns();  // overran: do not try to catch up
    const timespec wake{static_cast<time_t>(wake_ns / 1000000000), static_cast<long>(wake_ns % 1000000000)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr);
  }
  log_.write({{"event", "stopped"}, {"stop_frames", standby_.sent().frames}, {"stop_frames_refused", standby_.sent().refused},
              {"heartbeats", standby_.sent().heartbeats}});
}

}  // namespace

can::SocketCanConfig standby_socketcan_config(const can_bus::CanDatabase& database, const std::string& interface_name) {
  return can::SocketCanConfig{interface_name, receive_ids(database, kStandbyNode), true};
}

int run_supervisor_process(const SupervisorProcessConfig& config, const std::atomic<bool>& stop, double run_for_s) {
  SupervisorLoop loop(config);
  std::string error;
  if (!loop.setup(error)) {
    ProcessLog(config.log_path).write({{"event", "setup_failed"}, {"error", error}});
    return 2;
  }
  loop.run(stop, run_for_s);
  return 0;
}

}  // namespace hitch::operator_io
