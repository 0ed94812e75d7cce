// Telemetry between two processes over real Cyclone DDS on loopback: this process publishes
// a VehicleState, hitch_dds_node state-echo (another process) republishes it with the sample
// counter advanced, and every field comes back intact.
#include <gtest/gtest.h>

#include <thread>

#include "framework/dds/dds_settings.hpp"
#include "framework/dds/participant.hpp"
#include "framework/dds/topics.hpp"
#include "tests/dds/dds_test_system.hpp"

namespace hitch::dds_test {
namespace {

using namespace std::chrono_literals;

TEST(DdsTelemetryTest, VehicleStateRoundTripsThroughAnotherProcess) {
  if (security_on()) {
    GTEST_SKIP() << "a round trip needs one identity that reads and writes VehicleState, and the vehicle's "
                    "permissions grant none (the graph writes it, the monitor reads it: DdsMonitorTest)";
  }
  const TestSystem system = make_test_system("telemetry");
  std::string error;
  const auto settings = dds::load_dds_settings(system.config_path, error);
  ASSERT_TRUE(settings) << error;
  auto opened = dds::Participant::open(settings->domain_id, settings->partition);
  ASSERT_TRUE(opened.participant) << opened.error;
  dds::Participant& participant = *opened.participant;
  const auto* out = settings->find_publish("test.state");
  const auto* in = settings->find_subscribe("test.state_echo");
  const dds_entity_t out_topic = participant.topic(dds::TopicType<hitch_msg_VehicleState>::descriptor(), out->topic, error);
  const dds_entity_t in_topic = participant.topic(dds::TopicType<hitch_msg_VehicleState>::descriptor(), in->topic, error);
  const dds_entity_t writer = participant.writer(out_topic, settings->profile(*out), error);
  const dds_entity_t reader = participant.reader(in_topic, settings->profile(*in), error);
  ASSERT_GT(writer, 0) << error;
  ASSERT_GT(reader, 0) << error;

  ChildProcess echo({"state-echo", system.config_path, "10"});
  ASSERT_TRUE(echo.running());
  dds_publication_matched_status_t matched{};
  for (int i = 0; i < 500 && matched.current_count == 0; ++i) {
    dds_get_publication_matched_status(writer, &matched);
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(matched.current_count, 1u) << "the echo process did not subscribe within 5 s";

  hitch_msg_VehicleState state{};
  state.sample = 7;
  state.tractor_x_m = 12.5;
  state.trailer_yaw_rad = -0.75;
  state.hitch_angle_rad = 0.125;
  state.slip_kappa = 0.8;
  state.std_dev[8] = 0.01;
  state.trailer_gps.fix_quality = 4;
  state.trailer_gps.fix_age_s = 0.05;
  ASSERT_EQ(dds_write(writer, &state), DDS_RETCODE_OK);

  hitch_msg_VehicleState echoed{};
  bool got = false;
  for (int i = 0; i < 300 && !got; ++i) {
    void* samples[1] = {&echoed};
    dds_sample_info_t info{};
    got = dds_take(reader, samples, &info, 1, 1) == 1 && info.valid_data;
    if (!got) std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(got) << "no echo within 3 s";
  EXPECT_EQ(echoed.sample, 1007u);
  EXPECT_EQ(echoed.tractor_x_m, 12.5);
  EXPECT_EQ(echoed.trailer_yaw_rad, -0.75);
  EXPECT_EQ(echoed.hitch_angle_rad, 0.125);
  EXPECT_EQ(echoed.slip_kappa, 0.8);
  EXPECT_EQ(echoed.std_dev[8], 0.01);
  EXPECT_EQ(echoed.trailer_gps.fix_quality, 4);
  EXPECT_EQ(echoed.trailer_gps.fix_age_s, 0.05);
  remove_test_system(system);
}

}  // namespace
}  // namespace hitch::dds_test
