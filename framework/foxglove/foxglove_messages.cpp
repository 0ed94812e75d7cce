#include "framework/foxglove/foxglove_messages.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace hitch::foxglove {
namespace {

using nlohmann::json;

json vec3(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
// A rotation about z by yaw.
json yaw_quaternion(double yaw_rad) {
  return {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(yaw_rad / 2.0)}, {"w", std::cos(yaw_rad / 2.0)}};
}
json identity_pose() { return {{"position", vec3(0, 0, 0)}, {"orientation", yaw_quaternion(0.0)}}; }
json rgba(double r, double g, double b, double a) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }

json transform(std::uint64_t ns, const char* parent, const char* child, double x, double y, double yaw) {
  return {{"timestamp", timestamp(ns)}, {"parent_frame_id", parent}, {"child_frame_id", child},
          {"translation", vec3(x, y, 0.0)}, {"rotation", yaw_quaternion(yaw)}};
}

json entity(std::uint64_t ns, const char* id) {
  return {{"timestamp", timestamp(ns)}, {"frame_id", "world"}, {"id", id}, {"lifetime", timestamp(0)},
          {"frame_locked", false}, {"metadata", json::array()}, {"arrows", json::array()},
          {"cubes", json::array()}, {"spheres", json::array()}, {"cylinders", json::array()},
          {"lines", json::array()}, {"triangles", json::array()}, {"texts", json::array()},
          {"models", json::array()}};
}

json line_strip(const json& points, double thickness_m, const json& color) {
  return {{"type", 0}, {"pose", identity_pose()}, {"thickness", thickness_m}, {"scale_invariant", false},
          {"points", points}, {"color", color}, {"colors", json::array()}, {"indices", json::array()}};
}

json points_of(std::span<const Point2> points, double z) {
  json out = json::array();
  for (const auto& p : points) out.push_back(vec3(p.x_m, p.y_m, z));
  return out;
}

json body(const Pose2& pose, const BodyBox& box, const json& color) {
  const double cx = pose.x_m + std::cos(pose.yaw_rad) * box.centre_ahead_m;
  const double cy = pose.y_m + std::sin(pose.yaw_rad) * box.centre_ahead_m;
  return {{"pose", {{"position", vec3(cx, cy, 0.5)}, {"orientation", yaw_quaternion(pose.yaw_rad)}}},
          {"size", vec3(box.length_m, box.width_m, 1.0)},
          {"color", color}};
}

}  // namespace

json timestamp(std::uint64_t ns) {
  return {{"sec", ns / 1'000'000'000U}, {"nsec", ns % 1'000'000'000U}};
}

json frame_transforms(std::uint64_t ns, const Pose2& tractor, const Pose2& trailer) {
  // The trailer's axle in the tractor's frame.
  const double dx = trailer.x_m - tractor.x_m;
  const double dy = trailer.y_m - tractor.y_m;
  const double c = std::cos(tractor.yaw_rad);
  const double s = std::sin(tractor.yaw_rad);
  const double rel_yaw = std::remainder(trailer.yaw_rad - tractor.yaw_rad, 2.0 * std::numbers::pi);
  return {{"transforms",
           {transform(ns, "world", "tractor", tractor.x_m, tractor.y_m, tractor.yaw_rad),
            transform(ns, "tractor", "trailer", c * dx + s * dy, -s * dx + c * dy, rel_yaw)}}};
}

json scene_path(std::uint64_t ns, std::span<const Point2> path, double corridor_m) {
  json path_entity = entity(ns, "path");
  path_entity["lines"].push_back(line_strip(points_of(path, 0.0), 0.1, rgba(0.2, 0.4, 1.0, 1.0)));
  json corridor = entity(ns, "corridor");
  for (const double side : {1.0, -1.0}) {
    json edge = json::array();
    for (std::size_t i = 0; i < path.size(); ++i) {
      const auto& a = path[i == 0 ? 0 : i - 1];
      const auto& b = path[i + 1 < path.size() ? i + 1 : i];
      const double dx = b.x_m - a.x_m;
      const double dy = b.y_m - a.y_m;
      const double n = std::hypot(dx, dy);
      const double nx = n > 0.0 ? -dy / n : 0.0;  // the left normal
      const double ny = n > 0.0 ? dx / n : 0.0;
      edge.push_back(vec3(path[i].x_m + side * corridor_m * nx, path[i].y_m + side * corridor_m * ny, 0.0));
    }
    corridor["lines"].push_back(line_strip(edge, 0.05, rgba(1.0, 0.6, 0.0, 0.8)));
  }
  return {{"deletions", json::array()}, {"entities", {path_entity, corridor}}};
}

json scene_bodies(std::uint64_t ns, const Pose2& tractor, const BodyBox& tractor_box, const Pose2& trailer,
                  const BodyBox& trailer_box, std::span<const Point2> tractor_plan,
                  std::span<const Point2> trailer_plan) {
  json bodies = entity(ns, "bodies");
  bodies["cubes"].push_back(body(tractor, tractor_box, rgba(0.1, 0.7, 0.2, 0.9)));
  bodies["cubes"].push_back(body(trailer, trailer_box, rgba(0.8, 0.2, 0.2, 0.9)));
  json plans = entity(ns, "plans");
  if (!tractor_plan.empty()) plans["lines"].push_back(line_strip(points_of(tractor_plan, 0.1), 0.08, rgba(0.1, 0.7, 0.2, 1)));
  if (!trailer_plan.empty()) plans["lines"].push_back(line_strip(points_of(trailer_plan, 0.1), 0.08, rgba(0.8, 0.2, 0.2, 1)));
  return {{"deletions", json::array()}, {"entities", {bodies, plans}}};
}

json location_fix(std::uint64_t ns, std::string_view frame_id, double latitude_deg, double longitude_deg,
                  double altitude_m) {
  return {{"timestamp", timestamp(ns)}, {"frame_id", std::string(frame_id)}, {"latitude", latitude_deg},
          {"longitude", longitude_deg}, {"altitude", altitude_m}, {"position_covariance", json::array({0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0})},
          {"position_covariance_type", 0}};
}

json log(std::uint64_t ns, LogLevel level, std::string_view message, std::string_view name) {
  return {{"timestamp", timestamp(ns)}, {"level", static_cast<int>(level)}, {"message", std::string(message)},
          {"name", std::string(name)}, {"file", ""}, {"line", 0}};
}

}  // namespace hitch::foxglove
