// The vehicle graph in HIL runs: the control rate is the deployment's control rate group, and
// a controller that hangs in real time never stops the supervisor or the actuator commands.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include "app/hil_run/hil_vehicle.hpp"
#include "contracts/dbc/dbc_parser.hpp"
#include "hil/plant/tractor_trailer_plant.hpp"
#include "hil/run/hil_run.hpp"
#include "hil/scenario/scenario.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hitch::hil {
namespace graph_run_local {  // named, not anonymous: unity builds merge this target's files

std::string source_dir() {
  const char* dir = std::getenv("HITCH_SOURCE_DIR");
  return dir ? dir : ".";
}

std::filesystem::path scratch(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("hitch_graph_run_test_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Scenario paper_scenario(const std::string& extra_yaml) {
  std::string text = read_text(source_dir() + "/hil/scenarios/paper-default.yaml") + extra_yaml;
  const auto loaded = load_scenario_text(text, "paper-default.yaml");
  EXPECT_TRUE(loaded.ok()) << (loaded.ok() ? "" : loaded.errors.front().to_string());
  return *loaded.scenario;
}

std::size_t tractor_solves(const nlohmann::json& summary) { return summary["solver"]["tractor"]["samples"].get<std::size_t>(); }

TEST(GraphRunTest, ControlRateFollowsTheDeploymentsDivisor) {
  const Scenario scenario = paper_scenario("duration_s: 8\n");
  // The default graph (control_5hz: divisor 20) and the same graph at divisor 10.
  std::string deployment = read_text(source_dir() + "/deployments/hil-lockstep.yaml");
  const std::string group = "{name: control_5hz, divisor: 20, offset: 3}";
  const auto at = deployment.find(group);
  ASSERT_NE(at, std::string::npos);
  deployment.replace(at, group.size(), "{name: control_5hz, divisor: 10, offset: 3}");
  const auto dir = scratch("rate");
  const auto file = dir / "hil-10hz.yaml";
  std::ofstream(file) << deployment;

  RunOptions five_hz;
  five_hz.out_dir = (dir / "five").string();
  const auto a = run_scenario(scenario, five_hz);
  ASSERT_TRUE(a.completed) << a.error;
  RunOptions ten_hz;
  ten_hz.out_dir = (dir / "ten").string();
  ten_hz.deployment = file.string();
  const auto b = run_scenario(scenario, ten_hz);
  ASSERT_TRUE(b.completed) << b.error;
  const std::size_t n5 = tractor_solves(read_json(dir / "five" / "summary.json"));
  const std::size_t n10 = tractor_solves(read_json(dir / "ten" / "summary.json"));
  // 8 s: about 40 solves at 5 Hz and 80 at 10 Hz (less the start-up before the first fixes).
  EXPECT_GE(n5, 36u);
  EXPECT_LE(n5, 41u);
  EXPECT_GE(n10, 2 * n5 - 2);
  EXPECT_LE(n10, 2 * n5 + 2);
}

TEST(GraphRunTest, ADeploymentThatIsNotLockstepIsRefusedForALockstepRun) {
  const Scenario scenario = paper_scenario("duration_s: 6\n");
  const auto dir = scratch("clock");
  RunOptions options;
  options.out_dir = (dir / "out").string();
  options.deployment = source_dir() + "/deployments/hil-realtime-inprocess.yaml";
  const auto outcome = run_scenario(scenario, options);
  EXPECT_FALSE(outcome.completed);
  EXPECT_NE(outcome.error.find("hil-realtime-inprocess.yaml: clock:"), std::string::npos) << outcome.error;
}

// The candump timestamps (s) of one CAN id in can.log.
std::vector<double> frame_times(const std::filesystem::path& can_log, const std::string& id_hex) {
  std::vector<double> times;
  std::ifstream in(can_log);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find(" " + id_hex + "#") == std::string::npos) continue;
    const auto open = line.find('(');
    const auto close = line.find(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    times.push_back(std::stod(line.substr(open + 1, close - open - 1)));
  }
  return times;
}

// What the graph reported of each base tick of a run (VehicleObservation's own account), by
// HIL tick: the vehicle under test, wrapped.
struct TickRecord {
  bool stepped = false;
  std::int64_t start_ns = 0;     // on the graph's clock (real time: CLOCK_MONOTONIC)
  std::int64_t duration_ns = 0;
  std::uint64_t supervisor_steps = 0;
  std::uint64_t actuator_steps = 0;
};

class RecordedVehicle final : public VehicleUnderTest {
 public:
  RecordedVehicle(std::unique_ptr<VehicleUnderTest> vehicle, std::vector<TickRecord>& ticks)
      : vehicle_(std::move(vehicle)), ticks_(ticks) {}
  void step(std::int64_t now_ns) noexcept override {
    vehicle_->step(now_ns);
    const auto k = static_cast<std::size_t>(now_ns / vehicle_->base_period_ns());
    if (k >= ticks_.size()) return;
    const VehicleObservation& o = vehicle_->observation();
    ticks_[k] = {true, o.tick_start_ns, o.tick_duration_ns, o.supervisor_steps, o.actuator_steps};
  }
  const VehicleObservation& observation() const noexcept override { return vehicle_->observation(); }
  void set_faults(const std::array<double, kGraphComponents>& extra_ms,
                  const std::array<bool, kGraphComponents>& crashed) noexcept override {
    vehicle_->set_faults(extra_ms, crashed);
  }
  std::int64_t base_period_ns() const noexcept override { return vehicle_->base_period_ns(); }
  int control_every_ticks() const noexcept override { return vehicle_->control_every_ticks(); }
  double solver_deadline_ms() const noexcept override { return vehicle_->solver_deadline_ms(); }
  double estimator_deadline_ms() const noexcept override { return vehicle_->estimator_deadline_ms(); }

 private:
  std::unique_ptr<VehicleUnderTest> vehicle_;
  std::vector<TickRecord>& ticks_;
};

// The calling thread under SCHED_FIFO for a scope, its policy restored after; `refused` says
// why not when the system does not permit it.
class FifoScope {
 public:
  explicit FifoScope(int priority) {
    saved_ok_ = ::pthread_getschedparam(::pthread_self(), &saved_policy_, &saved_param_) == 0;
    sched_param param{};
    param.sched_priority = priority;
    const int result = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param);
    if (result != 0) refused_ = std::strerror(result);
  }
  ~FifoScope() {
    if (refused_.empty() && saved_ok_) ::pthread_setschedparam(::pthread_self(), saved_policy_, &saved_param_);
  }
  FifoScope(const FifoScope&) = delete;
  FifoScope& operator=(const FifoScope&) = delete;
  bool active() const { return refused_.empty(); }
  const std::string& refused() const { return refused_; }

 private:
  int saved_policy_ = SCHED_OTHER;
  sched_param saved_param_{};
  bool saved_ok_ = false;
  std::string refused_;
};

TEST(GraphRunTest, RealtimeHungControllerNeverStopsTheCommands) {
  // In real time the solver_overrun hook makes the tractor controller's worker sleep 5 s
  // after its step: a controller that hangs. The run lasts 6 s of wall time.
  const Scenario scenario = paper_scenario(
      "duration_s: 6\nfaults:\n  - {kind: solver_overrun, at_s: 1.5, duration_s: 1.0, extra_ms: 5000, component: tractor}\n");
  const auto dir = scratch("hang");
  RunOptions options;
  options.out_dir = (dir / "out").string();
  options.realtime = true;
  // The run's loop (the HIL and the graph's tick) runs SCHED_FIFO where permitted, as a
  // real-time bench does: the machine's other work then cannot deschedule it. It is raised
  // once the vehicle exists, so that the graph's workers keep the default policy below it.
  std::vector<TickRecord> ticks(static_cast<std::size_t>(scenario.duration_s.value_or(6.0) * 100.0) + 2);
  std::unique_ptr<FifoScope> fifo;
  options.make_vehicle = [&](const VehicleContext& context, std::string& error) -> std::unique_ptr<VehicleUnderTest> {
    auto vehicle = app::make_hil_vehicle(context, error);
    if (!vehicle) return nullptr;
    fifo = std::make_unique<FifoScope>(80);
    return std::make_unique<RecordedVehicle>(std::move(vehicle), ticks);
  };
  const auto outcome = run_scenario(scenario, options);
  const bool under_fifo = fifo && fifo->active();
  const std::string fifo_note = !fifo ? "no vehicle" : under_fifo ? "loop under SCHED_FIFO 80"
                                                                  : "SCHED_FIFO refused (" + fifo->refused() + ")";
  fifo.reset();
  ASSERT_TRUE(outcome.completed) << outcome.error;
  if (!under_fifo) std::fprintf(stderr, "note: %s: the wall-clock bounds include this machine's scheduling\n", fifo_note.c_str());

  const auto summary = read_json(dir / "out" / "summary.json");
  ASSERT_EQ(summary["faults"].size(), 1u);
  const auto& fault = summary["faults"][0];
  ASSERT_FALSE(fault["detected_at_s"].is_null()) << summary.dump(2);
  // Within the spec's budget: 3 control samples of 0.2 s after the onset.
  EXPECT_LE(fault["detected_at_s"].get<double>(), 1.5 + 0.6 + 0.011) << fault.dump(2);
  bool fell_back = false;
  for (const auto& m : summary["modes"]) {
    if (m["t_s"].get<double>() >= 1.5 && (m["mode"] == "SAFE_STOP" || m["mode"] == "DECENTRALIZED")) fell_back = true;
  }
  EXPECT_TRUE(fell_back) << summary["modes"].dump(2);

  // The graph's behaviour, on its own clock: every tick, the hang included, stepped the
  // supervisor and the actuator output once, and no tick waited for the hung solve.
  std::size_t stepped = 0;
  std::int64_t longest_tick_ns = 0;
  for (std::size_t k = 1; k < ticks.size(); ++k) {
    if (!ticks[k].stepped || !ticks[k - 1].stepped) continue;
    ++stepped;
    longest_tick_ns = std::max(longest_tick_ns, ticks[k].duration_ns);
    ASSERT_EQ(ticks[k].supervisor_steps, ticks[k - 1].supervisor_steps + 1) << "tick " << k;
    ASSERT_EQ(ticks[k].actuator_steps, ticks[k - 1].actuator_steps + 1) << "tick " << k;
    ASSERT_GT(ticks[k].start_ns, ticks[k - 1].start_ns) << "tick " << k;
  }
  EXPECT_GE(stepped, 590u);
  // Without SCHED_FIFO a tick's duration includes the time the machine ran something else.
  if (under_fifo) {
    EXPECT_LT(longest_tick_ns, 20'000'000) << fifo_note;
  }

  // The tractor's steering command (0x100, every 20 ms): the HIL's bus stamps each frame with
  // the time of the tick that sent it. Between two frames, on the graph's clock, at most one
  // period plus the longest wait between two of its ticks: a tick that came on time never
  // went without its due frame, the hang included.
  const auto times = frame_times(dir / "out" / "can.log", "100");
  ASSERT_GT(times.size(), 100u);
  const double zero_s = static_cast<double>(scenario.start_utc_unix_s);
  double worst_wall_gap_s = 0.0;
  std::int64_t worst_excess_ns = std::numeric_limits<std::int64_t>::min();
  std::string worst;
  for (std::size_t i = 1; i < times.size(); ++i) {
    worst_wall_gap_s = std::max(worst_wall_gap_s, times[i] - times[i - 1]);
    const auto a = static_cast<std::size_t>(std::llround((times[i - 1] - zero_s) * 100.0));
    const auto b = static_cast<std::size_t>(std::llround((times[i] - zero_s) * 100.0));
    ASSERT_LT(a, b);
    ASSERT_LT(b, ticks.size());
    ASSERT_TRUE(ticks[a].stepped && ticks[b].stepped) << "frames at ticks " << a << " and " << b;
    std::int64_t longest_wait_ns = 0;
    for (std::size_t k = a + 1; k <= b; ++k) {
      ASSERT_TRUE(ticks[k].stepped) << "tick " << k;
      longest_wait_ns = std::max(longest_wait_ns, ticks[k].start_ns - ticks[k - 1].start_ns);
    }
    const std::int64_t gap_ns = ticks[b].start_ns - ticks[a].start_ns;
    const std::int64_t excess_ns = gap_ns - (20'000'000 + longest_wait_ns);
    if (excess_ns > worst_excess_ns) {
      worst_excess_ns = excess_ns;
      worst = "ticks " + std::to_string(a) + ".." + std::to_string(b) + ": " + std::to_string(gap_ns / 1000) +
              " us apart, longest wait between ticks " + std::to_string(longest_wait_ns / 1000) + " us";
    }
  }
  EXPECT_LE(worst_excess_ns, 1'000'000) << worst;
  // And on the HIL's clock, generously: a command stream that stopped for the hang (5 s), or
  // for one solve's budget (0.1 s, a gap of at least 0.12 s), fails this; without SCHED_FIFO
  // the bound leaves room for the machine's scheduling.
  EXPECT_LT(worst_wall_gap_s, under_fifo ? 0.1 : 0.25) << fifo_note << "; worst against the graph's ticks: " << worst;
  EXPECT_GT(times.back() - times.front(), 5.5);
}

TEST(GraphRunTest, LockstepTicksAllocateNothingOnTheCyclicThreadAfterTheStart) {
  // The graph against the PXI devices and the plant, as in a run; only the vehicle's tick is
  // counted (the cyclic thread: drivers, low-level loops, supervisor, actuator output and the
  // runtime's bookkeeping; the solvers' own allocation tests cover the workers' steps).
  const Scenario scenario = paper_scenario("");
  std::string error;
  const auto built_path = reference::Path::create(scenario.path_start, scenario.segments, error);
  ASSERT_TRUE(built_path) << error;
  const reference::Path& path = *built_path;
  can_bus::CanDatabase database;
  ASSERT_TRUE(can_bus::load_dbc_file(source_dir() + "/schemas/hitch.dbc", database, error)) << error;
  const RichPlantConfig plant_config = rich_plant_config_from(scenario.plant, scenario.seed);
  TractorTrailerPlant plant(plant_config, 2.4, 0.0, 0.0);  // the trailer's axle at the path's start
  const auto pxi = pxi::pxi_config_from(plant_config, pxi::PxiTransport::kLockstep, "");
  auto hil = pxi::PxiHil::create(database, pxi, error);
  ASSERT_NE(hil, nullptr) << error;
  VehicleContext context;
  context.scenario = &scenario;
  context.path = &path;
  context.database = &database;
  context.plant = &plant_config;
  context.hil = hil.get();
  context.pxi = &pxi;
  auto vehicle = app::make_hil_vehicle(context, error);
  ASSERT_NE(vehicle, nullptr) << error;
  std::size_t allocations = 0;
  for (std::int64_t k = 0; k < 1500; ++k) {
    const std::int64_t now = k * 10'000'000;
    hil->sense(now, plant);
    {
      testing::AllocationCounter counter;
      vehicle->step(now);
      if (k >= 500) allocations += counter.allocations();
    }
    plant.advance(hil->actuate(now, plant), 0.01);
  }
  EXPECT_TRUE(vehicle->observation().started);
  EXPECT_TRUE(supervisor::is_tracking(vehicle->observation().output.mode));
  EXPECT_EQ(allocations, 0u);
}

}  // namespace graph_run_local
}  // namespace hitch::hil
