#pragma once
// What `hitch monitor` shows: the newest vehicle state, control command, supervisor statuses and
// component health seen on DDS, and the last events, as JSON or as a terminal page. Each
// supervisor has its status topic: the graph's supervisor (the vehicle's mode,
// hitch_supervisor_status) is "supervisor", the standby supervisor process
// (hitch_standby_status) is "standby" (watching the controller, or stopping the vehicle).
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "framework/dds/dds_settings.hpp"
#include "framework/dds/participant.hpp"
#include "framework/dds/topics.hpp"

namespace hitch::operator_io {

class MonitorView {
 public:
  // Subscribes the ports monitor.state, monitor.command, monitor.status (the graph's),
  // monitor.standby_status, monitor.health and monitor.events of the dds section (each
  // optional; at least one).
  bool open(const dds::DdsSettings& settings, std::string& error);
  // Takes everything received since the last call; true if anything new arrived.
  bool poll();
  bool has_status() const noexcept { return status_.has_value() || standby_.has_value(); }
  bool has_any() const noexcept { return state_ || command_ || has_status() || !health_.empty(); }

  nlohmann::json snapshot() const;
  // The terminal page; live adds the escape codes that redraw it in place.
  std::string render_text(bool live) const;

 private:
  std::unique_ptr<dds::Participant> participant_;
  dds_entity_t state_reader_ = 0, command_reader_ = 0, status_reader_ = 0, standby_reader_ = 0, health_reader_ = 0,
               event_reader_ = 0;
  std::optional<hitch_msg_VehicleState> state_;
  std::optional<hitch_msg_ControlCommand> command_;
  std::optional<hitch_msg_SupervisorStatus> status_;   // source SUPERVISOR_GRAPH
  std::optional<hitch_msg_SupervisorStatus> standby_;  // source SUPERVISOR_STANDBY
  std::map<std::string, hitch_msg_HealthReport> health_;
  std::deque<hitch_msg_Event> events_;
};

}  // namespace hitch::operator_io
