#include "framework/foxglove/foxglove_schemas.hpp"

#include <algorithm>
#include <array>
#include <initializer_list>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

namespace hitch::foxglove {
namespace {

using nlohmann::json;

// An object whose listed properties are required but for those named in `optional`.
json object(const char* title, std::initializer_list<std::pair<const char*, json>> properties,
            std::initializer_list<std::string_view> optional = {}) {
  json props = json::object();
  json required = json::array();
  for (const auto& [name, schema] : properties) {
    props[name] = schema;
    if (std::find(optional.begin(), optional.end(), name) == optional.end()) required.push_back(name);
  }
  json out = {{"type", "object"}, {"properties", props}, {"required", required}};
  if (title != nullptr) out["title"] = title;
  return out;
}

json type(const char* t) { return {{"type", t}}; }
json integer(std::int64_t min, std::int64_t max) { return {{"type", "integer"}, {"minimum", min}, {"maximum", max}}; }
json array_of(const json& items) { return {{"type", "array"}, {"items", items}}; }
json number_array(int n) { return {{"type", "array"}, {"items", type("number")}, {"minItems", n}, {"maxItems", n}}; }
json one_of(std::initializer_list<int> values) {
  json alternatives = json::array();
  for (int v : values) alternatives.push_back({{"const", v}});
  return {{"oneOf", alternatives}};
}

json time_schema() { return object("time", {{"sec", integer(0, 4294967295)}, {"nsec", integer(0, 999999999)}}); }
json vector3() { return object("foxglove.Vector3", {{"x", type("number")}, {"y", type("number")}, {"z", type("number")}}); }
json quaternion() {
  return object("foxglove.Quaternion",
                {{"x", type("number")}, {"y", type("number")}, {"z", type("number")}, {"w", type("number")}});
}
json color() {
  return object("foxglove.Color", {{"r", type("number")}, {"g", type("number")}, {"b", type("number")}, {"a", type("number")}});
}
json pose() { return object("foxglove.Pose", {{"position", vector3()}, {"orientation", quaternion()}}); }

json gps_status() {
  return object(nullptr, {{"fix_quality", integer(0, 255)}, {"satellites", integer(0, 255)}, {"fix_age_s", type("number")}});
}

json vehicle_state() {
  return object("hitch.msg.VehicleState",
                {{"stamp_ns", type("integer")}, {"sample", integer(0, 4294967295)}, {"tractor_x_m", type("number")},
                 {"tractor_y_m", type("number")}, {"tractor_yaw_rad", type("number")}, {"trailer_x_m", type("number")},
                 {"trailer_y_m", type("number")}, {"trailer_yaw_rad", type("number")},
                 {"hitch_angle_rad", type("number")}, {"speed_mps", type("number")}, {"slip_mu", type("number")},
                 {"slip_kappa", type("number")}, {"slip_eta", type("number")}, {"std_dev", number_array(9)},
                 {"estimator_status", integer(0, 255)}, {"tractor_gps", gps_status()}, {"trailer_gps", gps_status()}},
                // A HIL recording observes the estimate, not its covariance or receivers' status.
                {"std_dev", "estimator_status", "tractor_gps", "trailer_gps"});
}

json control_command() {
  return object("hitch.msg.ControlCommand",
                {{"stamp_ns", type("integer")}, {"sample", integer(0, 4294967295)},
                 {"tractor_steer_rad", type("number")}, {"trailer_steer_rad", type("number")},
                 {"speed_mps", type("number")}, {"tractor_tracking_error_m", type("number")},
                 {"trailer_tracking_error_m", type("number")}, {"tractor_solve_us", integer(0, 4294967295)},
                 {"trailer_solve_us", integer(0, 4294967295)}, {"tractor_solver_status", integer(0, 255)},
                 {"trailer_solver_status", integer(0, 255)}},
                // A HIL recording observes the steering references in force, not the solves.
                {"speed_mps", "tractor_solve_us", "trailer_solve_us", "tractor_solver_status", "trailer_solver_status"});
}

json supervisor_status() {
  return object("hitch.msg.SupervisorStatus",
                {{"source", {{"enum", {"SUPERVISOR_GRAPH", "SUPERVISOR_STANDBY"}}}},
                 {"stamp_ns", type("integer")}, {"mode", type("string")}, {"active_faults", array_of(type("string"))},
                 {"reasons", array_of(type("string"))}, {"engaged", type("boolean")},
                 {"standby_stop_active", type("boolean")}});
}

json plan() {
  return object("hitch.msg.Plan", {{"source", {{"enum", {"PLAN_TRACTOR", "PLAN_TRAILER"}}}},
                                   {"sample", integer(0, 4294967295)}, {"stamp_ns", type("integer")},
                                   {"step_s", type("number")}, {"steer_rad", array_of(type("number"))},
                                   {"solver_status", integer(0, 255)}});
}

json health_report() {
  return object("hitch.msg.HealthReport",
                {{"component", type("string")}, {"stamp_ns", type("integer")}, {"period_ns", type("integer")},
                 {"exec_last_ns", type("integer")}, {"exec_mean_ns", type("integer")}, {"exec_max_ns", type("integer")},
                 {"overruns", integer(0, 4294967295)}, {"cycle_slips", integer(0, 4294967295)},
                 {"watchdog_expiries", integer(0, 4294967295)}, {"persistent_overrun", type("boolean")},
                 {"heartbeat", type("integer")}, {"lifecycle_state", integer(0, 255)}});
}

json event() {
  return object("hitch.msg.Event",
                {{"stamp_ns", type("integer")}, {"source", type("string")},
                 {"severity", {{"enum", {"EVENT_INFO", "EVENT_WARNING", "EVENT_ERROR", "EVENT_CRITICAL"}}}},
                 {"code", integer(0, 4294967295)}, {"text", type("string")}});
}

json frame_transforms() {
  const json transform_item = object("foxglove.FrameTransform",
                                {{"timestamp", time_schema()}, {"parent_frame_id", type("string")},
                                 {"child_frame_id", type("string")}, {"translation", vector3()},
                                 {"rotation", quaternion()}});
  return object("foxglove.FrameTransforms", {{"transforms", array_of(transform_item)}});
}

json scene_update() {
  const json cube = object("foxglove.CubePrimitive", {{"pose", pose()}, {"size", vector3()}, {"color", color()}});
  const json line = object("foxglove.LinePrimitive",
                           {{"type", one_of({0, 1, 2})}, {"pose", pose()}, {"thickness", type("number")},
                            {"scale_invariant", type("boolean")}, {"points", array_of(vector3())},
                            {"color", color()}, {"colors", array_of(color())}, {"indices", array_of(type("integer"))}});
  const json key_value = object("foxglove.KeyValuePair", {{"key", type("string")}, {"value", type("string")}});
  const json empty = {{"type", "array"}, {"maxItems", 0}};  // primitives hitch does not draw
  const json entity_item = object("foxglove.SceneEntity",
                             {{"timestamp", time_schema()}, {"frame_id", type("string")}, {"id", type("string")},
                              {"lifetime", time_schema()}, {"frame_locked", type("boolean")},
                              {"metadata", array_of(key_value)}, {"arrows", empty}, {"cubes", array_of(cube)},
                              {"spheres", empty}, {"cylinders", empty}, {"lines", array_of(line)},
                              {"triangles", empty}, {"texts", empty}, {"models", empty}});
  const json deletion = object("foxglove.SceneEntityDeletion",
                               {{"timestamp", time_schema()}, {"type", one_of({0, 1})}, {"id", type("string")}});
  return object("foxglove.SceneUpdate", {{"deletions", array_of(deletion)}, {"entities", array_of(entity_item)}});
}

json location_fix() {
  return object("foxglove.LocationFix",
                {{"timestamp", time_schema()}, {"frame_id", type("string")}, {"latitude", type("number")},
                 {"longitude", type("number")}, {"altitude", type("number")}, {"position_covariance", number_array(9)},
                 {"position_covariance_type", one_of({0, 1, 2, 3})}});
}

json log() {
  return object("foxglove.Log", {{"timestamp", time_schema()}, {"level", one_of({0, 1, 2, 3, 4, 5})},
                                 {"message", type("string")}, {"name", type("string")}, {"file", type("string")},
                                 {"line", integer(0, 4294967295)}});
}

constexpr std::array<ChannelSpec, 12> kChannels = {{
    {"/hitch/vehicle_state", Schema::kVehicleState},
    {"/hitch/control_command", Schema::kControlCommand},
    {"/hitch/supervisor_status", Schema::kSupervisorStatus},
    {"/hitch/plan/tractor", Schema::kPlan},
    {"/hitch/plan/trailer", Schema::kPlan},
    {"/hitch/health", Schema::kHealthReport},
    {"/hitch/events", Schema::kEvent},
    {"/tf", Schema::kFrameTransforms},
    {"/scene", Schema::kSceneUpdate},
    {"/gps/tractor", Schema::kLocationFix},
    {"/gps/trailer", Schema::kLocationFix},
    {"/log", Schema::kLog},
}};

constexpr std::size_t kSchemas = 10;

json build(Schema schema) {
  switch (schema) {
    case Schema::kVehicleState: return vehicle_state();
    case Schema::kControlCommand: return control_command();
    case Schema::kSupervisorStatus: return supervisor_status();
    case Schema::kPlan: return plan();
    case Schema::kHealthReport: return health_report();
    case Schema::kEvent: return event();
    case Schema::kFrameTransforms: return frame_transforms();
    case Schema::kSceneUpdate: return scene_update();
    case Schema::kLocationFix: return location_fix();
    case Schema::kLog: return log();
  }
  return json::object();
}

}  // namespace

const char* schema_name(Schema schema) noexcept {
  switch (schema) {
    case Schema::kVehicleState: return "hitch.msg.VehicleState";
    case Schema::kControlCommand: return "hitch.msg.ControlCommand";
    case Schema::kSupervisorStatus: return "hitch.msg.SupervisorStatus";
    case Schema::kPlan: return "hitch.msg.Plan";
    case Schema::kHealthReport: return "hitch.msg.HealthReport";
    case Schema::kEvent: return "hitch.msg.Event";
    case Schema::kFrameTransforms: return "foxglove.FrameTransforms";
    case Schema::kSceneUpdate: return "foxglove.SceneUpdate";
    case Schema::kLocationFix: return "foxglove.LocationFix";
    case Schema::kLog: return "foxglove.Log";
  }
  return "";
}

const std::string& schema_text(Schema schema) {
  static const std::array<std::string, kSchemas> texts = [] {
    std::array<std::string, kSchemas> out;
    for (std::size_t i = 0; i < kSchemas; ++i) out[i] = build(static_cast<Schema>(i)).dump();
    return out;
  }();
  return texts[static_cast<std::size_t>(schema)];
}

std::span<const ChannelSpec> vehicle_channels() noexcept { return kChannels; }

}  // namespace hitch::foxglove
