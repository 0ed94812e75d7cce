#include "supervisor/standby/controller_watch.hpp"

namespace hitch::operator_io {

const char* to_string(ControllerState state) noexcept {
  switch (state) {
    case ControllerState::kNotSeen: return "not_seen";
    case ControllerState::kAlive: return "alive";
    case ControllerState::kLivelinessLost: return "liveliness_lost";
    case ControllerState::kDeadlineMissed: return "deadline_missed";
  }
  return "unknown";
}

bool ControllerWatch::open(dds::Participant& participant, const std::string& topic_name, const dds::QosProfile& qos,
                           std::string& error) {
  const dds_entity_t topic = participant.topic(dds::TopicType<hitch_msg_ControlCommand>::descriptor(), topic_name, error);
  if (topic < 0) return false;
  reader_ = participant.reader(topic, qos, error);
  if (reader_ < 0) return false;
  // Statuses are read by polling; the mask only makes Cyclone keep them.
  dds_set_status_mask(reader_, DDS_LIVELINESS_CHANGED_STATUS | DDS_REQUESTED_DEADLINE_MISSED_STATUS |
                                   DDS_DATA_AVAILABLE_STATUS);
  return true;
}

ControllerState ControllerWatch::poll(std::int64_t now_ns) noexcept {
  // The deadline status first: a command taken below clears a miss reported before it.
  dds_requested_deadline_missed_status_t deadline{};
  if (dds_get_requested_deadline_missed_status(reader_, &deadline) == DDS_RETCODE_OK && deadline.total_count_change > 0 && commands_ > 0) {
    deadline_missed_ = true;
  }
  for (;;) {
    hitch_msg_ControlCommand sample{};
    void* samples[1] = {&sample};
    dds_sample_info_t info{};
    if (dds_take(reader_, samples, &info, 1, 1) != 1) break;
    if (!info.valid_data) continue;
    last_ = sample;
    last_command_ns_ = now_ns;
    ++commands_;
    deadline_missed_ = false;
  }
  dds_liveliness_changed_status_t liveliness{};
  if (dds_get_liveliness_changed_status(reader_, &liveliness) == DDS_RETCODE_OK) {
    alive_writers_ = liveliness.alive_count;
    if (alive_writers_ > 0) seen_alive_ = true;
  }
  if (!seen_alive_ && commands_ == 0) return ControllerState::kNotSeen;
  if (alive_writers_ == 0) return ControllerState::kLivelinessLost;
  if (deadline_missed_) return ControllerState::kDeadlineMissed;
  return ControllerState::kAlive;
}

}  // namespace hitch::operator_io
