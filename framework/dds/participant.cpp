#include "framework/dds/participant.hpp"

#include <cstdio>
#include <cstdlib>
#include <climits>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "framework/dds/loopback_config.hpp"
#include "framework/dds/security/cyclone_security_config.hpp"
#include "framework/dds/security/identity.hpp"

namespace hitch::dds {

const char* loopback_config_xml() noexcept { return kLoopbackConfigXml; }

bool user_config_selected() noexcept {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  return uri != nullptr && uri[0] != '\0';
}

std::string dds_error(const std::string& what, dds_return_t rc) { return what + ": " + dds_strretcode(rc); }

namespace {

// The configuration text CYCLONEDDS_URI names: inline XML, a file: URI or a path.
bool user_config_text(std::string& text, std::string& error) {
  std::string uri = std::getenv("CYCLONEDDS_URI");
  if (uri.find('<') != std::string::npos) {
    text = uri;
    return true;
  }
  if (uri.rfind("file://", 0) == 0) uri = uri.substr(7);
  std::ifstream in(uri);
  if (!in) {
    error = "CYCLONEDDS_URI " + uri + ": cannot be read: " + std::strerror(errno);
    return false;
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  text = buffer.str();
  return true;
}

// The identity each domain of this process was created with by Participant::open: a second
// participant on the domain must use the same, or it would share the first one's security.
std::mutex g_domains_mutex;
std::map<std::uint32_t, std::string>& domain_identities() {
  static std::map<std::uint32_t, std::string> identities;
  return identities;
}

void warn_unsecured_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    std::string text;
    std::string error;
    if (!user_config_selected() || !user_config_text(text, error)) return;
    if (text.find("name=\"lo\"") != std::string::npos) return;
    std::fprintf(stderr,
                 "hitch: warning: DDS Security is off and CYCLONEDDS_URI chooses an interface that is not loopback: "
                 "anyone on that network can read and write every topic (set dds.security_dir; docs/security.md)\n");
  });
}

}  // namespace

std::string identity_directory(const DdsSettings& settings, const std::string& role) {
  if (!settings.security_dir.empty()) return settings.security_dir + "/" + role;
  const char* dir = std::getenv("HITCH_DDS_SECURITY_DIR");
  if (dir != nullptr && dir[0] != '\0') return std::string(dir) + "/" + role;
  return {};
}

ParticipantOpenResult Participant::open(const DdsSettings& settings, const std::string& role) {
  const std::string identity = identity_directory(settings, role);
  if (identity.empty()) warn_unsecured_once();
  return open(settings.domain_id, settings.partition, identity);
}

ParticipantOpenResult Participant::open(std::uint32_t domain_id, std::string partition, const std::string& identity_dir) {
  ParticipantOpenResult result;
  if (domain_id > 230) {
    result.error = "DDS: domain id " + std::to_string(domain_id) + " is outside 0..230";
    return result;
  }
  std::string config;
  std::string subject;
  std::string identity_key;  // the resolved identity directory, "" without security
  if (!identity_dir.empty()) {
    char resolved[PATH_MAX];
    const std::string absolute = ::realpath(identity_dir.c_str(), resolved) != nullptr ? resolved : identity_dir;
    std::string error;
    const auto identity = security::verify_identity(absolute, error);
    if (!identity) {
      result.error = "DDS Security: " + error;
      return result;
    }
    std::string base = kLoopbackConfigXml;
    if (user_config_selected() && !user_config_text(base, error)) {
      result.error = "DDS Security: " + error;
      return result;
    }
    const auto secured = security::with_security(base, identity->files);
    if (!secured) {
      result.error = "DDS Security: the Cyclone configuration (" +
                     std::string(user_config_selected() ? "CYCLONEDDS_URI" : kLoopbackConfigPath) +
                     ") already has a <Security> element or no <Domain>; leave security to dds.security_dir";
      return result;
    }
    config = *secured;
    subject = identity->subject;
    identity_key = absolute;
  } else if (!user_config_selected()) {
    // Without CYCLONEDDS_URI the domain gets the loopback configuration explicitly, rather
    // than through setenv (not thread-safe once Cyclone's threads run).
    config = kLoopbackConfigXml;
  }
  // A domain that already exists in this process keeps the configuration it was created with.
  dds_entity_t domain = 0;
  if (!config.empty()) {
    std::lock_guard<std::mutex> lock(g_domains_mutex);
    domain = dds_create_domain(domain_id, config.c_str());
    if (domain == DDS_RETCODE_PRECONDITION_NOT_MET) {
      domain = 0;
      const auto known = domain_identities().find(domain_id);
      const std::string existing = known == domain_identities().end() ? std::string() : known->second;
      if (existing != identity_key) {
        result.error = "DDS Security: domain " + std::to_string(domain_id) + " already exists in this process with " +
                       (existing.empty() ? std::string("no identity") : "identity " + existing) + ", not " +
                       (identity_key.empty() ? std::string("none") : identity_key);
        return result;
      }
    } else if (domain < 0) {
      result.error = dds_error("DDS: create domain " + std::to_string(domain_id) +
                                   (identity_key.empty() ? " with the loopback configuration" : " with the identity " + identity_key),
                               domain);
      return result;
    } else {
      domain_identities()[domain_id] = identity_key;
    }
  }
  const dds_entity_t participant = dds_create_participant(domain_id, nullptr, nullptr);
  if (participant < 0) {
    if (domain > 0) {
      dds_delete(domain);
      std::lock_guard<std::mutex> lock(g_domains_mutex);
      domain_identities().erase(domain_id);
    }
    result.error = dds_error("DDS: create participant on domain " + std::to_string(domain_id) +
                                 (identity_key.empty() ? "" : " (Cyclone's security plugins refused the identity " + identity_key + ")"),
                             participant);
    return result;
  }
  result.participant.reset(new Participant(domain, participant, std::move(partition)));
  result.participant->subject_ = subject;
  result.participant->domain_id_ = domain_id;
  return result;
}

Participant::~Participant() {
  dds_delete(participant_);
  if (domain_ > 0) {
    dds_delete(domain_);
    std::lock_guard<std::mutex> lock(g_domains_mutex);
    domain_identities().erase(domain_id_);
  }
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

dds_entity_t Participant::writer(dds_entity_t topic, const QosProfile& profile, const std::string& also_partition,
                                 std::string& error) {
  dds_qos_t* qos = make_qos(profile, partition_);
  const char* partitions[2] = {partition_.c_str(), also_partition.c_str()};
  dds_qset_partition(qos, 2, partitions);
  const dds_entity_t writer = dds_create_writer(participant_, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (writer < 0) error = dds_error("DDS: create writer in partition " + also_partition, writer);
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
