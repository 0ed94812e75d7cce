#include <gtest/gtest.h>

#include <fstream>

#include "framework/runtime/replay.hpp"
#include "framework/runtime/test/test_components.hpp"

namespace hitch::rt::testing {
namespace {

std::string graph(int seed) {
  return "base_rate_hz: 100\nseed: " + std::to_string(seed) + R"(
rate_groups: [{name: every_tick, divisor: 1}, {name: hz20, divisor: 5}, {name: hz5, divisor: 20}]
components:
  - {name: gps, type: tick_source, rate_group: every_tick, budget_ms: 1, parameters: {scale: 0.01}}
  - {name: filter, type: noisy_filter, rate_group: hz20, budget_ms: 2}
  - {name: planner, type: planner, rate_group: hz5, budget_ms: 100, worker: true}
connections:
  - {from: gps.out, to: filter.in}
  - {from: filter.out, to: planner.in}
)";
}

// Runs `ticks` lockstep ticks with one injected overrun and returns the record's path.
std::string record_run(int seed, const std::string& file, std::uint64_t ticks = 300) {
  RuntimeOptions options;
  options.record_path = ::testing::TempDir() + file;
  auto runtime = make_runtime(graph(seed), options);
  EXPECT_TRUE(runtime && runtime->activate());
  runtime->inject_extra_execution_time(*runtime->index_of("planner"), 150'000'000, 1);
  runtime->run_lockstep(ticks);
  return options.record_path;  // the runtime's destructor flushed the record
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  std::string bytes(static_cast<std::size_t>(in.tellg()), '\0');
  in.seekg(0);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return bytes;
}

RecordedLog read(const std::string& path) {
  std::string error;
  auto log = read_record_log(path, error);
  EXPECT_TRUE(log) << error;
  return log ? *log : RecordedLog{};
}

TEST(ReplayTest, TwoLockstepRunsWithTheSameSeedGiveIdenticalTraces) {
  const std::string first = bytes_of(record_run(11, "trace_a.hlog"));
  const std::string second = bytes_of(record_run(11, "trace_b.hlog"));
  ASSERT_GT(first.size(), 1000u);
  EXPECT_TRUE(first == second);
}

TEST(ReplayTest, ADifferentSeedGivesADifferentTrace) {
  EXPECT_FALSE(bytes_of(record_run(11, "trace_c.hlog")) == bytes_of(record_run(12, "trace_d.hlog")));
}

TEST(ReplayTest, ReplayingTheLogReproducesTheFilterOutputsBitForBit) {
  const RecordedLog log = read(record_run(5, "replay_filter.hlog"));
  NoisyFilter filter;
  ASSERT_EQ(filter.configure(YAML::Node(), 5), ReturnCode::ok);
  ASSERT_EQ(filter.activate(), ReturnCode::ok);
  const ReplayResult result = replay_component(log, "filter", filter);
  EXPECT_TRUE(result.identical()) << result.first_mismatch << result.error;
  EXPECT_EQ(result.steps, 60u);
  EXPECT_EQ(result.compared_outputs, 60u);
}

// Replays the log into a fresh planner configured as in the recorded run.
ReplayResult replay_planner(const RecordedLog& log) {
  Planner planner;
  planner.configure(YAML::Node(), 5);
  planner.activate();
  return replay_component(log, "planner", planner);
}

TEST(ReplayTest, ReplayOfAWorkerSkipsTheDiscardedStepButFollowsItsState) {
  const ReplayResult result = replay_planner(read(record_run(5, "replay_planner.hlog")));
  EXPECT_TRUE(result.identical()) << result.first_mismatch << result.error;
  EXPECT_EQ(result.steps, 15u);
  EXPECT_EQ(result.compared_outputs, 14u);  // the overrun step's result was never published
}

TEST(ReplayTest, AWorkerReleaseTheRecordEndsBeforeIsRunButNotCompared) {
  // The planner releases at tick 280 with a 10-tick budget; the record stops at tick 284, as
  // when the run is stopped by a signal while the planner solves.
  const ReplayResult result = replay_planner(read(record_run(5, "replay_cut.hlog", 285)));
  EXPECT_TRUE(result.identical()) << result.first_mismatch << result.error;
  EXPECT_EQ(result.steps, 15u);
  EXPECT_EQ(result.unresolved_steps, 1u);
  EXPECT_EQ(result.compared_outputs, 13u);  // less the overrun step and the unresolved one
}

TEST(ReplayTest, ReplayWithAnotherSeedIsDetected) {
  const RecordedLog log = read(record_run(5, "replay_seed.hlog"));
  NoisyFilter filter;
  filter.configure(YAML::Node(), 6);
  filter.activate();
  const ReplayResult result = replay_component(log, "filter", filter);
  EXPECT_FALSE(result.identical());
  EXPECT_EQ(result.first_mismatch, "tick 0 (step 1): filter.out differs from the record");
  EXPECT_EQ(result.first_mismatch_tick, 0u);
}

TEST(ReplayTest, UnknownComponentIsAnError) {
  const RecordedLog log = read(record_run(5, "replay_unknown.hlog"));
  NoisyFilter filter;
  const ReplayResult result = replay_component(log, "kalman", filter);
  EXPECT_EQ(result.error, "the log has no component named kalman");
}

TEST(ReplayTest, LogOfAnotherSchemaVersionIsRefused) {
  const std::string path = record_run(5, "replay_version.hlog");
  std::string bytes = bytes_of(path);
  bytes[8] = 99;  // the schema version follows the 8-byte magic
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  std::string error;
  EXPECT_FALSE(read_record_log(path, error));
  EXPECT_EQ(error, path + ": record schema version 99, this build reads 3");
}

TEST(ReplayTest, TheMetadataTheRecordingProcessGaveComesBack) {
  RuntimeOptions options;
  options.record_path = ::testing::TempDir() + "replay_metadata.hlog";
  options.record_metadata = "kind: test\nscenario: |\n  name: x\n";
  {
    auto runtime = make_runtime(graph(3), options);
    ASSERT_TRUE(runtime && runtime->activate());
    runtime->run_lockstep(10);
  }
  EXPECT_EQ(read(options.record_path).metadata, options.record_metadata);
}

// An event subscriber's events are recorded with its steps, and replay hands them back: the
// sink replayed from the record receives the planner's overrun as the one in the run did.
TEST(ReplayTest, AnEventSubscriberGetsItsRecordedEventsInReplay) {
  const std::string text = R"(base_rate_hz: 100
seed: 4
rate_groups: [{name: every_tick, divisor: 1}, {name: hz20, divisor: 5}, {name: hz5, divisor: 20}]
components:
  - {name: gps, type: tick_source, rate_group: every_tick, budget_ms: 1, parameters: {scale: 0.01}}
  - {name: filter, type: noisy_filter, rate_group: hz20, budget_ms: 2}
  - {name: planner, type: planner, rate_group: hz5, budget_ms: 100, worker: true}
  - {name: sink, type: event_sink, rate_group: every_tick, budget_ms: 1, events: true}
connections:
  - {from: gps.out, to: filter.in}
  - {from: filter.out, to: planner.in}
)";
  RuntimeOptions options;
  options.record_path = ::testing::TempDir() + "replay_events.hlog";
  std::size_t overruns_in_run = 0;
  {
    auto runtime = make_runtime(text, options);
    ASSERT_TRUE(runtime && runtime->activate());
    runtime->inject_extra_execution_time(*runtime->index_of("planner"), 150'000'000, 1);
    runtime->run_lockstep(100);
    const auto& sink = dynamic_cast<const EventSink&>(runtime->component(*runtime->index_of("sink")));
    overruns_in_run = sink.count(EventKind::deadline_overrun);
  }
  ASSERT_GE(overruns_in_run, 1u);
  const RecordedLog log = read(options.record_path);
  EventSink replayed;
  ASSERT_EQ(replayed.configure(YAML::Node(), 4), ReturnCode::ok);
  ASSERT_EQ(replayed.activate(), ReturnCode::ok);
  const ReplayResult result = replay_component(log, "sink", replayed);
  EXPECT_TRUE(result.error.empty()) << result.error;
  EXPECT_EQ(result.steps, 100u);
  EXPECT_EQ(replayed.count(EventKind::deadline_overrun), overruns_in_run);
}

TEST(ReplayTest, TruncatedLogIsRefused) {
  const std::string path = record_run(5, "replay_truncated.hlog");
  std::string bytes = bytes_of(path);
  bytes.resize(bytes.size() - 3);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  std::string error;
  EXPECT_FALSE(read_record_log(path, error));
  EXPECT_NE(error.find("truncated record"), std::string::npos) << error;
}

TEST(ReplayTest, AFlippedBitAnywhereIsACorruptLog) {
  const std::string path = record_run(5, "replay_corrupt.hlog");
  const std::string clean = bytes_of(path);
  std::string error;
  ASSERT_TRUE(read_record_log(path, error)) << error;
  // One bit in the port table, in the middle and near the end (a record's payload or its
  // fields): each is refused as corrupt, none replays.
  for (const std::size_t at : {std::size_t{20}, clean.size() / 2, clean.size() - 6}) {
    std::string bytes = clean;
    bytes[at] = static_cast<char>(bytes[at] ^ 0x10);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    error.clear();
    EXPECT_FALSE(read_record_log(path, error)) << "flipped byte " << at;
    EXPECT_NE(error.find("corrupt"), std::string::npos) << "flipped byte " << at << ": " << error;
  }
}

}  // namespace
}  // namespace hitch::rt::testing
