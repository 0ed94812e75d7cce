#include "framework/dds/qos_profile.hpp"

#include <cmath>
#include <set>

namespace hitch::dds {

namespace {

dds_duration_t to_duration(double seconds) {
  return seconds > 0 ? static_cast<dds_duration_t>(std::llround(seconds * 1e9)) : DDS_INFINITY;
}

bool read_seconds(const YAML::Node& node, const std::string& where, double max_s, double& out, std::string& error) {
  double value = 0;
  if (!YAML::convert<double>::decode(node, value) || !std::isfinite(value) || value < 0 || value > max_s) {
    error = where + ": must be a number of seconds in [0, " + std::to_string(static_cast<int>(max_s)) + "]";
    return false;
  }
  out = value;
  return true;
}

bool read_choice(const YAML::Node& node, const std::string& where, std::initializer_list<const char*> choices,
                 int& index, std::string& error) {
  if (node.IsScalar()) {
    int i = 0;
    for (const char* choice : choices) {
      if (node.Scalar() == choice) {
        index = i;
        return true;
      }
      ++i;
    }
  }
  error = where + ": must be one of";
  for (const char* choice : choices) error += std::string(" ") + choice;
  return false;
}

}  // namespace

dds_qos_t* make_qos(const QosProfile& profile, const std::string& partition) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, profile.reliability == Reliability::reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_history(qos, profile.history == HistoryKind::keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST,
                   profile.history_depth);
  dds_qset_durability(qos, profile.durability == Durability::transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL
                                                                               : DDS_DURABILITY_VOLATILE);
  dds_qset_deadline(qos, to_duration(profile.deadline_s));
  const dds_liveliness_kind_t kind = profile.liveliness == LivelinessKind::automatic ? DDS_LIVELINESS_AUTOMATIC
                                     : profile.liveliness == LivelinessKind::manual_by_participant
                                         ? DDS_LIVELINESS_MANUAL_BY_PARTICIPANT
                                         : DDS_LIVELINESS_MANUAL_BY_TOPIC;
  dds_qset_liveliness(qos, kind, to_duration(profile.lease_s));
  dds_qset_lifespan(qos, to_duration(profile.lifespan_s));
  if (!partition.empty()) dds_qset_partition1(qos, partition.c_str());
  return qos;
}

bool parse_qos_profile(const YAML::Node& node, const std::string& name, QosProfile& out, std::string& error) {
  const std::string where = "qos." + name;
  if (!node.IsMap()) {
    error = where + ": must be a map";
    return false;
  }
  static const std::set<std::string> known = {"reliability", "history", "depth", "durability",
                                              "deadline_s", "liveliness", "lease_s", "lifespan_s"};
  QosProfile profile;
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    if (known.count(key) == 0) {
      error = where + "." + key + ": unknown key";
      return false;
    }
  }
  int choice = 0;
  if (node["reliability"]) {
    if (!read_choice(node["reliability"], where + ".reliability", {"best_effort", "reliable"}, choice, error)) return false;
    profile.reliability = static_cast<Reliability>(choice);
  }
  if (node["history"]) {
    if (!read_choice(node["history"], where + ".history", {"keep_last", "keep_all"}, choice, error)) return false;
    profile.history = static_cast<HistoryKind>(choice);
  }
  if (node["depth"]) {
    int depth = 0;
    if (!YAML::convert<int>::decode(node["depth"], depth) || depth < 1 || depth > 10000) {
      error = where + ".depth: must be an integer in [1, 10000]";
      return false;
    }
    profile.history_depth = depth;
  }
  if (node["durability"]) {
    if (!read_choice(node["durability"], where + ".durability", {"volatile", "transient_local"}, choice, error)) return false;
    profile.durability = static_cast<Durability>(choice);
  }
  if (node["liveliness"]) {
    if (!read_choice(node["liveliness"], where + ".liveliness", {"automatic", "manual_by_participant", "manual_by_topic"},
                     choice, error)) {
      return false;
    }
    profile.liveliness = static_cast<LivelinessKind>(choice);
  }
  if (node["deadline_s"] && !read_seconds(node["deadline_s"], where + ".deadline_s", 3600, profile.deadline_s, error)) return false;
  if (node["lease_s"] && !read_seconds(node["lease_s"], where + ".lease_s", 3600, profile.lease_s, error)) return false;
  if (node["lifespan_s"] && !read_seconds(node["lifespan_s"], where + ".lifespan_s", 3600, profile.lifespan_s, error)) return false;
  if (profile.liveliness != LivelinessKind::automatic && profile.lease_s == 0) {
    error = where + ".lease_s: a manual liveliness needs a finite lease";
    return false;
  }
  out = profile;
  return true;
}

}  // namespace hitch::dds
