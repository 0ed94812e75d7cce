#pragma once
// A DDS domain participant, opened with hitch's loopback configuration unless the user chose
// one with CYCLONEDDS_URI, and the topics, writers and readers created from it. Errors come
// back as text; nothing here throws.
#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <string>

#include "framework/dds/qos_profile.hpp"

namespace hitch::dds {

// The Cyclone XML text used when CYCLONEDDS_URI is unset (framework/dds/cyclonedds-loopback.xml).
const char* loopback_config_xml() noexcept;
// True when the process environment chooses its own configuration.
bool user_config_selected() noexcept;

struct ParticipantOpenResult {
  std::unique_ptr<class Participant> participant;
  std::string error;
};

class Participant {
 public:
  // domain_id 0..230. `partition` scopes every writer and reader made through this object.
  static ParticipantOpenResult open(std::uint32_t domain_id, std::string partition);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const noexcept { return participant_; }
  const std::string& partition() const noexcept { return partition_; }

  // A topic of the given type; the same name twice returns the same topic. Negative on error.
  dds_entity_t topic(const dds_topic_descriptor_t& descriptor, const std::string& name, std::string& error);
  // A writer or reader on `topic` with the profile's QoS, inside this participant's partition.
  // An optional listener is attached at creation so that no status change is missed.
  dds_entity_t writer(dds_entity_t topic, const QosProfile& profile, std::string& error);
  dds_entity_t reader(dds_entity_t topic, const QosProfile& profile, std::string& error,
                      const dds_listener_t* listener = nullptr);

  // For MANUAL_BY_PARTICIPANT liveliness: this process is alive.
  bool assert_liveliness() noexcept;

 private:
  Participant(dds_entity_t domain, dds_entity_t participant, std::string partition) noexcept
      : domain_(domain), participant_(participant), partition_(std::move(partition)) {}
  dds_entity_t domain_;       // 0 when the domain was created elsewhere (CYCLONEDDS_URI)
  dds_entity_t participant_;
  std::string partition_;
};

// "what: <Cyclone's text for rc>".
std::string dds_error(const std::string& what, dds_return_t rc);

}  // namespace hitch::dds
