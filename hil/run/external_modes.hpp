#pragma once
// An external vehicle's supervisor modes, as a real-time HIL records them: the vehicle runs in
// another process, so the HIL reads what it publishes on DDS, as `hitch monitor` and
// `hitch foxglove` do. The timeline comes from the supervisor's events (hitch_event, reliable
// and keep-all: no transition is lost between two polls; "mode FROM -> TO: reason", FROM equal
// to TO being a refused request). Until the first event, the graph's SupervisorStatus
// (hitch_supervisor_status, transient-local) gives the mode in force: the vehicle may have
// changed mode before the HIL listened; after it, a status (published periodically) may lag
// the events and is not used. Each change is stamped with the HIL's time when it took it (the vehicle's
// stamps are its own clock, not the HIL's), one poll per HIL tick.
// Readers: the dds section's subscribe ports monitor.events and monitor.status; the participant
// has the "hil" identity when DDS Security is on.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "contracts/mode.hpp"
#include "framework/dds/dds_settings.hpp"
#include "hil/run/mode_change.hpp"

namespace hitch::dds {
class Participant;
}

namespace hitch::hil {

// "COOPERATIVE" -> Mode::kCooperative; nullopt for a name that is none of the modes.
std::optional<contracts::Mode> mode_from_name(const std::string& name);

// A supervisor event's text, "mode FROM -> TO: reason", as a transition (nullopt: not one).
struct ModeTransitionText {
  contracts::Mode from, to;
  std::string reason;
};
std::optional<ModeTransitionText> parse_mode_event(const std::string& text);

class ExternalModes {
 public:
  ExternalModes();
  ~ExternalModes();
  ExternalModes(const ExternalModes&) = delete;
  ExternalModes& operator=(const ExternalModes&) = delete;

  bool open(const dds::DdsSettings& settings, std::string& error);
  // Takes what arrived; each transition is appended to `modes` at t_s.
  void poll(double t_s, std::vector<ModeChange>& modes);
  // The mode in force (the newest event's or status's); IDLE before either.
  contracts::Mode mode() const noexcept { return mode_; }
  bool heard() const noexcept { return heard_; }

 private:
  std::unique_ptr<dds::Participant> participant_;
  std::int32_t events_ = 0, status_ = 0;  // dds_entity_t readers
  contracts::Mode mode_ = contracts::Mode::kIdle;
  bool heard_ = false;
  bool events_heard_ = false;
  bool last_from_status_ = false;  // the newest change came from a status, no event yet
};

}  // namespace hitch::hil
