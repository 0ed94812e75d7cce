#include "hil/run/run_mcap.hpp"

#include <cmath>
#include <cstring>
#include <vector>

#include <nlohmann/json.hpp>

#include "contracts/path/path.hpp"
#include "framework/foxglove/foxglove_messages.hpp"
#include "framework/foxglove/foxglove_schemas.hpp"
#include "hil/plant/rich_plant_config.hpp"
#include "hil/pxi/pxi_hil.hpp"
#include "hil/pxi/wgs84_frame.hpp"
#include "hil/scenario/scenario.hpp"
#include "contracts/supervisor/fault.hpp"
#include "contracts/supervisor/mode.hpp"

namespace hitch::hil {
namespace {

using nlohmann::json;

// Indices into foxglove::vehicle_channels().
enum Channel : std::size_t {
  kVehicleState = 0,
  kControlCommand = 1,
  kSupervisorStatus = 2,
  kEvents = 6,
  kTf = 7,
  kScene = 8,
  kGpsTractor = 9,
  kGpsTrailer = 10,
  kLog = 11,
};

constexpr double kPathStep_m = 0.5;

std::uint64_t to_ns(double t_s) { return t_s <= 0.0 ? 0U : static_cast<std::uint64_t>(std::llround(t_s * 1e9)); }

// NaN (not measured) is not JSON: it goes as null, which a schema's "number" refuses, so a
// sample without a reading leaves the field out instead.
void put_number(json& j, const char* key, double v) {
  if (std::isfinite(v)) j[key] = v;
}

const char* severity(const supervisor::SupervisorEvent& e) {
  using supervisor::Mode;
  using supervisor::SupervisorEventKind;
  if (e.kind == SupervisorEventKind::kFaultRaised) return "EVENT_WARNING";
  if (e.kind == SupervisorEventKind::kModeChange && (e.to == Mode::kSafeStop || e.to == Mode::kStopped) &&
      e.has_fault) {
    return "EVENT_ERROR";
  }
  return "EVENT_INFO";
}

foxglove::LogLevel level(const char* sev) {
  if (std::strcmp(sev, "EVENT_WARNING") == 0) return foxglove::LogLevel::kWarning;
  if (std::strcmp(sev, "EVENT_ERROR") == 0) return foxglove::LogLevel::kError;
  return foxglove::LogLevel::kInfo;
}

std::string event_text(const supervisor::SupervisorEvent& e) {
  using supervisor::SupervisorEventKind;
  std::string text;
  if (e.kind == SupervisorEventKind::kModeChange) {
    text = std::string(e.from == e.to ? "mode refused " : "mode ") + supervisor::to_string(e.from) + " -> " +
           supervisor::to_string(e.to) + " (" + e.reason + ")";
  } else {
    text = std::string(supervisor::to_string(e.kind)) + " " + (e.has_fault ? supervisor::to_string(e.fault) : "") +
           " by " + e.monitor;
    if (*e.subject) text += std::string(" on ") + e.subject;
  }
  return text;
}

}  // namespace

McapRunInfo mcap_run_info(const Scenario& scenario, const reference::Path& path, const RichPlantConfig& plant,
                          const pxi::PxiHilConfig& pxi, std::uint64_t seed, bool realtime) {
  McapRunInfo info;
  info.path = &path;
  info.corridor_m = scenario.corridor_m;
  info.geometry = &plant.geometry;
  info.datum_lat_deg = pxi.tractor_gps.datum.lat_deg;
  info.datum_lon_deg = pxi.tractor_gps.datum.lon_deg;
  info.datum_height_m = pxi.tractor_gps.datum.height_m;
  info.antenna_height_m = pxi.tractor_gps.antenna_height_m;
  info.scenario = scenario.name;
  info.seed = seed;
  info.realtime = realtime;
  return info;
}

bool RunMcap::open(const std::string& path, const McapRunInfo& info, std::string& error) {
  info_ = info;
  mcap::WriterOptions options;
  options.library = "hitch hil run";
  if (!writer_.open(path, options, error)) return false;
  std::array<std::uint16_t, 10> schema_ids{};
  const auto channels = foxglove::vehicle_channels();
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const auto s = static_cast<std::size_t>(channels[i].schema);
    if (schema_ids[s] == 0) {
      schema_ids[s] = writer_.add_schema(foxglove::schema_name(channels[i].schema), "jsonschema",
                                         foxglove::schema_text(channels[i].schema));
    }
    channel_ids_[i] = writer_.add_channel(schema_ids[s], channels[i].topic, "json");
  }
  writer_.add_metadata("hitch.run", {{"scenario", info.scenario},
                                     {"seed", std::to_string(info.seed)},
                                     {"clock", "simulated"},
                                     {"mode", info.realtime ? "realtime" : "lockstep"}});
  if (info.path != nullptr) {
    std::vector<foxglove::Point2> points;
    const double length = info.path->length_m();
    for (double s = 0.0; s < length; s += kPathStep_m) {
      const auto p = info.path->at(s);
      points.push_back({p.x_m, p.y_m});
    }
    const auto end = info.path->at(length);
    points.push_back({end.x_m, end.y_m});
    put(kScene, 0, foxglove::scene_path(0, points, info.corridor_m).dump());
  }
  return writer_.ok();
}

void RunMcap::put(std::size_t channel, std::uint64_t t_ns, const std::string& json_text) {
  writer_.write(channel_ids_[channel], t_ns, t_ns, json_text);
}

void RunMcap::sample(const TraceRow& row, const supervisor::SupervisorOutput& output, bool vehicle_observed) {
  const std::uint64_t ns = to_ns(row.t_s);
  const auto stamp = static_cast<std::int64_t>(ns);
  if (vehicle_observed) {
    json state = {{"stamp_ns", stamp}, {"sample", sample_}};
    put_number(state, "tractor_x_m", row.est_pose[0]);
    put_number(state, "tractor_y_m", row.est_pose[1]);
    put_number(state, "tractor_yaw_rad", row.est_pose[2]);
    put_number(state, "trailer_x_m", row.est_pose[3]);
    put_number(state, "trailer_y_m", row.est_pose[4]);
    put_number(state, "trailer_yaw_rad", row.est_pose[5]);
    put_number(state, "hitch_angle_rad", row.beta_rad);
    put_number(state, "speed_mps", row.v_mps);
    put_number(state, "slip_mu", row.est_mu);
    put_number(state, "slip_kappa", row.est_kappa);
    put_number(state, "slip_eta", row.est_eta);
    put(kVehicleState, ns, state.dump());

    json command = {{"stamp_ns", stamp},
                    {"sample", sample_},
                    {"tractor_tracking_error_m", row.error_tractor_m},
                    {"trailer_tracking_error_m", row.error_trailer_m}};
    put_number(command, "tractor_steer_rad", row.ref_delta_t_rad);
    put_number(command, "trailer_steer_rad", row.ref_delta_i_rad);
    put(kControlCommand, ns, command.dump());

    json faults = json::array();
    for (std::size_t f = 0; f < output.active_faults.size(); ++f) {
      if (output.active_faults.test(f)) faults.push_back(supervisor::to_string(static_cast<supervisor::Fault>(f)));
    }
    put(kSupervisorStatus, ns,
        json({{"source", "SUPERVISOR_GRAPH"},
              {"stamp_ns", stamp},
              {"mode", row.mode},
              {"active_faults", faults},
              {"reasons", json::array()},
              {"engaged", supervisor::is_tracking(output.mode)},
              {"standby_stop_active", false}})
            .dump());
  }
  const foxglove::Pose2 tractor{row.true_pose[0], row.true_pose[1], row.true_pose[2]};
  const foxglove::Pose2 trailer{row.true_pose[3], row.true_pose[4], row.true_pose[5]};
  put(kTf, ns, foxglove::frame_transforms(ns, tractor, trailer).dump());
  foxglove::BodyBox tractor_box{2.0, 1.5, 0.7};
  foxglove::BodyBox trailer_box{1.7, 1.5, 0.55};
  if (info_.geometry != nullptr) {
    const auto& g = *info_.geometry;
    // Drawing sizes: the wheelbase (the drawbar's length for the trailer) plus 0.3 m overhang
    // each end, the rear track plus 0.3 m.
    tractor_box = {g.tractor_wheelbase_m + 0.6, g.rear_track_m + 0.3, g.tractor_wheelbase_m / 2.0};
    trailer_box = {g.rj2_to_trailer_axle_m + 0.6, g.rear_track_m + 0.3, g.rj2_to_trailer_axle_m / 2.0};
  }
  put(kScene, ns, foxglove::scene_bodies(ns, tractor, tractor_box, trailer, trailer_box, {}, {}).dump());
  // The antennas' truth on the map, through the HIL's own geodetic conversion (as the receivers).
  const pxi::Wgs84Frame frame(contracts::GeodeticPoint{info_.datum_lat_deg, info_.datum_lon_deg, info_.datum_height_m});
  const std::pair<std::size_t, const char*> antennas[] = {{kGpsTractor, "tractor"}, {kGpsTrailer, "trailer"}};
  for (int a = 0; a < 2; ++a) {
    const double east = a == 0 ? tractor.x_m : trailer.x_m;
    const double north = a == 0 ? tractor.y_m : trailer.y_m;
    const contracts::GeodeticPoint g = frame.to_geodetic(east, north, info_.antenna_height_m);
    put(antennas[a].first, ns, foxglove::location_fix(ns, antennas[a].second, g.lat_deg, g.lon_deg, g.height_m).dump());
  }
  ++sample_;
}

void RunMcap::events(std::span<const supervisor::SupervisorEvent> events) {
  for (const auto& e : events) {
    const std::uint64_t ns = to_ns(e.t_s);
    const char* sev = severity(e);
    const std::string text = event_text(e);
    put(kEvents, ns,
        json({{"stamp_ns", static_cast<std::int64_t>(ns)},
              {"source", "supervisor"},
              {"severity", sev},
              {"code", static_cast<unsigned>(e.kind)},
              {"text", text}})
            .dump());
    put(kLog, ns, foxglove::log(ns, level(sev), text, "supervisor").dump());
  }
}

bool RunMcap::close(std::string& error) { return writer_.close(error); }

}  // namespace hitch::hil
