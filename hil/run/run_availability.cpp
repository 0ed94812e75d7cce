#include "hil/run/run_availability.hpp"

#include <algorithm>
#include <map>

namespace hitch::hil {
namespace {

bool is_stop(const std::string& mode) { return mode == "SAFE_STOP" || mode == "STOPPED"; }

}  // namespace

nlohmann::json availability_json(const AvailabilityRecord& r, const std::vector<ModeChange>& modes,
                                 double sim_time_s) {
  std::map<std::string, double> time_in_mode;
  std::string mode = "IDLE";
  double since_s = 0.0;
  for (const ModeChange& m : modes) {
    const double t_s = std::clamp(m.t_s, since_s, sim_time_s);
    if (t_s > since_s) time_in_mode[mode] += t_s - since_s;
    mode = m.mode;
    since_s = t_s;
  }
  if (sim_time_s > since_s) time_in_mode[mode] += sim_time_s - since_s;

  const bool finished = !modes.empty() && modes.back().mode == "STOPPED" && modes.back().reason == "path_complete";
  nlohmann::json stop_reason = nullptr;
  if (finished) {
    stop_reason = "path_complete";
  } else if (!modes.empty() && is_stop(modes.back().mode)) {
    // The stop that ended the run: the newest entry into SAFE_STOP or STOPPED from a tracking mode.
    for (auto m = modes.rbegin(); m != modes.rend(); ++m) {
      const auto before = std::next(m);
      const bool entry = before == modes.rend() || !is_stop(before->mode);
      if (is_stop(m->mode) && entry) {
        stop_reason = m->reason;
        break;
      }
    }
  }
  nlohmann::json times = nlohmann::json::object();
  for (const auto& [name, seconds] : time_in_mode) times[name] = seconds;
  return {{"finished_path", finished},
          {"distance_m", std::min(r.progress_m, r.path_length_m)},
          {"path_length_m", r.path_length_m},
          {"time_in_mode_s", times},
          {"stop_reason", stop_reason},
          {"operator_actions", r.operator_actions}};
}

}  // namespace hitch::hil
