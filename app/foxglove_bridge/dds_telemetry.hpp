#pragma once
// What `hitch foxglove` reads from DDS and how each sample becomes the channels of
// framework/foxglove (foxglove::vehicle_channels()): every hitch topic as JSON with the IDL's
// field names, and from them Foxglove's well-known messages: each VehicleState gives /tf, the
// bodies on /scene and a LocationFix per antenna (the estimate's body reference points at the
// datum, with the receivers' fix quality in the status) and both planned trajectories: the
// newest plans' steering integrated from that state with the controllers' own prediction
// model (paper eq. 1, components/model, speed, hitch angle and slips held as the NMPC holds
// them); each Event a /log line.
// Readers are the dds section's subscribe ports monitor.state, monitor.command, monitor.status,
// monitor.standby_status (both statuses go to /hitch/supervisor_status, by source), monitor.health, monitor.events and the plan ports trailer.tractor_plan, tractor.trailer_plan
// (each optional; at least one).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framework/dds/dds_settings.hpp"
#include "framework/dds/participant.hpp"
#include "framework/dds/topics.hpp"
#include "framework/foxglove/foxglove_messages.hpp"

namespace hitch::foxglove_bridge {

struct SceneSettings {
  double datum_lat_deg = 50.8640, datum_lon_deg = 4.6790, datum_height_m = 60.0;  // the HIL receivers' default
  double antenna_height_m = 2.0;
  foxglove::BodyBox tractor_box{2.0, 1.5, 0.7};
  foxglove::BodyBox trailer_box{1.7, 1.5, 0.55};
};

// (channel index in vehicle_channels(), receive time [ns, wall clock], JSON, latched)
using ChannelSink = std::function<void(std::size_t, std::uint64_t, const std::string&, bool)>;

class DdsTelemetry {
 public:
  bool open(const dds::DdsSettings& settings, const SceneSettings& scene, std::string& error);
  // Takes everything received since the last call and hands each resulting message to `sink`;
  // returns how many DDS samples were taken.
  std::size_t poll(const ChannelSink& sink);

 private:
  std::unique_ptr<dds::Participant> participant_;
  struct PlanSteps {
    std::vector<double> steer_rad;
    double step_s = 0.0;
  };
  std::vector<foxglove::Point2> predict(const hitch_msg_VehicleState& s, bool trailer) const;

  SceneSettings scene_;
  PlanSteps tractor_steps_, trailer_steps_;
  dds_entity_t state_ = 0, command_ = 0, status_ = 0, standby_status_ = 0, health_ = 0, events_ = 0, tractor_plan_ = 0,
               trailer_plan_ = 0;
};

}  // namespace hitch::foxglove_bridge
