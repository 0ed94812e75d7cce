// The paper's scenario end to end on the rich plant (hil/plant's TractorTrailerPlant through the
// PXI devices; docs/results.md: straights <= 2 cm, curves <= 10 cm, both bodies;
// measured 0.79 / 0.57 and 2.28 / 3.15 cm). One full run is shared by the accuracy, schema and
// output assertions to keep the suite's cost at one run.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "hil/run/hil_run.hpp"
#include "hil/run/sha256_file.hpp"
#include "hil/scenario/scenario.hpp"

namespace hitch::hil {
namespace paper_run_local {  // named, not anonymous: unity builds merge this target's files

std::string source_dir() {
  const char* dir = std::getenv("HITCH_SOURCE_DIR");
  return dir ? dir : ".";
}

std::filesystem::path scratch(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("hitch_hil_run_test_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  return dir;
}

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

int validate_with_python(const std::string& schema, const std::string& file) {
  const std::string command = "/usr/bin/python3 " + source_dir() + "/tests/hil_run/validate_json.py " + schema + " " + file;
  return std::system(command.c_str());
}

class PaperRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto loaded = load_scenario_file(source_dir() + "/hil/scenarios/paper-default.yaml");
    ASSERT_TRUE(loaded.ok());
    out_ = new std::filesystem::path(scratch("paper"));
    RunOptions options;
    options.out_dir = out_->string();
    outcome_ = new RunOutcome(run_scenario(*loaded.scenario, options));
    if (outcome_->completed) summary_ = new nlohmann::json(read_json(*out_ / "summary.json"));
  }
  static void TearDownTestSuite() {
    delete summary_;
    delete outcome_;
    if (!std::getenv("HITCH_KEEP_TEST_OUTPUT")) std::filesystem::remove_all(*out_);
    delete out_;
  }
  void SetUp() override {
    ASSERT_TRUE(outcome_ && outcome_->completed) << (outcome_ ? outcome_->error : "");
    ASSERT_NE(summary_, nullptr);
  }
  const nlohmann::json& tracking(const char* body, const char* kind) { return (*summary_)["tracking"][body][kind]; }

  static std::filesystem::path* out_;
  static RunOutcome* outcome_;
  static nlohmann::json* summary_;
};
std::filesystem::path* PaperRunTest::out_ = nullptr;
RunOutcome* PaperRunTest::outcome_ = nullptr;
nlohmann::json* PaperRunTest::summary_ = nullptr;

TEST_F(PaperRunTest, CooperativePreviewTracksStraightsWithin2cm) {
  EXPECT_LE(tracking("tractor", "straight")["mean_m"].get<double>(), 0.02);
  EXPECT_LE(tracking("trailer", "straight")["mean_m"].get<double>(), 0.02);
  EXPECT_GT(tracking("tractor", "straight")["samples"].get<int>(), 300);
}

TEST_F(PaperRunTest, CooperativePreviewTracksCurvesWithin10cm) {
  EXPECT_LE(tracking("tractor", "curve")["mean_m"].get<double>(), 0.10);
  EXPECT_LE(tracking("trailer", "curve")["mean_m"].get<double>(), 0.10);
  EXPECT_GT(tracking("tractor", "curve")["samples"].get<int>(), 250);
}

TEST_F(PaperRunTest, RunCompletesAndStopsAtThePathsEnd) {
  const auto& s = *summary_;
  EXPECT_TRUE(s["completed"].get<bool>());
  EXPECT_EQ(s["final_mode"], "STOPPED");
  // The supervisor brakes at the path's end with its safe-stop controller, then holds.
  ASSERT_EQ(s["modes"].size(), 3u) << s["modes"].dump();
  EXPECT_EQ(s["modes"][0]["mode"], "COOPERATIVE");
  EXPECT_EQ(s["modes"][0]["reason"], "engaged");
  EXPECT_EQ(s["modes"][0]["t_s"].get<double>(), 0.0);
  EXPECT_EQ(s["modes"][1]["mode"], "SAFE_STOP");
  EXPECT_EQ(s["modes"][1]["reason"], "path_complete");
  EXPECT_GT(s["modes"][1]["t_s"].get<double>(), 150.0);
  EXPECT_EQ(s["modes"][2]["mode"], "STOPPED");
  EXPECT_EQ(s["modes"][2]["reason"], "path_complete");
  EXPECT_FALSE(s["safety"]["unsafe"].get<bool>());
  EXPECT_EQ(s["safety"]["input_bound_violations"], 0);
  EXPECT_TRUE(s["faults"].empty());
}

TEST_F(PaperRunTest, EstimatorTracksYawAndTheExcitedSlips) {
  const auto& e = (*summary_)["estimation"];
  EXPECT_LT(e["yaw_rms_deg"]["tractor"].get<double>(), 2.0);
  EXPECT_LT(e["yaw_rms_deg"]["trailer"].get<double>(), 2.0);
  // mu is excited wherever the vehicle moves (the GPS sees the ground speed): judged at the last
  // tracking sample, as at standstill (after the stop) nothing observes it.
  std::ifstream in(*out_ / "trace.csv");
  std::string line;
  std::getline(in, line);
  double est_mu = 0.0, true_mu = 0.0;
  for (; std::getline(in, line);) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) f.push_back(field);
    if (f.size() > 19 && f[1] == "COOPERATIVE") {
      est_mu = std::stod(f[14]);
      true_mu = std::stod(f[17]);
    }
  }
  EXPECT_NEAR(est_mu, true_mu, 0.03);
  EXPECT_DOUBLE_EQ(true_mu, e["slip_true_final"]["mu"].get<double>());
}

// The estimator knows its uncertainty: kappa within 0.03 RMS on the curves once settled, the
// reported 2-sigma interval holding the truth of every slip in >= 90 % of the samples after
// 20 s (eta, barely excited on this path, by a wide interval), mu following both edges of the
// slip patch within 3 s; no arrival-cost reset on a clean run.
TEST_F(PaperRunTest, EstimatorReportsSlipsWithIntervalsThatHoldTheTruth) {
  const auto& e = (*summary_)["estimation"];
  EXPECT_LE(e["kappa_rms_curve"].get<double>(), 0.03);
  EXPECT_GT(e["kappa_rms_curve_samples"].get<int>(), 250);
  for (const char* slip : {"mu", "kappa", "eta"}) EXPECT_GE(e["coverage_2sigma"][slip].get<double>(), 0.9) << slip;
  EXPECT_GT(e["coverage_2sigma"]["samples"].get<int>(), 600);
  ASSERT_EQ(e["mu_steps"].size(), 2u);  // into the patch and out of it
  for (const auto& step : e["mu_steps"]) {
    EXPECT_GT(std::abs(step["to"].get<double>() - step["from"].get<double>()), 0.08);
    ASSERT_TRUE(step["followed_after_s"].is_number());
    EXPECT_LE(step["followed_after_s"].get<double>(), 3.0);
  }
  EXPECT_EQ(e["prior_resets"], 0);
}

// Behind the drawbar, beta and delta_i read as eq. (1)'s angles bent the side slips to fit the
// trailer's fixes: kappa ran to its bound 1.0 and eta to 0.25 (components/control_stack/sdd.md).
// Read at the joints (TrailerJoints::kDrawbar) both end near the truth (0.822 / 0.836 and
// 0.881 / 0.874 when written).
TEST_F(PaperRunTest, SideSlipsEndNearTheTruthBehindTheDrawbar) {
  const auto& e = (*summary_)["estimation"];
  EXPECT_NEAR(e["slip_final"]["kappa"].get<double>(), e["slip_true_final"]["kappa"].get<double>(), 0.05);
  EXPECT_NEAR(e["slip_final"]["eta"].get<double>(), e["slip_true_final"]["eta"].get<double>(), 0.1);
}

TEST_F(PaperRunTest, SummaryValidatesAgainstItsSchema) {
  EXPECT_EQ(validate_with_python(source_dir() + "/schemas/summary.schema.json", (*out_ / "summary.json").string()), 0);
}

TEST_F(PaperRunTest, SummaryHasOneSolverEntryPerComponent) {
  const auto& solver = (*summary_)["solver"];
  ASSERT_TRUE(solver.contains("tractor"));
  ASSERT_TRUE(solver.contains("trailer"));
  ASSERT_TRUE(solver.contains("estimator"));
  EXPECT_EQ(solver.size(), 3u);
  EXPECT_EQ(solver["tractor"]["overruns"], 0);
  EXPECT_GT(solver["tractor"]["max_us"].get<double>(), 0.0);
  EXPECT_LE(solver["tractor"]["median_us"].get<double>(), solver["tractor"]["p99_us"].get<double>());
}

TEST_F(PaperRunTest, TraceHasEveryColumnTheSpecNamesAndItsHash) {
  std::ifstream in(*out_ / "trace.csv");
  std::string header;
  std::getline(in, header);
  std::set<std::string> columns;
  std::stringstream fields(header);
  for (std::string field; std::getline(fields, field, ',');) columns.insert(field);
  for (const char* column :
       {"t_s", "mode", "true_x_t_m", "true_y_t_m", "true_theta_rad", "true_x_i_m", "true_y_i_m", "true_psi_rad",
        "est_x_t_m", "est_y_t_m", "est_theta_rad", "est_x_i_m", "est_y_i_m", "est_psi_rad", "est_mu", "est_kappa",
        "est_eta", "true_mu", "true_kappa", "true_eta", "v_mps", "beta_rad", "cmd_delta_t_rad", "cmd_delta_i_rad",
        "delta_t_rad", "delta_i_rad"}) {
    EXPECT_EQ(columns.count(column), 1u) << column;
  }
  EXPECT_EQ((*summary_)["trace_sha256"], sha256_file((*out_ / "trace.csv").string()).value_or(""));
}

// Lockstep determinism on a shorter run (the first curve): same scenario and seed, same bytes.
TEST(HilRunDeterminismTest, SameScenarioAndSeedGiveTheSameTrace) {
  const auto loaded = load_scenario_text("name: short\nduration_s: 45\nplant: {kappa: 0.85}\n", "short.yaml");
  ASSERT_TRUE(loaded.ok());
  std::string digests[3];
  for (int run = 0; run < 3; ++run) {
    RunOptions options;
    options.out_dir = scratch("det" + std::to_string(run)).string();
    if (run == 2) options.seed = 2;
    const auto outcome = run_scenario(*loaded.scenario, options);
    ASSERT_TRUE(outcome.completed) << outcome.error;
    digests[run] = read_json(options.out_dir + "/summary.json")["trace_sha256"].get<std::string>();
    std::filesystem::remove_all(options.out_dir);
  }
  EXPECT_EQ(digests[0], digests[1]);
  EXPECT_NE(digests[0], digests[2]);  // --seed changes the noise
}

TEST(ScenarioSchemaTest, ShippedScenariosValidateAgainstTheSchema) {
  for (const auto& entry : std::filesystem::directory_iterator(source_dir() + "/hil/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_EQ(validate_with_python(source_dir() + "/schemas/scenario.schema.json", entry.path().string()), 0)
        << entry.path();
  }
}

TEST(ScenarioSchemaTest, SchemaRejectsWhatTheLoaderRejects) {
  EXPECT_NE(validate_with_python(source_dir() + "/schemas/scenario.schema.json",
                                 source_dir() + "/tests/hil_run/data/negative-speed.yaml"),
            0);
  EXPECT_NE(validate_with_python(source_dir() + "/schemas/scenario.schema.json",
                                 source_dir() + "/tests/hil_run/data/tight-radius.yaml"),
            0);
}

}  // namespace paper_run_local
}  // namespace hitch::hil
