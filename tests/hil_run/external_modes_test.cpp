// An external vehicle's modes as the real-time HIL records them (hil/run/external_modes.hpp):
// the event text parsed into transitions, and over Cyclone DDS in this process the graph
// supervisor's status and events, published as a vehicle publishes them, turned into the
// summary's mode timeline.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "framework/dds/participant.hpp"
#include "framework/dds/topics.hpp"
#include "hil/run/external_modes.hpp"

namespace hitch::hil {
namespace {

using contracts::Mode;
using namespace std::chrono_literals;

TEST(ExternalModesTest, ParsesTheSupervisorsModeEventText) {
  const auto t = parse_mode_event("mode COOPERATIVE -> DECENTRALIZED: gps_lost tractor (gps_fix_age)");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->from, Mode::kCooperative);
  EXPECT_EQ(t->to, Mode::kDecentralized);
  EXPECT_EQ(t->reason, "gps_lost tractor (gps_fix_age)");
  const auto refused = parse_mode_event("mode SAFE_STOP -> SAFE_STOP: engage refused");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->from, refused->to);
  const auto no_reason = parse_mode_event("mode IDLE -> COOPERATIVE");
  ASSERT_TRUE(no_reason);
  EXPECT_EQ(no_reason->to, Mode::kCooperative);
  EXPECT_EQ(no_reason->reason, "");
  for (const char* text : {"fault_raised gps_lost (gps_fix_age, tractor) value 1 threshold 0.5", "mode", "mode IDLE",
                           "mode IDLE -> FLYING: x", "mode -> STOPPED: x", "", "modeIDLE -> STOPPED"}) {
    EXPECT_FALSE(parse_mode_event(text)) << text;
  }
  EXPECT_EQ(mode_from_name("STOPPED"), Mode::kStopped);
  EXPECT_FALSE(mode_from_name("stopped"));
}

hitch_msg_Event event_sample(const char* source, const char* text) {
  hitch_msg_Event e{};
  dds::copy_bounded(e.source, source);
  dds::copy_bounded(e.text, text);
  e.severity = hitch_msg_EVENT_INFO;
  return e;
}

hitch_msg_SupervisorStatus status_sample(hitch_msg_SupervisorSource source, const char* mode) {
  hitch_msg_SupervisorStatus s{};
  s.source = source;
  dds::copy_bounded(s.mode, mode);
  return s;
}

TEST(ExternalModesTest, RecordsTheVehiclesTimelineFromItsStatusAndEvents) {
  const std::string partition = "hil-modes-" + std::to_string(::getpid());
  const YAML::Node node = YAML::Load(
      "{domain_id: 0, partition: " + partition +
      ", qos: {status: {reliability: reliable, depth: 1, durability: transient_local},"
      " stream: {reliability: reliable, history: keep_all}},"
      " publish: [{port: graph.status, topic: hitch_supervisor_status, qos: status},"
      "           {port: graph.events, topic: hitch_event, qos: stream}],"
      " subscribe: [{port: monitor.status, topic: hitch_supervisor_status, qos: status},"
      "             {port: monitor.events, topic: hitch_event, qos: stream}]}");
  std::string error;
  const auto settings = dds::parse_dds_settings(node, error);
  ASSERT_TRUE(settings) << error;

  // The vehicle: already COOPERATIVE when the HIL starts listening.
  auto vehicle = dds::Participant::open(settings->domain_id, settings->partition);
  ASSERT_TRUE(vehicle.participant) << vehicle.error;
  auto& p = *vehicle.participant;
  const auto status_topic = p.topic(dds::TopicType<hitch_msg_SupervisorStatus>::descriptor(), "hitch_supervisor_status", error);
  const auto event_topic = p.topic(dds::TopicType<hitch_msg_Event>::descriptor(), "hitch_event", error);
  const auto status_writer = p.writer(status_topic, settings->qos.at("status"), error);
  const auto event_writer = p.writer(event_topic, settings->qos.at("stream"), error);
  ASSERT_GT(status_writer, 0) << error;
  ASSERT_GT(event_writer, 0) << error;
  auto graph = status_sample(hitch_msg_SUPERVISOR_GRAPH, "COOPERATIVE");
  ASSERT_EQ(dds_write(status_writer, &graph), DDS_RETCODE_OK);

  ExternalModes watch;
  ASSERT_TRUE(watch.open(*settings, error)) << error;
  EXPECT_FALSE(watch.heard());
  std::vector<ModeChange> modes;
  double t_s = 0.0;
  auto poll_until = [&](auto&& done) {
    for (int i = 0; i < 500 && !done(); ++i) {  // 5 s at most
      std::this_thread::sleep_for(10ms);
      t_s += 0.01;
      watch.poll(t_s, modes);
    }
    return done();
  };
  ASSERT_TRUE(poll_until([&] { return !modes.empty(); }));
  EXPECT_EQ(modes[0].mode, "COOPERATIVE");
  EXPECT_EQ(modes[0].reason, "published supervisor status");
  EXPECT_EQ(watch.mode(), Mode::kCooperative);
  EXPECT_TRUE(watch.heard());

  // That transition's event comes late: it gives the change its reason, not a second entry.
  // Then a refused request, another source's text, a GPS loss and a status still saying
  // COOPERATIVE (published before the loss): the events' timeline wins.
  for (const auto& e : {event_sample("supervisor", "mode IDLE -> COOPERATIVE: operator engage"),
                        event_sample("supervisor", "mode COOPERATIVE -> COOPERATIVE: resume refused"),
                        event_sample("standby", "mode COOPERATIVE -> STOPPED: not this graph"),
                        event_sample("supervisor", "mode COOPERATIVE -> DECENTRALIZED: gps_lost tractor")}) {
    ASSERT_EQ(dds_write(event_writer, &e), DDS_RETCODE_OK);
  }
  ASSERT_TRUE(poll_until([&] { return watch.mode() == Mode::kDecentralized; }));
  ASSERT_EQ(dds_write(status_writer, &graph), DDS_RETCODE_OK);
  auto standby = status_sample(hitch_msg_SUPERVISOR_STANDBY, "STOPPED");
  ASSERT_EQ(dds_write(status_writer, &standby), DDS_RETCODE_OK);
  const auto last = event_sample("supervisor", "mode DECENTRALIZED -> SAFE_STOP: operator stop");
  ASSERT_EQ(dds_write(event_writer, &last), DDS_RETCODE_OK);
  ASSERT_TRUE(poll_until([&] { return watch.mode() == Mode::kSafeStop; }));

  ASSERT_EQ(modes.size(), 3U);
  EXPECT_EQ(modes[0].mode, "COOPERATIVE");
  EXPECT_EQ(modes[0].reason, "operator engage");
  EXPECT_EQ(modes[1].mode, "DECENTRALIZED");
  EXPECT_EQ(modes[1].reason, "gps_lost tractor");
  EXPECT_EQ(modes[2].mode, "SAFE_STOP");
  EXPECT_LT(modes[0].t_s, modes[1].t_s);
  EXPECT_LT(modes[1].t_s, modes[2].t_s);
}

TEST(ExternalModesTest, ADdsSectionWithoutTheMonitorPortsIsRefused) {
  const YAML::Node node = YAML::Load("{domain_id: 0, partition: hil-modes-none, qos: {s: {reliability: reliable}},"
                                     " subscribe: [{port: monitor.status, topic: hitch_supervisor_status, qos: s}]}");
  std::string error;
  const auto settings = dds::parse_dds_settings(node, error);
  ASSERT_TRUE(settings) << error;
  ExternalModes watch;
  EXPECT_FALSE(watch.open(*settings, error));
  EXPECT_NE(error.find("monitor.events"), std::string::npos) << error;
}

}  // namespace
}  // namespace hitch::hil
