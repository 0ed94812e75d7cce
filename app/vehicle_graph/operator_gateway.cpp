#include "app/vehicle_graph/operator_gateway.hpp"

#include <fmt/format.h>

#include "app/vehicle_graph/operator_request.hpp"
#include "framework/dds/topics.hpp"
#include "framework/dds/writer_identity.hpp"
#include "framework/runtime/clock.hpp"

namespace hitch::vehicle_graph {
namespace {

class OperatorCommands final : public rt::Component {
 public:
  explicit OperatorCommands(OperatorGateway& gateway) : gateway_(gateway) {}
  rt::OutputPort<supervisor::OperatorInput> request{*this, "request"};

 protected:
  rt::ReturnCode step(const rt::StepContext&) noexcept override {
    supervisor::OperatorInput merged{};
    bool any = false;
    while (gateway_.try_take(scratch_)) {
      merge_request(merged, scratch_);
      any = true;
    }
    if (any) request.write(merged);
    return rt::ReturnCode::ok;
  }

 private:
  OperatorGateway& gateway_;
  supervisor::OperatorInput scratch_{};
};

}  // namespace

std::unique_ptr<OperatorGateway> OperatorGateway::open(dds::Participant& participant, const dds::DdsSettings& settings,
                                                       std::optional<operator_io::CommandKey> key,
                                                       operator_io::CommandPolicy policy, std::string& error) {
  const dds::PortBinding* in = settings.find_subscribe("graph.operator_command");
  const dds::PortBinding* out = settings.find_publish("graph.events");
  if (in == nullptr || out == nullptr) {
    error = "dds: the graph needs the bindings subscribe graph.operator_command and publish graph.events";
    return nullptr;
  }
  std::unique_ptr<OperatorGateway> g(new OperatorGateway());
  g->participant_ = &participant;
  const dds_entity_t command_topic =
      participant.topic(dds::TopicType<hitch_msg_OperatorCommand>::descriptor(), in->topic, error);
  const dds_entity_t event_topic = participant.topic(dds::TopicType<hitch_msg_Event>::descriptor(), out->topic, error);
  if (command_topic < 0 || event_topic < 0) return nullptr;
  g->reader_ = participant.reader(command_topic, settings.profile(*in), error);
  g->event_writer_ = participant.writer(event_topic, settings.profile(*out), error);
  if (g->reader_ < 0 || g->event_writer_ < 0) return nullptr;
  g->waitset_ = dds_create_waitset(participant.handle());
  g->wake_ = dds_create_guardcondition(participant.handle());
  if (g->waitset_ < 0 || g->wake_ < 0 || dds_set_status_mask(g->reader_, DDS_DATA_AVAILABLE_STATUS) != DDS_RETCODE_OK ||
      dds_waitset_attach(g->waitset_, g->reader_, g->reader_) != DDS_RETCODE_OK ||
      dds_waitset_attach(g->waitset_, g->wake_, g->wake_) != DDS_RETCODE_OK) {
    error = "operator gateway: waitset";
    return nullptr;
  }
  if (key) g->verifier_.emplace(std::move(*key), policy);
  return g;
}

OperatorGateway::~OperatorGateway() {
  stop();
  if (waitset_ > 0) dds_delete(waitset_);
  if (wake_ > 0) dds_delete(wake_);
}

void OperatorGateway::start() {
  if (thread_.joinable()) return;
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this] { run(); });
}

void OperatorGateway::stop() noexcept {
  if (!thread_.joinable()) return;
  running_.store(false, std::memory_order_release);
  dds_set_guardcondition(wake_, true);
  thread_.join();
}

void OperatorGateway::run() noexcept {
  while (running_.load(std::memory_order_acquire)) {
    dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(100));
    for (;;) {
      hitch_msg_OperatorCommand command{};
      void* samples[1] = {&command};
      dds_sample_info_t info{};
      if (dds_take(reader_, samples, &info, 1, 1) != 1) break;
      if (!info.valid_data) continue;
      try {
        handle(command, info.publication_handle);
      } catch (const std::exception&) {
        counts_.refused.fetch_add(1, std::memory_order_relaxed);  // out of memory formatting the verdict
      }
    }
  }
}

void OperatorGateway::handle(hitch_msg_OperatorCommand& command, dds_instance_handle_t publication) {
  using operator_io::CommandVerdict;
  // With DDS Security, who wrote it comes first, as in the standby supervisor: the operator
  // whose certificate's grant allowed the writer's operator partition.
  const dds::OperatorWriter writer = dds::check_operator_writer(reader_, publication, participant_->partition(),
                                                                participant_->subject(), command.operator_id,
                                                                sizeof(command.operator_id));
  const CommandVerdict verdict = !writer.refusal.empty() ? CommandVerdict::kAccepted
                                 : verifier_              ? verifier_->verify(command, operator_io::unix_time_ns())
                                                          : CommandVerdict::kBadTag;
  command.operator_id[sizeof(command.operator_id) - 1] = '\0';
  command.mode[sizeof(command.mode) - 1] = '\0';
  std::string refusal = !writer.refusal.empty()              ? writer.refusal
                        : verdict == CommandVerdict::kAccepted ? ""
                        : verifier_                           ? to_string(verdict)
                                                              : "no key_file configured";
  supervisor::OperatorInput request;
  if (refusal.empty()) refusal = operator_request(command, request);
  if (refusal.empty() && !accepted_.try_push(request)) {
    counts_.queue_full.fetch_add(1, std::memory_order_relaxed);
    refusal = "queue full";
  }
  const bool accepted = refusal.empty();
  (accepted ? counts_.accepted : counts_.refused).fetch_add(1, std::memory_order_relaxed);
  hitch_msg_Event event{};
  event.stamp_ns = rt::MonotonicClock{}.now_ns();
  dds::copy_bounded(event.source, "graph");
  event.severity = accepted ? hitch_msg_EVENT_INFO : hitch_msg_EVENT_WARNING;
  event.code = accepted ? 10 : 11;
  const std::string who =
      writer.subject.empty() ? std::string(command.operator_id) : fmt::format("{} ({})", command.operator_id, writer.subject);
  const std::string text = fmt::format("command {} #{} from {} {}{}", operator_io::kind_name(operator_io::raw_kind(command)),
                                       command.sequence_number, who, accepted ? "accepted" : "refused: ", refusal);
  dds::copy_bounded(event.text, text.c_str());
  dds_write(event_writer_, &event);
}

void register_operator_component(rt::ComponentRegistry& registry, OperatorGateway& gateway) {
  registry.add("operator_commands", [&gateway] { return std::make_unique<OperatorCommands>(gateway); });
}

}  // namespace hitch::vehicle_graph
