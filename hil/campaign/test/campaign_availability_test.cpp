// The availability aggregates of campaign.json and campaign.md: finished and stopped runs per
// fault kind and overall, and every all-ride-through run that did not finish, with its
// reproduce command; the contract's two columns as ride_through_class decides them.
#include "hil/campaign/campaign_availability.hpp"

#include <gtest/gtest.h>

#include "hil/campaign/campaign_report.hpp"
#include "hil/campaign/ride_through_class.hpp"

namespace hitch::hil::campaign {
namespace {

using nlohmann::json;

json ended(bool finished, json stop_reason) {
  return {{"completed", true},
          {"availability", {{"finished_path", finished}, {"stop_reason", std::move(stop_reason)}}}};
}

class CampaignAvailabilityTest : public ::testing::Test {
 protected:
  // One entry of campaign.json's runs, as run_record writes it.
  void add(const std::string& faults_yaml, const std::optional<json>& summary) {
    const int index = static_cast<int>(records_.size());
    records_.push_back({{"index", index},
                        {"dir", "runs/000" + std::to_string(index)},
                        {"seed", 7 + index},
                        {"scenario", yaml_text_to_json("name: r\nfaults:\n" + faults_yaml)},
                        {"summary", summary ? *summary : json(nullptr)}});
  }
  json records_ = json::array();
};

TEST_F(CampaignAvailabilityTest, CountsPerKindAndOverallAndListsRideThroughDefects) {
  add("  - {kind: gps_dropout, at_s: 20, duration_s: 2.5, antenna: both}\n", ended(true, "path_complete"));
  add("  - {kind: gps_dropout, at_s: 20, duration_s: 2.9, antenna: tractor}\n", ended(false, "gps_lost"));
  add("  - {kind: actuator_stuck, at_s: 30, actuator: trailer_steering}\n"
      "  - {kind: nan, at_s: 50, duration_s: 0.5, signal: speed}\n",
      ended(false, "actuator_mismatch"));
  add("  - {kind: can_bus_off, at_s: 40, duration_s: 0.1}\n", std::nullopt);
  const json a = availability_json(records_);
  EXPECT_EQ(a["runs"], 4);
  EXPECT_EQ(a["finished"], 1);
  EXPECT_EQ(a["stopped"], 2);
  EXPECT_EQ(a["stop_reasons"]["gps_lost"], 1);
  EXPECT_EQ(a["stop_reasons"]["actuator_mismatch"], 1);
  EXPECT_EQ(a["stop_reasons"]["incomplete"], 1);
  EXPECT_EQ(a["ride_through_runs"], 3) << "the actuator_stuck run is not a ride-through run";
  EXPECT_EQ(a["ride_through_finished"], 1);
  EXPECT_EQ(a["fault_kinds"]["gps_dropout"]["runs"], 2);
  EXPECT_EQ(a["fault_kinds"]["gps_dropout"]["finished"], 1);
  EXPECT_EQ(a["fault_kinds"]["nan"]["stop_reasons"]["actuator_mismatch"], 1);
  EXPECT_EQ(a["fault_kinds"]["nan"]["ride_through_runs"], 0);
  ASSERT_EQ(a["ride_through_defects"].size(), 2u);
  const json& defect = a["ride_through_defects"][0];
  EXPECT_EQ(defect["index"], 1);
  EXPECT_EQ(defect["stop_reason"], "gps_lost");
  EXPECT_EQ(defect["reproduce"], "hitch hil run --scenario runs/0001/scenario.yaml --out OUT");
  EXPECT_EQ(a["ride_through_defects"][1]["stop_reason"], "incomplete");

  std::string md;
  availability_markdown(a, md);
  EXPECT_NE(md.find("| **all runs** | 4 | 1 | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| gps_dropout | 2 | 1 | 1 | gps_lost 1 | 2 | 1 | 50.0 % |"), std::string::npos) << md;
  EXPECT_NE(md.find("hitch hil run --scenario runs/0001/scenario.yaml --out OUT"), std::string::npos) << md;
}

TEST_F(CampaignAvailabilityTest, EveryRideThroughRunFinishedSaysSo) {
  add("  - {kind: gps_jump, at_s: 20, duration_s: 1, antenna: tractor, offset_m: 5}\n", ended(true, "path_complete"));
  std::string md;
  availability_markdown(availability_json(records_), md);
  EXPECT_NE(md.find("Every ride-through run finished the path."), std::string::npos) << md;
}

struct Column {
  const char* fault;
  bool ride_through;
};

class RideThroughClassTest : public ::testing::TestWithParam<Column> {};

TEST_P(RideThroughClassTest, FollowsTheContractsTable) {
  EXPECT_EQ(is_ride_through(json::parse(GetParam().fault)), GetParam().ride_through) << GetParam().fault;
}

INSTANTIATE_TEST_SUITE_P(
    Contract, RideThroughClassTest,
    ::testing::Values(Column{R"({"kind": "gps_dropout", "duration_s": 3.0})", true},
                      Column{R"({"kind": "gps_dropout", "duration_s": 3.1})", false},
                      Column{R"({"kind": "gps_dropout"})", false},
                      Column{R"({"kind": "gps_degraded", "fix": "dgps", "sigma_m": 0.3})", true},
                      Column{R"({"kind": "gps_degraded", "fix": "single", "sigma_m": 0.1})", false},
                      Column{R"({"kind": "gps_degraded", "fix": "rtk_float", "sigma_m": 0.5})", false},
                      Column{R"({"kind": "gps_jump", "duration_s": 3, "offset_m": 10})", true},
                      Column{R"({"kind": "solver_overrun", "component": "trailer", "duration_s": 10})", true},
                      Column{R"({"kind": "solver_overrun", "component": "estimator", "duration_s": 3})", true},
                      Column{R"({"kind": "solver_overrun", "component": "estimator", "duration_s": 3.5})", false},
                      Column{R"({"kind": "can_loss", "message": "HitchAngle", "rate": 0.5, "duration_s": 5})", true},
                      Column{R"({"kind": "can_loss", "message": "HitchAngle", "rate": 0.6, "duration_s": 5})", false},
                      Column{R"({"kind": "can_loss", "message": "all", "rate": 1, "duration_s": 0.15})", true},
                      Column{R"({"kind": "can_corrupt", "message": "TractorSteerCmd", "rate": 0.2, "duration_s": 1})", false},
                      Column{R"({"kind": "can_bus_off", "duration_s": 0.15})", true},
                      Column{R"({"kind": "can_bus_off", "duration_s": 0.2})", false},
                      Column{R"({"kind": "nan", "signal": "speed", "duration_s": 1})", true},
                      Column{R"({"kind": "nan", "signal": "speed"})", false},
                      Column{R"({"kind": "sensor_noise", "sensor": "speed", "sigma": 2})", true},
                      Column{R"({"kind": "sensor_noise", "sensor": "tractor_steering", "sigma": 0.05})", true},
                      Column{R"({"kind": "sensor_noise", "sensor": "trailer_steering", "sigma": 0.06})", false},
                      Column{R"({"kind": "sensor_stuck", "sensor": "hitch_angle"})", true},
                      Column{R"({"kind": "sensor_stuck", "sensor": "tractor_steering"})", false},
                      Column{R"({"kind": "actuator_stuck", "actuator": "tractor_steering", "duration_s": 0.5})", false},
                      Column{R"({"kind": "component_crash", "component": "trailer"})", true},
                      Column{R"({"kind": "component_crash", "component": "estimator"})", false}));

}  // namespace
}  // namespace hitch::hil::campaign
