#pragma once
// `hitch supervisor --config FILE`: the supervisor in its own process. It watches the
// controller process over DDS (ControllerWatch), takes authenticated operator commands,
// publishes its status and events, and when the controller dies or goes silent, or the
// operator commands stop, it stops the vehicle itself over its own CAN access (StandbyStop).
// The mode names are supervisor::Mode's; the full supervisor policy (monitors, escalation)
// runs in the controller process until it is fed over DDS.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "components/operator/command_auth.hpp"
#include "contracts/dbc/can_database.hpp"
#include "framework/can/socketcan_transport.hpp"
#include "framework/dds/dds_settings.hpp"

namespace hitch::operator_io {

struct CanAccess {
  enum class Kind : std::uint8_t { userspace, socketcan };
  Kind kind = Kind::userspace;
  std::string socket_path;   // userspace broker bus (the HIL)
  std::string node_name = "supervisor";
  std::string interface_name;  // SocketCAN (the vehicle)
};

struct SupervisorProcessConfig {
  dds::DdsSettings dds;
  CanAccess can;
  std::string dbc_path;
  std::string key_path;          // empty: every operator command is refused
  std::string log_path;          // empty: log to stderr only
  std::string nominal_mode = "COOPERATIVE";
  double loop_period_s = 0.01;
  double status_period_s = 0.1;
  CommandPolicy command_policy;
};

// The file's `dds` and `supervisor` sections; relative paths are relative to the working
// directory. Errors read "FILE: supervisor.<key>: message".
std::optional<SupervisorProcessConfig> load_supervisor_config(const std::string& path, std::string& error);

// The standby's SocketCAN socket on `interface_name`: CAN_RAW_FILTER lets through only the
// messages the DBC addresses to HITCH_STANDBY (WheelEncoders), and error frames (its bus state);
// everything else the kernel drops before it reaches the socket's queue.
can::SocketCanConfig standby_socketcan_config(const can_bus::CanDatabase& database, const std::string& interface_name);

// Runs until stop is set (signal handler) or run_for_s elapses (0: forever). Returns the
// process exit code; setup failures are printed to stderr and return 2.
int run_supervisor_process(const SupervisorProcessConfig& config, const std::atomic<bool>& stop, double run_for_s);

}  // namespace hitch::operator_io
