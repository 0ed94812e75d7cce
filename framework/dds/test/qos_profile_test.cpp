#include "framework/dds/qos_profile.hpp"

#include <gtest/gtest.h>

namespace hitch::dds {
namespace {

QosProfile parse_ok(const char* yaml) {
  QosProfile profile;
  std::string error;
  EXPECT_TRUE(parse_qos_profile(YAML::Load(yaml), "p", profile, error)) << error;
  return profile;
}

std::string parse_error(const char* yaml) {
  QosProfile profile;
  std::string error;
  EXPECT_FALSE(parse_qos_profile(YAML::Load(yaml), "p", profile, error));
  return error;
}

TEST(QosProfileTest, ReadsEveryPolicy) {
  const QosProfile profile = parse_ok(
      "{reliability: best_effort, history: keep_last, depth: 4, durability: transient_local, deadline_s: 0.25,"
      " liveliness: manual_by_participant, lease_s: 0.3, lifespan_s: 2}");
  EXPECT_EQ(profile.reliability, Reliability::best_effort);
  EXPECT_EQ(profile.history, HistoryKind::keep_last);
  EXPECT_EQ(profile.history_depth, 4);
  EXPECT_EQ(profile.durability, Durability::transient_local);
  EXPECT_DOUBLE_EQ(profile.deadline_s, 0.25);
  EXPECT_EQ(profile.liveliness, LivelinessKind::manual_by_participant);
  EXPECT_DOUBLE_EQ(profile.lease_s, 0.3);
  EXPECT_DOUBLE_EQ(profile.lifespan_s, 2.0);
}

TEST(QosProfileTest, DefaultsAreReliableKeepLastOneWithoutDeadline) {
  const QosProfile profile = parse_ok("{}");
  EXPECT_EQ(profile.reliability, Reliability::reliable);
  EXPECT_EQ(profile.history_depth, 1);
  EXPECT_EQ(profile.deadline_s, 0);
}

TEST(QosProfileTest, RejectsUnknownKey) { EXPECT_EQ(parse_error("{deadline: 1}"), "qos.p.deadline: unknown key"); }

TEST(QosProfileTest, RejectsUnknownReliability) {
  EXPECT_EQ(parse_error("{reliability: sometimes}"), "qos.p.reliability: must be one of best_effort reliable");
}

TEST(QosProfileTest, RejectsNegativeDeadline) {
  EXPECT_NE(parse_error("{deadline_s: -0.1}").find("qos.p.deadline_s"), std::string::npos);
}

TEST(QosProfileTest, RejectsManualLivelinessWithoutLease) {
  EXPECT_EQ(parse_error("{liveliness: manual_by_topic}"), "qos.p.lease_s: a manual liveliness needs a finite lease");
}

TEST(QosProfileTest, MakeQosSetsDeadlineLivelinessLifespanAndPartition) {
  QosProfile profile;
  profile.deadline_s = 0.2;
  profile.liveliness = LivelinessKind::manual_by_participant;
  profile.lease_s = 0.3;
  profile.lifespan_s = 1.5;
  dds_qos_t* qos = make_qos(profile, "cell-7");
  dds_duration_t deadline = 0, lease = 0, lifespan = 0;
  dds_liveliness_kind_t kind = DDS_LIVELINESS_AUTOMATIC;
  ASSERT_TRUE(dds_qget_deadline(qos, &deadline));
  ASSERT_TRUE(dds_qget_liveliness(qos, &kind, &lease));
  ASSERT_TRUE(dds_qget_lifespan(qos, &lifespan));
  uint32_t partitions = 0;
  char** names = nullptr;
  ASSERT_TRUE(dds_qget_partition(qos, &partitions, &names));
  EXPECT_EQ(deadline, DDS_MSECS(200));
  EXPECT_EQ(kind, DDS_LIVELINESS_MANUAL_BY_PARTICIPANT);
  EXPECT_EQ(lease, DDS_MSECS(300));
  EXPECT_EQ(lifespan, DDS_MSECS(1500));
  ASSERT_EQ(partitions, 1u);
  EXPECT_STREQ(names[0], "cell-7");
  for (uint32_t i = 0; i < partitions; ++i) dds_free(names[i]);
  dds_free(names);
  dds_delete_qos(qos);
}

TEST(QosProfileTest, ZeroDurationsMeanInfinite) {
  dds_qos_t* qos = make_qos(QosProfile{}, "");
  dds_duration_t deadline = 0;
  ASSERT_TRUE(dds_qget_deadline(qos, &deadline));
  EXPECT_EQ(deadline, DDS_INFINITY);
  dds_delete_qos(qos);
}

}  // namespace
}  // namespace hitch::dds
