#include "hil/run/external_modes.hpp"

#include <string_view>

#include "framework/dds/participant.hpp"
#include "framework/dds/topics.hpp"

namespace hitch::hil {
namespace {

template <std::size_t N>
std::string bounded_text(const char (&bounded)[N]) {
  std::size_t length = 0;
  while (length < N && bounded[length] != '\0') ++length;
  return std::string(bounded, length);
}

template <typename T>
dds_entity_t open_mode_reader(dds::Participant& participant, const dds::DdsSettings& settings, const char* port,
                         std::string& error) {
  const dds::PortBinding* binding = settings.find_subscribe(port);
  if (binding == nullptr) {
    error = std::string("the dds section has no subscribe port ") + port + " (the vehicle's modes come from it)";
    return -1;
  }
  const dds_entity_t topic = participant.topic(dds::TopicType<T>::descriptor(), binding->topic, error);
  return topic < 0 ? topic : participant.reader(topic, settings.profile(*binding), error);
}

// Takes every valid sample waiting on `reader`, oldest first.
template <typename T, typename F>
void take_samples(dds_entity_t reader, F&& use) {
  for (;;) {
    T sample{};
    void* samples[1] = {&sample};
    dds_sample_info_t info{};
    if (dds_take(reader, samples, &info, 1, 1) != 1) return;
    if (info.valid_data) use(sample);
  }
}

}  // namespace

std::optional<contracts::Mode> mode_from_name(const std::string& name) {
  for (int m = 0; m < contracts::kModeCount; ++m) {
    const auto mode = static_cast<contracts::Mode>(m);
    if (name == contracts::to_string(mode)) return mode;
  }
  return std::nullopt;
}

std::optional<ModeTransitionText> parse_mode_event(const std::string& text) {
  constexpr std::string_view kPrefix = "mode ";
  constexpr std::string_view kArrow = " -> ";
  if (text.rfind(kPrefix, 0) != 0) return std::nullopt;
  const std::size_t arrow = text.find(kArrow, kPrefix.size());
  if (arrow == std::string::npos) return std::nullopt;
  const std::size_t colon = text.find(':', arrow + kArrow.size());
  const std::size_t to_end = colon == std::string::npos ? text.size() : colon;
  const auto from = mode_from_name(text.substr(kPrefix.size(), arrow - kPrefix.size()));
  const auto to = mode_from_name(text.substr(arrow + kArrow.size(), to_end - arrow - kArrow.size()));
  if (!from || !to) return std::nullopt;
  std::string reason = colon == std::string::npos ? std::string() : text.substr(colon + 1);
  if (!reason.empty() && reason.front() == ' ') reason.erase(0, 1);
  return ModeTransitionText{*from, *to, reason};
}

ExternalModes::ExternalModes() = default;
ExternalModes::~ExternalModes() = default;

bool ExternalModes::open(const dds::DdsSettings& settings, std::string& error) {
  auto opened = dds::Participant::open(settings, "hil");
  if (!opened.participant) {
    error = opened.error;
    return false;
  }
  participant_ = std::move(opened.participant);
  events_ = open_mode_reader<hitch_msg_Event>(*participant_, settings, "monitor.events", error);
  if (events_ < 0) return false;
  status_ = open_mode_reader<hitch_msg_SupervisorStatus>(*participant_, settings, "monitor.status", error);
  return status_ >= 0;
}

void ExternalModes::poll(double t_s, std::vector<ModeChange>& modes) {
  if (!participant_) return;
  take_samples<hitch_msg_Event>(events_, [&](const hitch_msg_Event& e) {
    if (bounded_text(e.source) != "supervisor") return;
    const auto transition = parse_mode_event(bounded_text(e.text));
    if (!transition || transition->from == transition->to) return;  // not a transition, or refused
    heard_ = events_heard_ = true;
    if (last_from_status_ && transition->to == mode_ && !modes.empty()) {
      modes.back().reason = transition->reason;  // the status told first; the event says why
    } else {
      modes.push_back({t_s, contracts::to_string(transition->to), transition->reason});
    }
    last_from_status_ = false;
    mode_ = transition->to;
  });
  take_samples<hitch_msg_SupervisorStatus>(status_, [&](const hitch_msg_SupervisorStatus& s) {
    // Once events come the timeline is theirs: a status is published periodically and may
    // still carry the mode before the newest event's transition.
    if (events_heard_ || s.source != hitch_msg_SUPERVISOR_GRAPH) return;
    const auto mode = mode_from_name(bounded_text(s.mode));
    if (!mode) return;
    heard_ = true;
    if (*mode == mode_) return;
    // The vehicle changed mode before this HIL listened, or the transition's event is on its
    // way (it then gives this change its reason).
    modes.push_back({t_s, contracts::to_string(*mode), "published supervisor status"});
    last_from_status_ = true;
    mode_ = *mode;
  });
}

}  // namespace hitch::hil
