#include "app/operator/command_sender.hpp"

#include <algorithm>
#include <cstring>
#include <string_view>
#include <thread>

#include <fmt/core.h>

#include "framework/dds/participant.hpp"
#include "framework/dds/topics.hpp"
#include "framework/dds/writer_identity.hpp"
#include "framework/runtime/clock.hpp"

namespace hitch::operator_io {

bool parse_command_kind(const std::string& word, hitch_msg_OperatorCommandKind& kind) noexcept {
  if (word == "engage") kind = hitch_msg_COMMAND_ENGAGE;
  else if (word == "resume") kind = hitch_msg_COMMAND_RESUME;
  else if (word == "ack") kind = hitch_msg_COMMAND_ACKNOWLEDGE;
  else if (word == "stop") kind = hitch_msg_COMMAND_STOP;
  else if (word == "mode") kind = hitch_msg_COMMAND_REQUEST_MODE;
  else return false;
  return true;
}

CommandOutcome send_operator_command(const dds::DdsSettings& settings, const CommandKey& key, const CommandRequest& request) {
  CommandOutcome outcome;
  std::string error;
  const auto* command_port = settings.find_publish("operator.command");
  const auto* event_port = settings.find_subscribe("operator.events");
  if (command_port == nullptr || event_port == nullptr) {
    outcome.text = "the dds section must publish operator.command and subscribe operator.events";
    return outcome;
  }
  // An operator is a person: the identity operator-<id> of the vehicle's security directory.
  auto opened = dds::Participant::open(settings, "operator-" + request.operator_id);
  if (!opened.participant) {
    outcome.text = opened.error;
    return outcome;
  }
  dds::Participant& participant = *opened.participant;
  const dds_entity_t command_topic =
      participant.topic(dds::TopicType<hitch_msg_OperatorCommand>::descriptor(), command_port->topic, error);
  const dds_entity_t event_topic = participant.topic(dds::TopicType<hitch_msg_Event>::descriptor(), event_port->topic, error);
  // With DDS Security the writer is also in the operator's own partition, which only this
  // operator's permissions grant: the supervisors learn from it who wrote the command.
  const dds_entity_t writer =
      command_topic < 0 ? -1
      : participant.subject().empty()
          ? participant.writer(command_topic, settings.profile(*command_port), error)
          : participant.writer(command_topic, settings.profile(*command_port),
                               dds::operator_partition(settings.partition, request.operator_id), error);
  const dds_entity_t reader = event_topic < 0 ? -1 : participant.reader(event_topic, settings.profile(*event_port), error);
  if (writer < 0 || reader < 0) {
    outcome.text = error;
    return outcome;
  }
  const std::int64_t deadline_ns = rt::MonotonicClock{}.now_ns() + static_cast<std::int64_t>(request.timeout_s * 1e9);
  dds_set_status_mask(writer, DDS_PUBLICATION_MATCHED_STATUS);
  dds_publication_matched_status_t matched{};
  while (dds_get_publication_matched_status(writer, &matched) == DDS_RETCODE_OK && matched.current_count == 0) {
    if (rt::MonotonicClock{}.now_ns() > deadline_ns) {
      outcome.result = CommandOutcome::Result::kNoSupervisor;
      outcome.text = "no supervisor subscribed to " + command_port->topic + " in partition " + settings.partition;
      return outcome;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // Several processes may take commands (the vehicle graph and the standby supervisor), and DDS
  // matches them one by one; a reader matched after the write never gets the command (volatile
  // durability, so that a late-starting process does not act on old commands). DDS has no "end
  // of discovery": wait until no new reader has matched for kSettleNs (on loopback both are
  // matched within a few ms of each other) before writing.
  constexpr std::int64_t kSettleNs = 200'000'000;
  std::uint32_t readers = matched.current_count;
  std::int64_t settled_from_ns = rt::MonotonicClock{}.now_ns();
  while (rt::MonotonicClock{}.now_ns() - settled_from_ns < kSettleNs && rt::MonotonicClock{}.now_ns() < deadline_ns) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (dds_get_publication_matched_status(writer, &matched) == DDS_RETCODE_OK && matched.current_count != readers) {
      readers = matched.current_count;
      settled_from_ns = rt::MonotonicClock{}.now_ns();
    }
  }
  // The event reader must be matched too, or the verdict could pass before it listens.
  dds_set_status_mask(reader, DDS_SUBSCRIPTION_MATCHED_STATUS);
  dds_subscription_matched_status_t subscribed{};
  while (dds_get_subscription_matched_status(reader, &subscribed) == DDS_RETCODE_OK && subscribed.current_count == 0 &&
         rt::MonotonicClock{}.now_ns() < deadline_ns) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  hitch_msg_OperatorCommand command{};
  dds::copy_bounded(command.operator_id, request.operator_id.c_str());
  command.issued_unix_ns = unix_time_ns();
  command.sequence_number = static_cast<std::uint64_t>(command.issued_unix_ns);
  command.kind = request.kind;
  dds::copy_bounded(command.mode, request.mode.c_str());
  sign_command(key, command);
  outcome.sequence_number = command.sequence_number;
  const dds_return_t written = dds_write(writer, &command);
  if (written != DDS_RETCODE_OK) {
    outcome.text = dds::dds_error("DDS: write operator command", written);
    return outcome;
  }
  // Every process that takes commands answers (the graph and the standby supervisor). Collect
  // the verdicts until each matched reader has answered, or kVerdictGraceNs after the first (a
  // reader that never answers must not hold the tool for the whole timeout): accepted only when
  // every verdict is, one line per verdict, "source: text".
  constexpr std::int64_t kVerdictGraceNs = 300'000'000;
  const std::string marker = fmt::format("#{} ", command.sequence_number);
  std::uint32_t verdicts = 0;
  bool all_accepted = true;
  std::int64_t grace_end_ns = deadline_ns;
  while (rt::MonotonicClock{}.now_ns() < grace_end_ns && (verdicts == 0 || verdicts < readers)) {
    hitch_msg_Event event{};
    void* samples[1] = {&event};
    dds_sample_info_t info{};
    if (dds_take(reader, samples, &info, 1, 1) == 1) {
      event.text[sizeof(event.text) - 1] = '\0';
      event.source[sizeof(event.source) - 1] = '\0';
      const std::string_view text(event.text);
      if (!info.valid_data || text.find(marker) == std::string_view::npos) continue;
      if (verdicts++ == 0) grace_end_ns = std::min(deadline_ns, rt::MonotonicClock{}.now_ns() + kVerdictGraceNs);
      all_accepted = all_accepted && text.find(" accepted") != std::string_view::npos;
      if (!outcome.text.empty()) outcome.text.push_back('\n');
      outcome.text.append(event.source).append(": ").append(event.text);
      continue;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (verdicts > 0) {
    outcome.result = all_accepted ? CommandOutcome::Result::kAccepted : CommandOutcome::Result::kRefused;
    return outcome;
  }
  outcome.result = CommandOutcome::Result::kNoVerdict;
  outcome.text = "the supervisor gave no verdict within the timeout";
  return outcome;
}

}  // namespace hitch::operator_io
