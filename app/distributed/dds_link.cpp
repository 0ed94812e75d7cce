#include "app/distributed/dds_link.hpp"

#include "framework/dds/dds_settings.hpp"

namespace hitch::distributed {

std::optional<LinkSettings> load_link_settings(const std::string& path, std::string& error) {
  const auto dds_settings = dds::load_dds_settings(path, error);
  if (!dds_settings) return std::nullopt;
  LinkSettings settings;
  settings.domain_id = dds_settings->domain_id;
  settings.partition = dds_settings->partition;
  settings.security_dir = dds_settings->security_dir;
  if (const dds::PortBinding* request = dds_settings->find_publish("distributed.request")) {
    settings.request_topic = request->topic;
    settings.request_qos = dds_settings->profile(*request);
  }
  if (const dds::PortBinding* plan = dds_settings->find_publish("distributed.trailer_plan")) {
    settings.plan_topic = plan->topic;
    settings.plan_qos = dds_settings->profile(*plan);
  }
  return settings;
}

std::unique_ptr<TractorLink> open_tractor_link(const LinkSettings& s, std::string& error) {
  return TractorLink::open(s, "tractor", s.request_topic, s.request_qos, s.plan_topic, s.plan_qos, error);
}

std::unique_ptr<TrailerLink> open_trailer_link(const LinkSettings& s, std::string& error) {
  return TrailerLink::open(s, "trailer", s.plan_topic, s.plan_qos, s.request_topic, s.request_qos, error);
}

}  // namespace hitch::distributed
