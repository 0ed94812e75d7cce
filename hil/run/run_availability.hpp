#pragma once
// How a run ended for the mission (summary.json's `availability`, docs/hil-interface.md,
// "Availability"): whether it finished the path, how far along it got, the time spent in each
// mode, why it stopped and how many operator actions it took. Safe is not enough: a vehicle
// that stops for every glitch is switched off in the field.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "hil/run/mode_change.hpp"

namespace hitch::hil {

struct AvailabilityRecord {
  double path_length_m = 0.0;
  double progress_m = 0.0;   // the furthest point of the path the tractor's true position reached
  int operator_actions = 0;  // resumes, acknowledgements, operator stops and mode requests

  void observe_progress(double s_m) noexcept {
    if (s_m > progress_m) progress_m = s_m;
  }
};

// finished_path: the run ended STOPPED at the path's end (reason path_complete).
// stop_reason: path_complete; else the reason of the newest entry into SAFE_STOP or STOPPED;
// null when the run ended without a stop (out of time while tracking).
nlohmann::json availability_json(const AvailabilityRecord& record, const std::vector<ModeChange>& modes,
                                 double sim_time_s);

}  // namespace hitch::hil
