#include "hil/report/plots.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "hil/report/path_csv.hpp"

namespace hitch::hil {
namespace {

namespace fs = std::filesystem;

constexpr const char* kColumns =
    "t_s,mode,true_x_t_m,true_y_t_m,true_theta_rad,true_x_i_m,true_y_i_m,true_psi_rad,"
    "est_x_t_m,est_y_t_m,est_theta_rad,est_x_i_m,est_y_i_m,est_psi_rad,est_mu,est_kappa,est_eta,"
    "true_mu,true_kappa,true_eta,v_mps,beta_rad,cmd_delta_t_rad,cmd_delta_i_rad,delta_t_rad,delta_i_rad,"
    "ref_delta_t_rad,ref_delta_i_rad,error_tractor_m,error_trailer_m";

class RunPlotsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hitch_plots_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A 10 s straight drive east at 1 m/s, one row per 0.2 s sample, a gps_dropout at 4 s.
  void write_small_run(const std::string& columns = kColumns) {
    std::ofstream trace(dir_ / "trace.csv");
    trace << columns << '\n';
    const int fields = static_cast<int>(std::count(columns.begin(), columns.end(), ',')) + 1;
    for (int k = 0; k <= 50; ++k) {
      const double t = 0.2 * k;
      const double wobble = 0.02 * std::sin(t);
      const std::array<double, 28> numbers = {t + 2.4, wobble, 0.0, t, wobble, 0.0, t + 2.4, wobble + 0.01, 0.0, t,
                                              wobble, 0.0, 0.95, 0.9, 0.92, 0.9, 0.85, 0.9, 1.0, 0.0, 0.01,
                                              -0.01, 0.01, -0.01, 0.012, -0.012, std::abs(wobble), std::abs(wobble)};
      trace << t << (k < 20 ? ",COOPERATIVE" : ",DECENTRALIZED");
      for (int f = 2; f < fields; ++f) trace << ',' << numbers[static_cast<std::size_t>(f - 2)];
      trace << '\n';
    }
    std::ofstream(dir_ / "summary.json")
        << R"({"schema":"hitch.hil.summary/1","scenario":"straight","seed":3,"controller":"cooperative",)"
        << R"("reference":"preview","solver":{"tractor":{"median_us":50,"p99_us":400,"max_us":900,"overruns":0}},)"
        << R"("modes":[{"t_s":0,"mode":"COOPERATIVE","reason":"engaged"},)"
        << R"({"t_s":4.2,"mode":"DECENTRALIZED","reason":"gps_dropout"}],)"
        << R"("faults":[{"kind":"gps_dropout","at_s":4.0,"duration_s":2.0,"detected_at_s":4.2}]})" << '\n';
    std::ofstream(dir_ / "events.jsonl") << R"({"t_s":0.0,"event":"mode","mode":"COOPERATIVE"})" << '\n'
                                         << R"({"t_s":4.0,"event":"fault_start","kind":"gps_dropout"})" << '\n';
  }

  fs::path dir_;
};

bool is_png(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::array<unsigned char, 8> magic{};
  in.read(reinterpret_cast<char*>(magic.data()), magic.size());
  const std::array<unsigned char, 8> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return in.gcount() == 8 && magic == png;
}

TEST_F(RunPlotsTest, WritesEveryPlotAsAValidPng) {
  write_small_run();
  std::string error;
  ASSERT_TRUE(write_run_plots(dir_.string(), error)) << error;
  for (const char* name : kRunPlotFiles) {
    const fs::path png = dir_ / name;
    ASSERT_TRUE(fs::exists(png)) << name;
    EXPECT_GT(fs::file_size(png), 1000u) << name;
    EXPECT_TRUE(is_png(png)) << name;
  }
}

TEST_F(RunPlotsTest, MissingColumnIsNamedInTheError) {
  std::string columns = kColumns;
  columns.replace(columns.find(",est_mu"), 7, "");
  write_small_run(columns);
  std::string error;
  EXPECT_FALSE(write_run_plots(dir_.string(), error));
  EXPECT_NE(error.find("trace.csv: missing column(s): est_mu"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir_ / "path.png"));
}

TEST_F(RunPlotsTest, MissingEventsFileIsNamedInTheError) {
  write_small_run();
  fs::remove(dir_ / "events.jsonl");
  std::string error;
  EXPECT_FALSE(write_run_plots(dir_.string(), error));
  EXPECT_NE(error.find("events.jsonl: missing"), std::string::npos) << error;
}

TEST_F(RunPlotsTest, NonNumericValueNamesItsLineAndColumn) {
  write_small_run();
  std::ofstream(dir_ / "trace.csv", std::ios::app)
      << "10.2,COOPERATIVE,abc" << std::string(27, ',') << "\n";
  std::string error;
  EXPECT_FALSE(write_run_plots(dir_.string(), error));
  EXPECT_NE(error.find("trace.csv:53: true_x_t_m: 'abc' is not a number"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir_ / "path.png"));
}

TEST_F(RunPlotsTest, RowWithTooFewFieldsNamesItsLine) {
  write_small_run();
  std::ofstream(dir_ / "trace.csv", std::ios::app) << "10.2,COOPERATIVE\n";
  std::string error;
  EXPECT_FALSE(write_run_plots(dir_.string(), error));
  EXPECT_NE(error.find("trace.csv:53: 2 fields, the header has 30"), std::string::npos) << error;
}

TEST_F(RunPlotsTest, TextInAColumnNoPlotUsesIsAccepted) {
  std::string columns = kColumns;
  columns.replace(columns.find(",ref_delta_t_rad"), 16, ",solve_status");
  write_small_run(columns);
  std::string text;
  {
    std::ifstream in(dir_ / "trace.csv");
    std::ostringstream all;
    all << in.rdbuf();
    text = all.str();
  }
  // solve_status is column 27 (index 26): put a word in it on every row.
  std::ostringstream rewritten;
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  rewritten << line << '\n';
  while (std::getline(lines, line)) {
    std::size_t at = 0;
    for (int commas = 0; commas < 26; ++commas) at = line.find(',', at) + 1;
    rewritten << line.substr(0, at) << "success" << line.substr(line.find(',', at)) << '\n';
  }
  std::ofstream(dir_ / "trace.csv") << rewritten.str();
  std::string error;
  EXPECT_TRUE(write_run_plots(dir_.string(), error)) << error;
  EXPECT_TRUE(is_png(dir_ / "steering.png"));
}

TEST_F(RunPlotsTest, ScriptFolderFromEnvironmentThatLacksTheScriptIsAnError) {
  write_small_run();
  ASSERT_EQ(::setenv("HITCH_REPORT_DIR", dir_.c_str(), 1), 0);
  std::string error;
  const bool written = write_run_plots(dir_.string(), error);
  ::unsetenv("HITCH_REPORT_DIR");
  EXPECT_FALSE(written);
  EXPECT_NE(error.find("plot_run.py not found"), std::string::npos) << error;
}

TEST_F(RunPlotsTest, MissingRunFolderIsAnError) {
  std::string error;
  EXPECT_FALSE(write_run_plots((dir_ / "absent").string(), error));
  EXPECT_NE(error.find("does not exist"), std::string::npos) << error;
}

TEST(PathCsvTest, SamplesAStraightLineEveryTenthOfAMetre) {
  const fs::path dir = fs::temp_directory_path() / ("hitch_path_csv_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::array segments = {reference::SegmentSpec::line(10.0)};
  std::string error;
  const auto path = reference::Path::create(reference::PathStart{}, segments, error);
  ASSERT_TRUE(path) << error;
  ASSERT_TRUE(write_path_csv(dir.string(), *path, error)) << error;
  std::ifstream in(dir / "path.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "s_m,x_m,y_m");
  int rows = 0;
  double last_x_m = -1.0;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    double s_m = 0, x_m = 0, y_m = 0;
    char comma = 0;
    fields >> s_m >> comma >> x_m >> comma >> y_m;
    EXPECT_NEAR(y_m, 0.0, 1e-12);
    last_x_m = x_m;
    ++rows;
  }
  EXPECT_EQ(rows, 101);
  EXPECT_NEAR(last_x_m, 10.0, 1e-9);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hitch::hil
