#include "framework/foxglove/foxglove_messages.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <vector>

#include "framework/foxglove/foxglove_schemas.hpp"

namespace hitch::foxglove {
namespace {

using nlohmann::json;

// Every key the schema requires is in the message, recursively through objects and arrays.
void expect_conforms(const json& schema, const json& value, const std::string& where) {
  if (schema.contains("required")) {
    ASSERT_TRUE(value.is_object()) << where;
    for (const auto& key : schema["required"]) {
      ASSERT_TRUE(value.contains(key.get<std::string>())) << where << "." << key.get<std::string>();
      expect_conforms(schema["properties"][key.get<std::string>()], value[key.get<std::string>()],
                      where + "." + key.get<std::string>());
    }
  }
  if (schema.contains("items") && value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) expect_conforms(schema["items"], value[i], where + "[]");
  }
  if (schema.value("type", "") == "number") {
    EXPECT_TRUE(value.is_number()) << where;
  }
  if (schema.value("type", "") == "string") {
    EXPECT_TRUE(value.is_string()) << where;
  }
}

json schema(Schema s) { return json::parse(schema_text(s)); }

TEST(FoxgloveMessagesTest, TimestampSplitsSecondsAndNanoseconds) {
  const json t = timestamp(12'345'678'901ULL);
  EXPECT_EQ(t["sec"], 12);
  EXPECT_EQ(t["nsec"], 345'678'901);
}

TEST(FoxgloveMessagesTest, TrailerFrameIsRelativeToTheTractor) {
  // Heading north, the trailer 6 m behind (south) and turned 0.1 rad: in the tractor's frame it
  // is 6 m behind on its x axis.
  const Pose2 tractor{10.0, 20.0, std::numbers::pi / 2};
  const Pose2 trailer{10.0, 14.0, std::numbers::pi / 2 + 0.1};
  const json m = frame_transforms(1'000'000'000, tractor, trailer);
  expect_conforms(schema(Schema::kFrameTransforms), m, "tf");
  const auto& world = m["transforms"][0];
  EXPECT_EQ(world["parent_frame_id"], "world");
  EXPECT_EQ(world["child_frame_id"], "tractor");
  EXPECT_DOUBLE_EQ(world["translation"]["x"].get<double>(), 10.0);
  EXPECT_NEAR(world["rotation"]["z"].get<double>(), std::sin(std::numbers::pi / 4), 1e-12);
  EXPECT_NEAR(world["rotation"]["w"].get<double>(), std::cos(std::numbers::pi / 4), 1e-12);
  const auto& hitch = m["transforms"][1];
  EXPECT_EQ(hitch["parent_frame_id"], "tractor");
  EXPECT_NEAR(hitch["translation"]["x"].get<double>(), -6.0, 1e-12);
  EXPECT_NEAR(hitch["translation"]["y"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(hitch["rotation"]["z"].get<double>(), std::sin(0.05), 1e-12);
}

TEST(FoxgloveMessagesTest, CorridorEdgesAreOffsetFromThePath) {
  const std::vector<Point2> path = {{0, 0}, {10, 0}, {20, 0}};
  const json m = scene_path(0, path, 0.5);
  expect_conforms(schema(Schema::kSceneUpdate), m, "scene");
  ASSERT_EQ(m["entities"].size(), 2U);
  EXPECT_EQ(m["entities"][0]["id"], "path");
  EXPECT_EQ(m["entities"][0]["lines"][0]["points"].size(), 3U);
  const auto& corridor = m["entities"][1]["lines"];
  ASSERT_EQ(corridor.size(), 2U);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(corridor[0]["points"][i]["y"].get<double>(), 0.5, 1e-12);
    EXPECT_NEAR(corridor[1]["points"][i]["y"].get<double>(), -0.5, 1e-12);
  }
}

TEST(FoxgloveMessagesTest, BodiesAreBoxesAheadOfTheirPose) {
  const std::vector<Point2> plan = {{1, 0}, {2, 0}};
  const json m = scene_bodies(5, {0, 0, 0}, {4.0, 2.0, 1.5}, {-6, 0, 0}, {5.0, 2.2, 1.0}, plan, {});
  expect_conforms(schema(Schema::kSceneUpdate), m, "scene");
  const auto& cubes = m["entities"][0]["cubes"];
  ASSERT_EQ(cubes.size(), 2U);
  EXPECT_DOUBLE_EQ(cubes[0]["pose"]["position"]["x"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(cubes[1]["pose"]["position"]["x"].get<double>(), -5.0);
  EXPECT_DOUBLE_EQ(cubes[1]["size"]["y"].get<double>(), 2.2);
  EXPECT_EQ(m["entities"][1]["lines"].size(), 1U);  // the trailer has no plan
}

TEST(FoxgloveMessagesTest, LocationFixAndLogFollowTheirSchemas) {
  expect_conforms(schema(Schema::kLocationFix), location_fix(1, "gps_tractor", 50.86, 4.679, 62.0), "fix");
  const json l = log(2, LogLevel::kWarning, "GPS dropout", "supervisor");
  expect_conforms(schema(Schema::kLog), l, "log");
  EXPECT_EQ(l["level"], 3);
}

TEST(FoxgloveSchemasTest, EveryChannelHasANamedParsableSchemaAndTopicsAreUnique) {
  std::set<std::string> topics;
  for (const auto& c : vehicle_channels()) {
    EXPECT_TRUE(topics.insert(c.topic).second) << c.topic;
    const json s = schema(c.schema);
    EXPECT_EQ(s["title"], schema_name(c.schema));
    EXPECT_EQ(s["type"], "object");
  }
  EXPECT_EQ(topics.size(), 12U);
}

}  // namespace
}  // namespace hitch::foxglove
