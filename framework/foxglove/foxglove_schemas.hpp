#pragma once
// The schemas of the channels hitch shows in Foxglove, all in JSON encoding with JSON Schema
// (draft 2020-12 keywords that draft-07 validators also read):
//  - hitch's DDS topics (schemas/*.idl) as they are, field for field: a Foxglove Raw Messages or
//    Plot panel reads `/hitch/vehicle_state.tractor_x_m` without set-up;
//  - Foxglove's well-known types (foxglove.FrameTransforms, SceneUpdate, LocationFix, Log), the
//    subset of fields hitch fills, each required as Foxglove's own schema requires it, so the
//    stock 3D, Map and Log panels draw them.
#include <span>
#include <string>

namespace hitch::foxglove {

enum class Schema : unsigned char {
  kVehicleState,
  kControlCommand,
  kSupervisorStatus,
  kPlan,
  kHealthReport,
  kEvent,
  kFrameTransforms,
  kSceneUpdate,
  kLocationFix,
  kLog,
};

// "hitch.msg.VehicleState", "foxglove.FrameTransforms", ...
const char* schema_name(Schema schema) noexcept;
// The JSON Schema text (built once, then shared).
const std::string& schema_text(Schema schema);

// A channel: its topic and the schema its messages follow.
struct ChannelSpec {
  const char* topic;
  Schema schema;
};

// The channels of a hitch vehicle, in the order the bridge advertises them and run.mcap lists
// them: /hitch/vehicle_state, /hitch/control_command, /hitch/supervisor_status,
// /hitch/plan/tractor, /hitch/plan/trailer, /hitch/health, /hitch/events, /tf, /scene,
// /gps/tractor, /gps/trailer, /log.
std::span<const ChannelSpec> vehicle_channels() noexcept;

}  // namespace hitch::foxglove
