#pragma once
// Watches the controller process from outside it, by DDS alone: its ControlCommand writer's
// liveliness (the lease lapses when the process dies or its participant stops asserting) and
// the deadline on the command topic (the process lives but has gone silent). Either one,
// after the controller was seen once, is a loss; the latch is the caller's.
#include <cstdint>
#include <string>

#include "framework/dds/participant.hpp"
#include "framework/dds/topics.hpp"

namespace hitch::operator_io {

enum class ControllerState : std::uint8_t {
  kNotSeen,          // no command and no live writer yet
  kAlive,            // a live writer and commands within the deadline
  kLivelinessLost,   // the writer's lease lapsed (process died or stopped asserting)
  kDeadlineMissed,   // the writer is alive but no command within the deadline
};

const char* to_string(ControllerState state) noexcept;

class ControllerWatch {
 public:
  bool open(dds::Participant& participant, const std::string& topic_name, const dds::QosProfile& qos, std::string& error);
  // Takes new commands and reads the liveliness and deadline statuses. now_ns: monotonic.
  ControllerState poll(std::int64_t now_ns) noexcept;

  bool has_command() const noexcept { return commands_ > 0; }
  const hitch_msg_ControlCommand& last_command() const noexcept { return last_; }
  std::int64_t last_command_ns() const noexcept { return last_command_ns_; }
  std::uint64_t commands() const noexcept { return commands_; }
  std::uint32_t alive_writers() const noexcept { return alive_writers_; }

 private:
  dds_entity_t reader_ = 0;
  hitch_msg_ControlCommand last_{};
  std::int64_t last_command_ns_ = 0;
  std::uint64_t commands_ = 0;
  std::uint32_t alive_writers_ = 0;
  bool seen_alive_ = false;
  bool deadline_missed_ = false;
};

}  // namespace hitch::operator_io
