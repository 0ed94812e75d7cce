#include "hil/campaign/campaign_report.hpp"

#include <gtest/gtest.h>

namespace hitch::hil::campaign {
namespace {

using nlohmann::json;

json summary_with(json faults, json modes, bool unsafe, double tractor_mean_m, double max_m) {
  return {{"completed", true},
          {"faults", std::move(faults)},
          {"modes", std::move(modes)},
          {"tracking",
           {{"tractor", {{"all", {{"mean_m", tractor_mean_m}, {"max_m", max_m}}}}},
            {"trailer", {{"all", {{"mean_m", tractor_mean_m / 2}, {"max_m", max_m / 2}}}}}}},
          {"safety", {{"unsafe", unsafe}, {"reasons", unsafe ? json::array({"corridor"}) : json::array()}}}};
}

json dropout(double at_s, json detected_at_s, json response) {
  return {{"kind", "gps_dropout"}, {"at_s", at_s}, {"detected_at_s", std::move(detected_at_s)},
          {"response", std::move(response)}};
}

json normal_end(const char* tracking_mode) {
  return json::array({{{"t_s", 0.0}, {"mode", tracking_mode}, {"reason", "engaged"}},
                      {{"t_s", 169.2}, {"mode", "SAFE_STOP"}, {"reason", "path_complete"}},
                      {{"t_s", 172.0}, {"mode", "STOPPED"}, {"reason", "standstill"}}});
}

class CampaignReportTest : public ::testing::Test {
 protected:
  void add(const std::optional<json>& summary, int combination = -1) {
    auto run = std::make_unique<DrawnRun>();
    run->index = static_cast<int>(runs_.size());
    run->seed = 100 + static_cast<std::uint64_t>(run->index);
    run->scenario_yaml = "name: r\nseed: " + std::to_string(run->seed) + "\n";
    run->combination = combination;
    if (combination >= 0) run->grid_point = {{"extra_ms", combination == 0 ? "0" : "800"}};
    RunResult result;
    result.run = run.get();
    result.dir = "runs/000" + std::to_string(run->index);
    result.child.started = true;
    result.child.exited = summary.has_value();
    result.child.exit_code = summary ? 0 : -1;
    result.child.signal = summary ? 0 : 11;
    result.summary = summary;
    if (!summary) result.incomplete_reason = "hitch hil run: killed by signal 11";
    runs_.push_back(std::move(run));
    results_.push_back(result);
  }

  std::vector<std::unique_ptr<DrawnRun>> runs_;
  std::vector<RunResult> results_;
};

TEST_F(CampaignReportTest, DetectionLatencyPerKindIsNearestRankOverDetectedFaults) {
  // Latencies 0.1, 0.2, 0.3, 0.4 s and one fault nothing noticed.
  add(summary_with(json::array({dropout(10, 10.1, "DECENTRALIZED"), dropout(20, 20.4, "SAFE_STOP")}),
                   normal_end("COOPERATIVE"), false, 0.02, 0.1));
  json late = dropout(160, nullptr, nullptr);
  late["injected"] = false;
  json unnoticed = dropout(50, nullptr, nullptr);
  unnoticed["missed"] = true;
  add(summary_with(json::array({dropout(30, 30.2, "DECENTRALIZED"), dropout(40, 40.3, "DECENTRALIZED"),
                                unnoticed, late}),
                   normal_end("COOPERATIVE"), false, 0.02, 0.1));
  CampaignSpec spec;
  spec.name = "latency";
  const json campaign = campaign_json(spec, results_, 2, 1.0);
  const json& kind = campaign["aggregates"]["fault_kinds"]["gps_dropout"];
  EXPECT_EQ(kind["injected"], 5);
  EXPECT_EQ(kind["not_injected"], 1);
  EXPECT_EQ(kind["missed"], 1);
  EXPECT_EQ(kind["detected"], 4);
  EXPECT_NEAR(kind["detection_latency_s"]["p50"].get<double>(), 0.2, 1e-9);
  EXPECT_NEAR(kind["detection_latency_s"]["p99"].get<double>(), 0.4, 1e-9);
  EXPECT_NEAR(kind["detection_latency_s"]["max"].get<double>(), 0.4, 1e-9);
  EXPECT_EQ(kind["led_to"], (json{{"DECENTRALIZED", 3}, {"SAFE_STOP", 1}, {"none", 1}}));
  EXPECT_NE(campaign_markdown(campaign).find("| gps_dropout | 5 | 1 | 4 | 1 | 0.200 | 0.400 | 0.400 | "
                                             "DECENTRALIZED 3, SAFE_STOP 1, none 1 |"),
            std::string::npos);
}

TEST_F(CampaignReportTest, IncompleteRunCountsAsUnsafeAndHasNoSummary) {
  add(summary_with(json::array(), normal_end("COOPERATIVE"), false, 0.02, 0.1));
  add(std::nullopt);
  add(summary_with(json::array(), normal_end("COOPERATIVE"), true, 0.5, 1.5));
  json late = summary_with(json::array(), normal_end("COOPERATIVE"), true, 0.1, 0.2);
  late["safety"]["reasons"] = {"gps_jump at 25.857 s not detected within its budget"};
  add(late);
  late["safety"]["reasons"] = {"gps_jump at 58.9 s not detected within its budget"};
  add(late);
  CampaignSpec spec;
  spec.name = "unsafe";
  const json campaign = campaign_json(spec, results_, 2, 1.0);
  const json& a = campaign["aggregates"];
  EXPECT_EQ(a["runs"], 5);
  EXPECT_EQ(a["completed"], 4);
  EXPECT_EQ(a["incomplete"], 1);
  EXPECT_EQ(a["unsafe"], 4);
  EXPECT_EQ(a["unsafe_reasons"], (json{{"corridor", 1},
                                      {"incomplete", 1},
                                      {"gps_jump not detected within its budget", 2}}));
  EXPECT_TRUE(campaign["runs"][1]["summary"].is_null());
  const std::string md = campaign_markdown(campaign);
  EXPECT_NE(md.find("| 5 | 4 | 1 | 4 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 4 | 104 | gps_jump at 58.9 s not detected within its budget |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 | 101 | hitch hil run: killed by signal 11 | `runs/0001/hitch.log` |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 2 | 102 | corridor | `runs/0002/scenario.yaml` |"), std::string::npos) << md;
}

TEST(MostSevereModeTest, TheNormalEndOfThePathDoesNotCount) {
  EXPECT_EQ(most_severe_mode({{"modes", normal_end("COOPERATIVE")}}), "COOPERATIVE");
  const json degraded = json::array({{{"mode", "COOPERATIVE"}, {"reason", "engaged"}},
                                     {{"mode", "DECENTRALIZED"}, {"reason", "gps_dropout"}},
                                     {{"mode", "COOPERATIVE"}, {"reason", "recovered"}},
                                     {{"mode", "STOPPED"}, {"reason", "path_complete"}}});
  EXPECT_EQ(most_severe_mode({{"modes", degraded}}), "DECENTRALIZED");
  const json stopped = json::array({{{"mode", "COOPERATIVE"}, {"reason", "engaged"}},
                                    {{"mode", "SAFE_STOP"}, {"reason", "actuator_stuck"}},
                                    {{"mode", "STOPPED"}, {"reason", "standstill"}}});
  EXPECT_EQ(most_severe_mode({{"modes", stopped}}), "STOPPED");
  EXPECT_EQ(most_severe_mode(json::object()), "none");
}

TEST_F(CampaignReportTest, GridTableHasOneRowPerCombination) {
  const json quiet = json::array({{{"kind", "solver_overrun"}, {"at_s", 20.0}, {"detected_at_s", nullptr}}});
  const json loud = json::array({{{"kind", "solver_overrun"}, {"at_s", 20.0}, {"detected_at_s", 20.6},
                                  {"response", "DECENTRALIZED"}}});
  const json degraded = json::array({{{"mode", "COOPERATIVE"}, {"reason", "engaged"}},
                                     {{"mode", "DECENTRALIZED"}, {"reason", "overrun"}}});
  add(summary_with(quiet, normal_end("COOPERATIVE"), false, 0.02, 0.08), 0);
  add(summary_with(quiet, normal_end("COOPERATIVE"), false, 0.04, 0.10), 0);
  add(summary_with(loud, degraded, false, 0.10, 0.30), 1);
  add(summary_with(loud, degraded, true, 0.30, 1.20), 1);
  CampaignSpec spec;
  spec.name = "grid";
  spec.is_grid = true;
  spec.repeat = 2;
  spec.grid_fixed = {{"kind", "solver_overrun"}, {"at_s", "20"}};
  spec.axes = {{"extra_ms", {"0", "800"}}};
  const json campaign = campaign_json(spec, results_, 2, 1.0);
  const json& combinations = campaign["grid"]["combinations"];
  ASSERT_EQ(combinations.size(), 2u);
  EXPECT_EQ(combinations[0]["values"]["extra_ms"], 0);
  EXPECT_EQ(combinations[0]["unsafe"], 0);
  EXPECT_EQ(combinations[0]["most_severe_mode"], "COOPERATIVE");
  EXPECT_NEAR(combinations[0]["tracking_mean_m"]["tractor"].get<double>(), 0.03, 1e-12);
  EXPECT_NEAR(combinations[0]["tracking_max_m"].get<double>(), 0.10, 1e-12);
  EXPECT_EQ(combinations[0]["detected"], 0);
  EXPECT_EQ(combinations[1]["unsafe"], 1);
  EXPECT_EQ(combinations[1]["most_severe_mode"], "DECENTRALIZED");
  EXPECT_NEAR(combinations[1]["tracking_max_m"].get<double>(), 1.20, 1e-12);
  EXPECT_NEAR(combinations[1]["detection_latency_s"]["max"].get<double>(), 0.6, 1e-9);
  const std::string md = campaign_markdown(campaign);
  EXPECT_NE(md.find("| 0 | 2 | 0 | 3.0 / 1.5 | 10.0 | COOPERATIVE | 0/2 | - | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 800 | 2 | 1 | 20.0 / 10.0 | 120.0 | DECENTRALIZED | 2/2 | 0.600 | 0.600 |"), std::string::npos) << md;
}

}  // namespace
}  // namespace hitch::hil::campaign
