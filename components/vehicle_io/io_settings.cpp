#include "components/vehicle_io/io_settings.hpp"

#include "framework/can/socketcan_transport.hpp"
#include "framework/can/userspace_can_bus.hpp"

namespace hitch::vehicle_io {
namespace {

std::string where(const YAML::Node& node, const std::string& key) {
  const auto mark = node.Mark();
  return (mark.line >= 0 ? "line " + std::to_string(mark.line + 1) + ": " : std::string()) + "io." + key;
}

bool read_string(const YAML::Node& map, const char* key, const std::string& path, std::string& out, bool required,
                 std::string& error) {
  const YAML::Node node = map[key];
  if (!node) {
    if (required) error = where(map, path + key) + ": missing";
    return !required;
  }
  if (!node.IsScalar() || node.Scalar().empty()) {
    error = where(node, path + key) + ": must be a non-empty string";
    return false;
  }
  out = node.Scalar();
  return true;
}

bool read_double(const YAML::Node& map, const char* key, const std::string& path, double& out, std::string& error) {
  const YAML::Node node = map[key];
  if (!node) {
    error = where(map, path + key) + ": missing";
    return false;
  }
  try {
    out = node.as<double>();
  } catch (const YAML::Exception&) {
    error = where(node, path + key) + ": must be a number";
    return false;
  }
  return true;
}

// io.can.bitrate, bus_off_restarts, bus_off_window_s: each optional.
bool read_recovery(const YAML::Node& can, hitch::can::CanRecoveryConfig& out, std::string& error) {
  hitch::can::CanRecoveryConfig r = out;
  double window_s = static_cast<double>(r.window_ns) * 1e-9;
  const char* key = "bitrate";
  try {
    if (const YAML::Node n = can[key]) r.bit_rate_bps = n.as<std::uint32_t>();
    key = "bus_off_restarts";
    if (const YAML::Node n = can[key]) r.max_restarts = n.as<std::uint32_t>();
    key = "bus_off_window_s";
    if (const YAML::Node n = can[key]) window_s = n.as<double>();
  } catch (const YAML::Exception&) {
    error = where(can[key], std::string("can.") + key) + ": must be a number";
    return false;
  }
  if (!(window_s > 0.0 && window_s <= 3600.0)) {
    error = where(can["bus_off_window_s"], "can.bus_off_window_s") + ": must be positive (seconds, up to 3600)";
    return false;
  }
  r.window_ns = static_cast<std::int64_t>(window_s * 1e9);
  if (std::string why = hitch::can::validate(r); !why.empty()) {
    const bool rate = why.rfind("bit_rate", 0) == 0;
    const char* bad = rate ? "bitrate" : "bus_off_restarts";
    error = where(can[bad], std::string("can.") + bad) + ": " + why;
    return false;
  }
  out = r;
  return true;
}

}  // namespace

bool parse_vehicle_io_settings(const YAML::Node& io, VehicleIoSettings& out, std::string& error) {
  if (!io || !io.IsMap()) {
    error = "io: must be a mapping with gps and can";
    return false;
  }
  const YAML::Node gps = io["gps"];
  const YAML::Node can = io["can"];
  if (!gps || !gps.IsMap()) {
    error = where(io, "gps") + ": missing or not a mapping";
    return false;
  }
  if (!can || !can.IsMap()) {
    error = where(io, "can") + ": missing or not a mapping";
    return false;
  }
  VehicleIoSettings s;
  if (!read_string(gps, "tractor", "gps.", s.gps.tractor.device_path, true, error) ||
      !read_string(gps, "trailer", "gps.", s.gps.trailer.device_path, true, error)) {
    return false;
  }
  if (const YAML::Node baud = gps["baud"]) {
    try {
      s.gps.tractor.baud = s.gps.trailer.baud = baud.as<int>();
    } catch (const YAML::Exception&) {
      error = where(baud, "gps.baud") + ": must be an integer";
      return false;
    }
    if (!gps::is_supported_baud(s.gps.tractor.baud)) {
      error = where(baud, "gps.baud") + ": not one of 9600 ... 921600";
      return false;
    }
  }
  if (const YAML::Node stamp = gps["stamp"]) {
    const std::string how = stamp.IsScalar() ? stamp.Scalar() : std::string();
    if (how != "arrival" && how != "poll") {
      error = where(stamp, "gps.stamp") + ": '" + how + "' is neither arrival nor poll";
      return false;
    }
    s.gps.tractor.stamp_at_arrival = s.gps.trailer.stamp_at_arrival = how == "arrival";
  }
  const YAML::Node datum = gps["datum"];
  if (!datum || !datum.IsMap()) {
    error = where(gps, "gps.datum") + ": missing or not a mapping";
    return false;
  }
  if (!read_double(datum, "lat_deg", "gps.datum.", s.gps.datum.lat_deg, error) ||
      !read_double(datum, "lon_deg", "gps.datum.", s.gps.datum.lon_deg, error) ||
      !read_double(datum, "height_m", "gps.datum.", s.gps.datum.height_m, error)) {
    return false;
  }
  std::string backend;
  if (!read_string(can, "backend", "can.", backend, true, error)) return false;
  if (backend == "socketcan") {
    s.can.backend = CanBackend::kSocketCan;
    if (!read_string(can, "interface", "can.", s.can.interface_name, true, error)) return false;
  } else if (backend == "userspace") {
    s.can.backend = CanBackend::kUserspace;
    if (!read_string(can, "socket", "can.", s.can.socket_path, true, error) ||
        !read_string(can, "node", "can.", s.can.node_name, false, error)) {
      return false;
    }
  } else {
    error = where(can["backend"], "can.backend") + ": '" + backend + "' is neither socketcan nor userspace";
    return false;
  }
  if (!read_recovery(can, s.can.recovery, error)) return false;
  out = std::move(s);
  return true;
}

std::vector<std::uint32_t> ids_received_by(const can_bus::CanDatabase& database, std::string_view node) {
  std::vector<std::uint32_t> ids;
  for (const auto& message : database.messages) {
    if (message.sender != node) ids.push_back(message.id);
  }
  return ids;
}

std::unique_ptr<can::CanTransport> open_can_transport(const CanBackendSettings& settings, std::string& error) {
  return open_can_transport(settings, {}, error);
}

std::unique_ptr<can::CanTransport> open_can_transport(const CanBackendSettings& settings,
                                                      const std::vector<std::uint32_t>& receive_ids, std::string& error) {
  if (settings.backend == CanBackend::kSocketCan) {
    auto opened = can::SocketCanTransport::open(can::SocketCanConfig{settings.interface_name, receive_ids, true});
    if (!opened.transport) error = "SocketCAN " + settings.interface_name + ": " + opened.error;
    return std::move(opened.transport);
  }
  auto opened = can::UserspaceCanClient::connect(settings.socket_path, settings.node_name);
  if (!opened.client) error = "CAN broker " + settings.socket_path + ": " + opened.error;
  return std::move(opened.client);
}

}  // namespace hitch::vehicle_io
