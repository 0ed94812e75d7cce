// The paper's distributed architecture made physical: the tractor controller (this process)
// and the trailer controller (hitch_dds_node plan-peer) exchange plans over DDS each sample.
#include <gtest/gtest.h>

#include <thread>

#include "framework/dds/dds_settings.hpp"
#include "framework/dds/participant.hpp"
#include "framework/dds/topics.hpp"
#include "tests/dds/dds_test_system.hpp"

namespace hitch::dds_test {
namespace {

using namespace std::chrono_literals;

TEST(DdsPlanExchangeTest, TrailerProcessAnswersEveryTractorPlanOfTheSameSample) {
  const TestSystem system = make_test_system("plan");
  std::string error;
  const auto settings = dds::load_dds_settings(system.config_path, error);
  ASSERT_TRUE(settings) << error;
  auto opened = dds::Participant::open(*settings, "tractor");  // the tractor's identity with security on
  ASSERT_TRUE(opened.participant) << opened.error;
  dds::Participant& participant = *opened.participant;
  const auto* out = settings->find_publish("tractor.plan");
  const auto* in = settings->find_subscribe("tractor.trailer_plan");
  const dds_entity_t writer = participant.writer(
      participant.topic(dds::TopicType<hitch_msg_Plan>::descriptor(), out->topic, error), settings->profile(*out), error);
  const dds_entity_t reader = participant.reader(
      participant.topic(dds::TopicType<hitch_msg_Plan>::descriptor(), in->topic, error), settings->profile(*in), error);
  ASSERT_GT(writer, 0) << error;
  ASSERT_GT(reader, 0) << error;

  ChildProcess trailer({"plan-peer", system.config_path, "10"});
  dds_publication_matched_status_t matched{};
  dds_subscription_matched_status_t subscribed{};
  for (int i = 0; i < 500 && (matched.current_count == 0 || subscribed.current_count == 0); ++i) {
    dds_get_publication_matched_status(writer, &matched);
    dds_get_subscription_matched_status(reader, &subscribed);
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(matched.current_count, 1u);
  ASSERT_EQ(subscribed.current_count, 1u);

  constexpr int kSamples = 20;
  int answered = 0;
  for (std::uint32_t k = 0; k < kSamples; ++k) {
    hitch_msg_Plan plan{};
    plan.source = hitch_msg_PLAN_TRACTOR;
    plan.sample = k;
    plan.steps = 15;
    for (int i = 0; i < plan.steps; ++i) plan.steer_rad[i] = 0.01 * (i + k);
    ASSERT_EQ(dds_write(writer, &plan), DDS_RETCODE_OK);
    hitch_msg_Plan reply{};
    bool got = false;
    for (int i = 0; i < 200 && !got; ++i) {
      void* samples[1] = {&reply};
      dds_sample_info_t info{};
      got = dds_take(reader, samples, &info, 1, 1) == 1 && info.valid_data && reply.sample == k;
      if (!got) std::this_thread::sleep_for(1ms);
    }
    if (!got) continue;
    ++answered;
    EXPECT_EQ(reply.source, hitch_msg_PLAN_TRAILER);
    EXPECT_EQ(reply.steps, 15);
    EXPECT_DOUBLE_EQ(reply.steer_rad[3], -0.5 * 0.01 * (3 + k));  // computed from this sample's plan
  }
  EXPECT_EQ(answered, kSamples);
  remove_test_system(system);
}

}  // namespace
}  // namespace hitch::dds_test
