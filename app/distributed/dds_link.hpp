#pragma once
// The DDS side of the two processes: one participant and one DdsBridge per process, a writer
// for what it sends and a reader for what it receives (tractor: TrailerRequest out, TrailerPlan
// in; trailer: the reverse). The real-time thread only pushes into and pops from the bridge's
// lock-free queues; the bridge's threads do every DDS call.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "framework/dds/dds_bridge.hpp"
#include "framework/dds/qos_profile.hpp"

namespace hitch::distributed {

// Where the two processes meet. From a deployment file (`--dds FILE`): its dds.domain_id and
// dds.partition, and, when bound, the topic and QoS of the publish ports `distributed.request`
// (tractor) and `distributed.trailer_plan` (trailer). Unbound ports keep these defaults.
struct LinkSettings {
  std::uint32_t domain_id = 0;
  std::string partition = "hitch-distributed";
  std::string security_dir;  // dds.security_dir: the tractor and trailer identities under it
  std::string request_topic = dds::TopicType<hitch_msg_TrailerRequest>::kName;
  std::string plan_topic = dds::TopicType<hitch_msg_TrailerPlan>::kName;
  // Reliable, the newest few: a plan is only worth having for the sample it was made for.
  dds::QosProfile request_qos{dds::Reliability::reliable, dds::HistoryKind::keep_last, 4};
  dds::QosProfile plan_qos{dds::Reliability::reliable, dds::HistoryKind::keep_last, 4};
};

std::optional<LinkSettings> load_link_settings(const std::string& deployment_path, std::string& error);

template <class Out, class In>
class Link {
 public:
  // `role`: the DDS Security identity ("tractor", "trailer") when a security directory is set.
  static std::unique_ptr<Link> open(const LinkSettings& settings, const std::string& role, const std::string& out_topic,
                                    const dds::QosProfile& out_qos, const std::string& in_topic,
                                    const dds::QosProfile& in_qos, std::string& error) {
    dds::DdsSettings participant_settings;
    participant_settings.domain_id = settings.domain_id;
    participant_settings.partition = settings.partition;
    participant_settings.security_dir = settings.security_dir;
    auto opened = dds::Participant::open(participant_settings, role);
    if (!opened.participant) {
      error = opened.error;
      return nullptr;
    }
    std::unique_ptr<Link> link(new Link(std::move(opened.participant)));
    link->publisher_ = link->bridge_.template add_publisher<Out>(out_topic, out_qos, kQueueCapacity, error);
    if (link->publisher_ == nullptr) return nullptr;
    link->subscriber_ = link->bridge_.template add_subscriber<In>(in_topic, in_qos, kQueueCapacity, error);
    if (link->subscriber_ == nullptr) return nullptr;
    if (!link->bridge_.start(error)) return nullptr;
    return link;
  }

  // Real-time side.
  bool publish(const Out& sample) noexcept { return publisher_->publish(sample); }
  bool try_take(In& out) noexcept { return subscriber_->try_take(out); }

  // Start-up only: true once the peer's reader and writer are both matched.
  bool peer_matched() const noexcept {
    dds_publication_matched_status_t publication{};
    dds_subscription_matched_status_t subscription{};
    return dds_get_publication_matched_status(publisher_->entity(), &publication) == DDS_RETCODE_OK &&
           dds_get_subscription_matched_status(subscriber_->entity(), &subscription) == DDS_RETCODE_OK &&
           publication.current_count > 0 && subscription.current_count > 0;
  }
  // After open: the bridge's threads under SCHED_FIFO (below the real-time thread's priority).
  std::vector<std::string> set_bridge_fifo_priority(int priority) { return bridge_.set_fifo_priority(priority); }
  const dds::EndpointCounts& sent() const noexcept { return publisher_->counts(); }
  const dds::EndpointCounts& received() const noexcept { return subscriber_->counts(); }

 private:
  static constexpr std::size_t kQueueCapacity = 8;
  explicit Link(std::unique_ptr<dds::Participant> participant)
      : participant_(std::move(participant)), bridge_(*participant_, std::chrono::microseconds(1000)) {}

  std::unique_ptr<dds::Participant> participant_;
  dds::DdsBridge bridge_;
  dds::BridgePublisher<Out>* publisher_ = nullptr;
  dds::BridgeSubscriber<In>* subscriber_ = nullptr;
};

using TractorLink = Link<hitch_msg_TrailerRequest, hitch_msg_TrailerPlan>;
using TrailerLink = Link<hitch_msg_TrailerPlan, hitch_msg_TrailerRequest>;

std::unique_ptr<TractorLink> open_tractor_link(const LinkSettings& settings, std::string& error);
std::unique_ptr<TrailerLink> open_trailer_link(const LinkSettings& settings, std::string& error);

}  // namespace hitch::distributed
