#include "framework/dds/writer_identity.hpp"

#include <cstring>

namespace hitch::dds {

std::string operator_partition(const std::string& partition, const std::string& name) {
  return partition + ".operator." + name;
}

std::optional<std::string> writer_operator(dds_entity_t reader, dds_instance_handle_t publication,
                                           const std::string& partition) {
  dds_builtintopic_endpoint_t* writer = dds_get_matched_publication_data(reader, publication);
  if (writer == nullptr) return std::nullopt;
  std::optional<std::string> name;
  uint32_t count = 0;
  char** partitions = nullptr;
  const std::string prefix = operator_partition(partition, "");
  if (writer->qos != nullptr && dds_qget_partition(writer->qos, &count, &partitions)) {
    for (uint32_t i = 0; i < count; ++i) {
      const std::string each = partitions[i];
      if (!name && each.size() > prefix.size() && each.compare(0, prefix.size(), prefix) == 0) name = each.substr(prefix.size());
      dds_free(partitions[i]);
    }
    dds_free(partitions);
  }
  dds_builtintopic_free_endpoint(writer);
  return name;
}

std::string operator_subject(const std::string& name, const std::string& own_subject) {
  const auto comma = own_subject.find(",O=");
  const std::string organisation = comma == std::string::npos ? std::string() : own_subject.substr(comma + 1);
  return "CN=" + name + ",OU=operator" + (organisation.empty() ? "" : "," + organisation);
}

OperatorWriter check_operator_writer(dds_entity_t reader, dds_instance_handle_t publication, const std::string& partition,
                                     const std::string& own_subject, const char* claimed, std::size_t claimed_size) {
  OperatorWriter out;
  if (own_subject.empty()) return out;
  const auto writer = writer_operator(reader, publication, partition);
  if (!writer) {
    out.refusal = "not_an_operator: the writer is in no operator partition";
    return out;
  }
  out.subject = operator_subject(*writer, own_subject);
  if (*writer != std::string(claimed, strnlen(claimed, claimed_size))) out.refusal = "operator_mismatch: the certificate is " + out.subject;
  return out;
}

}  // namespace hitch::dds
