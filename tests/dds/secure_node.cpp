// hitch_secure_node: one participant with one identity (or none), for the DDS Security tests.
//   hitch_secure_node IDENTITY_DIR|- DOMAIN PARTITION write TOPIC SECONDS HZ [OPERATOR]
//       writes ControlCommand samples on TOPIC at HZ, also in OPERATOR's operator partition
//       when given; prints "matched N" (readers seen)
//   hitch_secure_node IDENTITY_DIR|- DOMAIN PARTITION read TOPIC SECONDS
//       prints "read N" (samples taken) and "operators A,B," (the operators their writers
//       are in the partitions of, framework/dds/writer_identity.hpp) after SECONDS
// Exit: 0 done, 2 the participant could not be opened (the error names the file),
// 3 the writer or reader was refused (Cyclone's access control).
#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "framework/dds/participant.hpp"
#include "framework/dds/topics.hpp"
#include "framework/dds/writer_identity.hpp"

namespace {

using namespace hitch;

std::int64_t monotonic_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1000000000 + now.tv_nsec;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 7) {
    std::fprintf(stderr, "usage: hitch_secure_node IDENTITY_DIR|- DOMAIN PARTITION write|read TOPIC SECONDS [HZ]\n");
    return 2;
  }
  const std::string identity = argv[1][0] == '-' ? std::string() : argv[1];
  const auto domain = static_cast<std::uint32_t>(std::atoi(argv[2]));
  const std::string mode = argv[4];
  const std::string topic_name = argv[5];
  const double seconds = std::atof(argv[6]);
  const double hz = argc > 7 ? std::atof(argv[7]) : 50.0;
  const std::string as_operator = argc > 8 ? argv[8] : "";
  auto opened = dds::Participant::open(domain, argv[3], identity);
  if (!opened.participant) {
    std::fprintf(stderr, "%s\n", opened.error.c_str());
    return 2;
  }
  dds::Participant& participant = *opened.participant;
  std::string error;
  const dds_entity_t topic = participant.topic(dds::TopicType<hitch_msg_ControlCommand>::descriptor(), topic_name, error);
  if (topic < 0) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 3;
  }
  // The controller's offer (deadline 250 ms, lease 300 ms): a writer the standby's reader
  // would match on QoS alone, so only DDS Security keeps a spoofer out.
  dds::QosProfile profile;
  if (mode == "write") {
    profile.deadline_s = 0.25;
    profile.lease_s = 0.3;
  }
  const std::int64_t end = monotonic_ns() + static_cast<std::int64_t>(seconds * 1e9);
  if (mode == "write") {
    const dds_entity_t writer =
        as_operator.empty() ? participant.writer(topic, profile, error)
                            : participant.writer(topic, profile, dds::operator_partition(argv[3], as_operator), error);
    if (writer < 0) {
      std::printf("writer refused: %s\n", error.c_str());
      return 3;
    }
    hitch_msg_ControlCommand sample{};
    std::uint32_t matched = 0;
    while (monotonic_ns() < end) {
      sample.sample++;
      dds_write(writer, &sample);
      dds_publication_matched_status_t status{};
      if (dds_get_publication_matched_status(writer, &status) == DDS_RETCODE_OK && status.current_count > matched) {
        matched = status.current_count;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(1e6 / hz)));
    }
    std::printf("matched %u\n", matched);
    return 0;
  }
  const dds_entity_t reader = participant.reader(topic, profile, error);
  if (reader < 0) {
    std::printf("reader refused: %s\n", error.c_str());
    return 3;
  }
  long count = 0;
  std::string operators;
  while (monotonic_ns() < end) {
    hitch_msg_ControlCommand sample{};
    void* samples[1] = {&sample};
    dds_sample_info_t info{};
    while (dds_take(reader, samples, &info, 1, 1) > 0) {
      if (!info.valid_data) continue;
      ++count;
      const auto name = dds::writer_operator(reader, info.publication_handle, argv[3]);
      if (name && operators.find(*name + ",") == std::string::npos) operators += *name + ",";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::printf("read %ld\noperators %s\n", count, operators.c_str());
  return 0;
}
