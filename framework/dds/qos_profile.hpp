#pragma once
// QoS profiles as written in a deployment's `dds` section: reliability, history, durability,
// deadline, liveliness and lifespan, by name, for the bridge's ports to refer to.
#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace hitch::dds {

enum class Reliability : std::uint8_t { best_effort, reliable };
enum class HistoryKind : std::uint8_t { keep_last, keep_all };
enum class Durability : std::uint8_t { volatile_, transient_local };
enum class LivelinessKind : std::uint8_t { automatic, manual_by_participant, manual_by_topic };

struct QosProfile {
  Reliability reliability = Reliability::reliable;
  HistoryKind history = HistoryKind::keep_last;
  std::int32_t history_depth = 1;
  Durability durability = Durability::volatile_;
  double deadline_s = 0;        // 0: no deadline
  LivelinessKind liveliness = LivelinessKind::automatic;
  double lease_s = 0;           // 0: infinite lease
  double lifespan_s = 0;        // 0: samples never expire
};

// A new dds_qos_t the caller deletes (dds_delete_qos), with `partition` set when non-empty.
dds_qos_t* make_qos(const QosProfile& profile, const std::string& partition);

// One profile from a YAML map. Unknown keys and out-of-range values are errors
// ("qos.<name>.<key>: message").
bool parse_qos_profile(const YAML::Node& node, const std::string& name, QosProfile& out, std::string& error);

}  // namespace hitch::dds
