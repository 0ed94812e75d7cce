#pragma once
// Foxglove's well-known messages for a tractor-trailer in the local frame ("world": x east,
// y north, the path's frame), as JSON following foxglove_schemas.hpp:
//  - FrameTransforms: world -> tractor (rear axle, heading theta), tractor -> trailer (its axle,
//    heading psi - theta);
//  - SceneUpdate: the path and the corridor's two edges (sent once, lifetime 0 = until replaced),
//    both bodies as boxes and both planned trajectories as line strips (each sample);
//  - LocationFix per antenna; Log for events.
// Times are nanoseconds (simulated time in run.mcap, the DDS stamp live).
#include <cstdint>
#include <span>
#include <string_view>

#include <nlohmann/json.hpp>

namespace hitch::foxglove {

struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

struct Point2 {
  double x_m = 0.0;
  double y_m = 0.0;
};

// A body drawn as a box: its length and width, and how far its centre is ahead of the pose.
struct BodyBox {
  double length_m = 0.0;
  double width_m = 0.0;
  double centre_ahead_m = 0.0;
};

enum class LogLevel : int { kDebug = 1, kInfo = 2, kWarning = 3, kError = 4, kFatal = 5 };

nlohmann::json timestamp(std::uint64_t ns);

nlohmann::json frame_transforms(std::uint64_t ns, const Pose2& tractor, const Pose2& trailer);

// The static scene: the path as a line strip and the corridor's edges at +-corridor_m.
nlohmann::json scene_path(std::uint64_t ns, std::span<const Point2> path, double corridor_m);

// The moving scene: both bodies, and each body's planned trajectory (empty: none drawn).
nlohmann::json scene_bodies(std::uint64_t ns, const Pose2& tractor, const BodyBox& tractor_box, const Pose2& trailer,
                            const BodyBox& trailer_box, std::span<const Point2> tractor_plan,
                            std::span<const Point2> trailer_plan);

// fix_quality as NMEA GGA's (0 none, 1 GPS, 4 RTK fixed, 5 RTK float); the covariance is not
// known to hitch, so position_covariance_type is UNKNOWN.
nlohmann::json location_fix(std::uint64_t ns, std::string_view frame_id, double latitude_deg, double longitude_deg,
                            double altitude_m);

nlohmann::json log(std::uint64_t ns, LogLevel level, std::string_view message, std::string_view name);

}  // namespace hitch::foxglove
