#include "framework/dds/participant.hpp"

#include <cstdlib>

#include "framework/dds/loopback_config.hpp"

namespace hitch::dds {

const char* loopback_config_xml() noexcept { return kLoopbackConfigXml; }

bool user_config_selected() noexcept {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  return uri != nullptr && uri[0] != '\0';
}

std::string dds_error(const std::string& what, dds_return_t rc) { return what + ": " + dds_strretcode(rc); }

ParticipantOpenResult Participant::open(std::uint32_t domain_id, std::string partition) {
  ParticipantOpenResult result;
  if (domain_id > 230) {
    result.error = "DDS: domain id " + std::to_string(domain_id) + " is outside 0..230";
    return result;
  }
  // Without CYCLONEDDS_URI the domain gets the loopback configuration explicitly, rather
  // than through setenv (not thread-safe once Cyclone's threads run). A domain that already
  // exists in this process keeps the configuration it was created with.
  dds_entity_t domain = 0;
  if (!user_config_selected()) {
    domain = dds_create_domain(domain_id, kLoopbackConfigXml);
    if (domain == DDS_RETCODE_PRECONDITION_NOT_MET) {
      domain = 0;
    } else if (domain < 0) {
      result.error = dds_error("DDS: create domain " + std::to_string(domain_id) + " with the loopback configuration", domain);
      return result;
    }
  }
  const dds_entity_t participant = dds_create_participant(domain_id, nullptr, nullptr);
  if (participant < 0) {
    if (domain > 0) dds_delete(domain);
    result.error = dds_error("DDS: create participant on domain " + std::to_string(domain_id), participant);
    return result;
  }
  result.participant.reset(new Participant(domain, participant, std::move(partition)));
  return result;
}

Participant::~Participant() {
  dds_delete(participant_);
  if (domain_ > 0) dds_delete(domain_);
}

dds_entity_t Participant::topic(const dds_topic_descriptor_t& descriptor, const std::string& name, std::string& error) {
  const dds_entity_t topic = dds_create_topic(participant_, &descriptor, name.c_str(), nullptr, nullptr);
  if (topic < 0) error = dds_error("DDS: create topic " + name, topic);
  return topic;
}

dds_entity_t Participant::writer(dds_entity_t topic, const QosProfile& profile, std::string& error) {
  dds_qos_t* qos = make_qos(profile, partition_);
  const dds_entity_t writer = dds_create_writer(participant_, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (writer < 0) error = dds_error("DDS: create writer", writer);
  return writer;
}

dds_entity_t Participant::reader(dds_entity_t topic, const QosProfile& profile, std::string& error,
                                 const dds_listener_t* listener) {
  dds_qos_t* qos = make_qos(profile, partition_);
  const dds_entity_t reader = dds_create_reader(participant_, topic, qos, listener);
  dds_delete_qos(qos);
  if (reader < 0) error = dds_error("DDS: create reader", reader);
  return reader;
}

bool Participant::assert_liveliness() noexcept { return dds_assert_liveliness(participant_) == DDS_RETCODE_OK; }

}  // namespace hitch::dds
