#pragma once
// A DDS domain participant, opened with hitch's loopback configuration unless the user chose
// one with CYCLONEDDS_URI, and the topics, writers and readers created from it. Errors come
// back as text; nothing here throws.
//
// With an identity directory (framework/dds/security/identity.hpp) the configuration gets a
// <Security> element for it: authenticated by the vehicle's identity CA, access controlled by
// its signed governance and permissions. The directory is checked first, so a bad file stops
// the process with its name; no participant is created half-secured.
#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <string>

#include "framework/dds/dds_settings.hpp"
#include "framework/dds/qos_profile.hpp"

namespace hitch::dds {

// The Cyclone XML text used when CYCLONEDDS_URI is unset (framework/dds/cyclonedds-loopback.xml).
const char* loopback_config_xml() noexcept;
// True when the process environment chooses its own configuration.
bool user_config_selected() noexcept;

// The identity directory of `role` ("graph", "standby", "operator-alice"): under the
// deployment's security_dir, else under HITCH_DDS_SECURITY_DIR; empty when neither is set.
std::string identity_directory(const DdsSettings& settings, const std::string& role);

struct ParticipantOpenResult {
  std::unique_ptr<class Participant> participant;
  std::string error;
};

class Participant {
 public:
  // domain_id 0..230. `partition` scopes every writer and reader made through this object.
  // With a non-empty `identity_dir` the participant is secured with that identity or not created.
  static ParticipantOpenResult open(std::uint32_t domain_id, std::string partition, const std::string& identity_dir = {});
  // The deployment's domain and partition, secured with `role`'s identity when the deployment
  // (or the environment) names a security directory. Without one, warns once on stderr when
  // the configuration is not the loopback one.
  static ParticipantOpenResult open(const DdsSettings& settings, const std::string& role);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const noexcept { return participant_; }
  const std::string& partition() const noexcept { return partition_; }
  // The certificate subject this participant authenticates as; empty without security.
  const std::string& subject() const noexcept { return subject_; }

  // A topic of the given type; the same name twice returns the same topic. Negative on error.
  dds_entity_t topic(const dds_topic_descriptor_t& descriptor, const std::string& name, std::string& error);
  // A writer or reader on `topic` with the profile's QoS, inside this participant's partition.
  // An optional listener is attached at creation so that no status change is missed.
  dds_entity_t writer(dds_entity_t topic, const QosProfile& profile, std::string& error);
  // A writer in this participant's partition and in `also_partition` too: an operator's
  // command writer is also in its own operator partition (framework/dds/writer_identity.hpp).
  dds_entity_t writer(dds_entity_t topic, const QosProfile& profile, const std::string& also_partition, std::string& error);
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
  std::string subject_;
  std::uint32_t domain_id_ = 0;
};

// "what: <Cyclone's text for rc>".
std::string dds_error(const std::string& what, dds_return_t rc);

}  // namespace hitch::dds
