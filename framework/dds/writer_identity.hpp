#pragma once
// Who wrote a received sample, as DDS Security vouches for it. Cyclone 0.10's C API gives a
// reader the writer's publication handle (dds_sample_info_t::publication_handle) and, through
// dds_get_matched_publication_data, the writer's QoS; the remote participant's builtin-topic
// QoS carries no certificate (only process name, pid, host and addresses). What the QoS does
// carry is the writer's partitions, and with access control on a writer may be in a partition
// only if its signed permissions grant it. hitch's permissions grant the partition
// "<partition>.operator.<name>" to exactly one identity, CN=<name>,OU=operator: a command
// written there was written by the holder of that certificate.
#include <dds/dds.h>

#include <cstddef>
#include <optional>
#include <string>

namespace hitch::dds {

// "<partition>.operator.<name>".
std::string operator_partition(const std::string& partition, const std::string& name);

// The operator name of the writer of a sample `reader` took (its publication handle), when one
// of the writer's partitions is an operator partition of `partition`; nullopt otherwise
// (unknown writer, or a writer in no operator partition).
std::optional<std::string> writer_operator(dds_entity_t reader, dds_instance_handle_t publication,
                                           const std::string& partition);

// The subject of operator `name` on the vehicle whose own identity is `own_subject`
// ("CN=standby,OU=process,O=tractor-7" gives "CN=name,OU=operator,O=tractor-7").
std::string operator_subject(const std::string& name, const std::string& own_subject);

// Who wrote an operator command, checked against the operator the command names. Every reader
// of OperatorCommand (the standby supervisor, the vehicle graph's gateway) asks this first.
struct OperatorWriter {
  std::string subject;   // the writer's certificate subject; empty without security or when unknown
  std::string refusal;   // empty when the writer is the operator the command names
};
// `own_subject`: the reader's participant's subject (Participant::subject()); empty means
// DDS Security is off, and the writer is not checked (both fields empty). `claimed`: the
// command's operator_id, at most `claimed_size` characters.
OperatorWriter check_operator_writer(dds_entity_t reader, dds_instance_handle_t publication, const std::string& partition,
                                     const std::string& own_subject, const char* claimed, std::size_t claimed_size);

}  // namespace hitch::dds
