#pragma once
// The two signed documents of OMG DDS Security's access control, as hitch writes them:
// the vehicle's governance (what is protected and how) and one permissions document per
// identity (which topics it may publish and subscribe, and when). Least privilege: each
// role's grant lists exactly the topics its process uses.
#include <string>
#include <vector>

namespace hitch::dds::security {

// How much protection the governance asks for.
//   kEncrypt: commands, plans and operator commands encrypted (data and metadata), every other
//             topic signed; discovery and liveliness encrypted; RTPS messages signed.
//   kSign:    everything signed, nothing encrypted (for a network that may be read, never written).
enum class Protection { kSign, kEncrypt };
bool parse_protection(const std::string& text, Protection& out) noexcept;
const char* protection_name(Protection protection) noexcept;

// The topics a role may write and read, and in which partitions: the deployment's partition,
// and for an operator's writer also its own "<partition>.operator.<name>"
// (framework/dds/writer_identity.hpp), which no other grant names.
struct TopicGrant {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
  std::vector<std::string> publish_partitions;
  std::vector<std::string> subscribe_partitions;
};

// The process roles of a vehicle: graph, standby, tractor, trailer, monitor, bridge, hil.
const std::vector<std::string>& process_roles();
// The grant of a process role in `partition`.
TopicGrant role_grant(const std::string& role, const std::string& partition);
// The grant of operator `name`: OperatorCommand in its own operator partition.
TopicGrant operator_grant(const std::string& name, const std::string& partition);

// A certificate subject in the form the permissions name it: "CN=name,OU=unit,O=vehicle";
// unit is "process" for a process role and "operator" for a person.
std::string subject_name(const std::string& vehicle, const std::string& unit, const std::string& name);

std::string governance_xml(Protection protection);
// not_before / not_after: UTC "YYYY-MM-DDTHH:MM:SS". An empty grant (revoked) denies all.
std::string permissions_xml(const std::string& identity, const std::string& subject, const std::string& not_before,
                            const std::string& not_after, const TopicGrant& grant);

}  // namespace hitch::dds::security
