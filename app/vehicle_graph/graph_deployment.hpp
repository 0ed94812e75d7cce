#pragma once
// A deployment file of the vehicle graph (`hitch run --deployment FILE`): the runtime's
// components, rate groups and connections, and the sections only the vehicle graph reads:
//   io:       the RTK receivers' serial lines and the CAN backend (vehicle_io::VehicleIoSettings);
//   dds:      which ports cross to DDS, on which topics, with which QoS (dds::DdsSettings);
//   mission:  the path and the controllers it is driven with.
// Everything is checked against schemas/deployment.schema.json, then by the sections' own
// parsers; every error reads "file:line: key: message".
//
// Relative paths in `io` (a device, the broker's socket) are taken relative to the base
// directory the caller gives (hitch run --io-base DIR, by default the working directory): one
// file, hil-realtime.yaml, then runs against any HIL out directory.
#include <optional>
#include <string>
#include <vector>

#include "components/control_stack/controller_set.hpp"
#include "contracts/path/path.hpp"
#include "components/reference/tracking_reference.hpp"
#include "components/vehicle_io/io_settings.hpp"
#include "framework/config/schema_validator.hpp"
#include "framework/dds/dds_settings.hpp"
#include "framework/runtime/deployment.hpp"

namespace hitch::vehicle_graph {

struct Mission {
  reference::PathStart start{};
  std::vector<reference::SegmentSpec> segments;
  double speed_mps = 1.0;
  control_stack::ControllerSetKind controller = control_stack::ControllerSetKind::kCooperative;
  reference::ReferenceMode reference = reference::ReferenceMode::kPreview;
  double corridor_m = 1.0;
};

struct GraphDeployment {
  rt::Deployment runtime;
  vehicle_io::VehicleIoSettings io;
  dds::DdsSettings dds;
  Mission mission;
};

struct GraphDeploymentLoad {
  std::optional<GraphDeployment> deployment;
  std::vector<config::ValidationError> errors;
  bool ok() const noexcept { return deployment.has_value(); }
};

// io, dds and mission are required here (the runtime's schema lets other deployments omit them).
GraphDeploymentLoad load_graph_deployment(const std::string& path, const std::string& io_base);
GraphDeploymentLoad parse_graph_deployment(const std::string& yaml_text, const std::string& file_name,
                                           const std::string& io_base);

// "relative" joined to base unless it is absolute or base is empty.
std::string resolve_io_path(const std::string& base, const std::string& relative);

}  // namespace hitch::vehicle_graph
