#pragma once
// The I/O part of a deployment file: which serial lines the RTK receivers are on and which CAN
// backend carries the DBC traffic. The same controller graph runs on the vehicle (SocketCAN on
// can0, /dev/gps-*) or against a real-time HIL (its broker's socket, its pseudo-terminals) by
// this section alone; in lockstep the HIL hands its in-process endpoint and pty paths over
// directly (docs/pxi.md).
//
//     io:
//       gps:
//         tractor: /dev/gps-tractor
//         trailer: /dev/gps-trailer
//         baud: 115200                                   # optional
//         stamp: arrival                                 # optional: arrival (a reader thread
//                                                        # stamps sentences on CLOCK_MONOTONIC)
//                                                        # or poll (the tick's time; default)
//         datum: {lat_deg: 50.864, lon_deg: 4.679, height_m: 60}
//       can:
//         backend: socketcan                             # or userspace
//         interface: can0                                # socketcan
//         socket: /run/hitch/can.sock                    # userspace
//         node: HITCH_CTRL                               # userspace, optional
//         bitrate: 500000                                # optional: the DBC's Baudrate
//         bus_off_restarts: 16                           # optional: restart budget of the
//         bus_off_window_s: 1.0                          # bus-off recovery, per window
#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "contracts/dbc/can_database.hpp"

#include "components/vehicle_io/gps_link.hpp"
#include "framework/can/can_bus_off_recovery.hpp"
#include "framework/can/can_transport.hpp"

namespace hitch::vehicle_io {

enum class CanBackend : std::uint8_t { kSocketCan, kUserspace };

struct CanBackendSettings {
  CanBackend backend = CanBackend::kSocketCan;
  std::string interface_name = "can0";
  std::string socket_path;
  std::string node_name = "HITCH_CTRL";
  can::CanRecoveryConfig recovery = default_bus_off_recovery();  // the driver's bus-off recovery

  // 500 kbit/s (the DBC's Baudrate) and 16 restarts per second: two bus-offs at the edge of the
  // ride-through range (0.15 s, about 7 restarts each at restart-ms 20) within one second.
  static can::CanRecoveryConfig default_bus_off_recovery() noexcept { return {500'000, 16, 1'000'000'000}; }
};

struct VehicleIoSettings {
  GpsLinkConfig gps;
  CanBackendSettings can;
};

// Reads the `io` mapping; false with "io.<key>: what is wrong" (and the line) on an error.
bool parse_vehicle_io_settings(const YAML::Node& io, VehicleIoSettings& out, std::string& error);

// The 11-bit ids `node` receives: every message of the database that another node sends.
std::vector<std::uint32_t> ids_received_by(const can_bus::CanDatabase& database, std::string_view node);

// Opens the configured backend; null with the reason on failure. SocketCAN gets kernel filters
// for receive_ids (empty: every id), so frames nobody reads never fill the receive queue.
std::unique_ptr<can::CanTransport> open_can_transport(const CanBackendSettings& settings,
                                                      const std::vector<std::uint32_t>& receive_ids, std::string& error);
std::unique_ptr<can::CanTransport> open_can_transport(const CanBackendSettings& settings, std::string& error);

}  // namespace hitch::vehicle_io
