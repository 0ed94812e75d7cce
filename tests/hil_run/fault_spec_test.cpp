#include "hil/scenario/fault_spec.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <set>
#include <string>

#include "contracts/dbc/dbc_parser.hpp"
#include "hil/pxi/pxi_faults.hpp"
#include "hil/scenario/scenario.hpp"

namespace hitch::hil {
namespace fault_spec_local {  // named, not anonymous: unity builds merge this target's files

std::string source_dir() { return std::getenv("HITCH_SOURCE_DIR") ? std::getenv("HITCH_SOURCE_DIR") : "."; }

std::string first_error(const std::string& yaml) {
  const auto loaded = load_scenario_text(yaml, "bad.yaml");
  EXPECT_FALSE(loaded.ok());
  return loaded.errors.empty() ? std::string() : loaded.errors.front().to_string();
}

std::vector<FaultSpec> faults_of(const std::string& yaml) {
  const auto loaded = load_scenario_text(yaml, "f.yaml");
  EXPECT_TRUE(loaded.ok()) << (loaded.errors.empty() ? "" : loaded.errors.front().to_string());
  return loaded.ok() ? loaded.scenario->faults : std::vector<FaultSpec>{};
}

TEST(FaultSpecTest, LoadsTheSpecsExampleWithEveryKindAndField) {
  const auto loaded = load_scenario_file(source_dir() + "/tests/hil_run/data/every-fault-kind.yaml");
  ASSERT_TRUE(loaded.ok()) << loaded.errors.front().to_string();
  const auto& f = loaded.scenario->faults;
  ASSERT_EQ(f.size(), 12u);
  EXPECT_EQ(f[0].kind, FaultKind::kGpsDropout);
  EXPECT_EQ(f[0].antenna, Antenna::kTractor);
  EXPECT_DOUBLE_EQ(f[0].at_s, 30.0);
  EXPECT_DOUBLE_EQ(*f[0].duration_s, 3.0);
  EXPECT_EQ(f[0].line, 9);
  EXPECT_EQ(f[1].fix, contracts::FixRank::kRtkFloat);
  EXPECT_DOUBLE_EQ(f[1].sigma_m, 0.3);
  EXPECT_DOUBLE_EQ(f[2].offset_m, 5.0);
  EXPECT_EQ(f[3].component, GraphComponent::kTractor);
  EXPECT_DOUBLE_EQ(f[3].extra_ms, 300.0);
  EXPECT_EQ(f[4].message, "all");
  EXPECT_DOUBLE_EQ(f[5].rate, 0.5);
  EXPECT_EQ(f[6].kind, FaultKind::kCanBusOff);
  EXPECT_EQ(f[7].sensor, SensorSignal::kHitchAngle);
  EXPECT_FALSE(f[7].duration_s.has_value());
  EXPECT_EQ(f[8].sensor, SensorSignal::kSpeed);
  EXPECT_DOUBLE_EQ(f[8].sigma, 0.5);
  EXPECT_EQ(f[9].signal, MeasuredSignal::kSpeed);
  EXPECT_EQ(f[10].actuator, ActuatorName::kTrailerSteering);
  EXPECT_EQ(f[11].component, GraphComponent::kEstimator);
}

// The standby supervisor's stop messages are messages of the DBC like the rest: a can_loss or
// can_corrupt may name them (what a bench engineer does to test the stop's own path).
TEST(FaultSpecTest, CanFaultsNameTheStandbyStopMessages) {
  const auto f = faults_of(
      "name: x\nfaults:\n"
      "  - {kind: can_loss, at_s: 2, duration_s: 1, message: StandbySpeedValveCmd, rate: 1.0}\n"
      "  - {kind: can_corrupt, at_s: 2, duration_s: 1, message: StandbyTractorSteerCmd, rate: 0.5}\n"
      "  - {kind: can_loss, at_s: 2, duration_s: 1, message: HeartbeatStandby}\n");
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0].message, "StandbySpeedValveCmd");
  can_bus::CanDatabase database;
  std::string error;
  ASSERT_TRUE(can_bus::load_dbc_file(source_dir() + "/schemas/hitch.dbc", database, error)) << error;
  pxi::PxiFaults io_faults;
  EXPECT_EQ(io_faults.configure(f, database), "");
  EXPECT_EQ(first_error("name: x\nfaults:\n  - {kind: can_loss, at_s: 2, message: StandbyBrakeCmd}\n").substr(0, 9),
            "bad.yaml:");
}

TEST(FaultSpecTest, FaultWithoutDurationLastsToTheEndOfTheRun) {
  const auto f = faults_of("name: x\nfaults:\n  - {kind: sensor_stuck, at_s: 2, sensor: speed}\n");
  ASSERT_EQ(f.size(), 1u);
  EXPECT_FALSE(f[0].active_at(1.99));
  EXPECT_TRUE(f[0].active_at(2.0));
  EXPECT_TRUE(f[0].active_at(1e6));
}

TEST(FaultSpecTest, FaultWithDurationEndsAtItsEnd) {
  const auto f = faults_of("name: x\nfaults:\n  - {kind: gps_dropout, at_s: 2, duration_s: 0.5}\n");
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].antenna, Antenna::kBoth);  // the default
  EXPECT_TRUE(f[0].active_at(2.49));
  EXPECT_FALSE(f[0].active_at(2.5));
}

TEST(FaultSpecTest, DegradedFixWithoutSigmaTakesTheFixQualitysTypicalSigma) {
  const auto f = faults_of("name: x\nfaults:\n  - {kind: gps_degraded, at_s: 2, fix: single}\n");
  ASSERT_EQ(f.size(), 1u);
  EXPECT_DOUBLE_EQ(f[0].sigma_m, typical_sigma_m(contracts::FixRank::kSingle));
}

TEST(FaultSpecTest, RejectsUnknownKindWithItsLine) {
  const auto e = first_error("name: x\nfaults:\n  - {kind: gps_dropout, at_s: 3}\n  - kind: meteor_strike\n    at_s: 5\n");
  EXPECT_EQ(e.rfind("bad.yaml:4: faults[1].kind: 'meteor_strike' is not one of:", 0), 0u) << e;
}

TEST(FaultSpecTest, RejectsUnknownKeyInAFault) {
  const auto e = first_error("name: x\nfaults:\n  - {kind: gps_dropout, at_s: 3, severity: 9}\n");
  EXPECT_EQ(e.rfind("bad.yaml:3: faults[0].severity: unknown key", 0), 0u) << e;
}

TEST(FaultSpecTest, RejectsAFieldThatBelongsToAnotherKind) {
  EXPECT_EQ(first_error("name: x\nfaults:\n  - {kind: solver_overrun, at_s: 5, component: tractor, extra_ms: 300,\n"
                        "     antenna: both}\n"),
            "bad.yaml:4: faults[0].antenna: not a field of solver_overrun");
}

TEST(FaultSpecTest, RejectsAFaultWithoutAFieldItsKindRequires) {
  EXPECT_EQ(first_error("name: x\nfaults:\n  - {kind: sensor_noise, at_s: 5, sensor: speed}\n"),
            "bad.yaml:3: faults[0].sigma: required for sensor_noise");
}

TEST(FaultSpecTest, RejectsAMissingStartTime) {
  EXPECT_EQ(first_error("name: x\nfaults:\n  - {kind: can_bus_off}\n"), "bad.yaml:3: faults[0].at_s: required key is missing");
}

TEST(FaultSpecTest, RejectsOutOfRangeValues) {
  EXPECT_EQ(first_error("name: x\nfaults:\n  - {kind: can_loss, at_s: 5, rate: 1.5}\n"),
            "bad.yaml:3: faults[0].rate: must be <= 1");
  EXPECT_EQ(first_error("name: x\nfaults:\n  - {kind: can_loss, at_s: -1}\n"), "bad.yaml:3: faults[0].at_s: must be >= 0");
}

TEST(FaultSpecTest, RejectsAComponentTheControllerSetDoesNotHave) {
  EXPECT_EQ(first_error("name: x\ncontroller: centralized\nfaults:\n"
                        "  - {kind: component_crash, at_s: 5, component: trailer}\n"),
            "bad.yaml:4: faults[0].component: the centralized controller set has no component trailer");
}

TEST(FaultSpecTest, RejectsAnOverrunOfAComponentWithoutASolver) {
  EXPECT_EQ(first_error("name: x\nfaults:\n  - {kind: solver_overrun, at_s: 5, component: lowlevel, extra_ms: 50}\n"),
            "bad.yaml:3: faults[0].component: a solver overrun needs a solver: tractor, trailer, centralized or "
            "estimator");
}

TEST(FaultSpecTest, RejectsACanMessageTheDbcDoesNotDefine) {
  const auto e = first_error("name: x\nfaults:\n  - {kind: can_loss, at_s: 5, message: EngineRpm}\n");
  EXPECT_EQ(e.rfind("bad.yaml:3: faults[0].message: 'EngineRpm' is not one of:", 0), 0u) << e;
}

// The schema lists the DBC's messages for can_loss and can_corrupt; they must stay the same set.
TEST(FaultSpecTest, SchemaCanMessagesAreExactlyTheDbcsMessages) {
  can_bus::CanDatabase dbc;
  std::string error;
  ASSERT_TRUE(can_bus::load_dbc_file(source_dir() + "/schemas/hitch.dbc", dbc, error)) << error;
  std::set<std::string> from_dbc = {"all"};
  for (const auto& m : dbc.messages) from_dbc.insert(m.name);
  std::ifstream in(source_dir() + "/schemas/scenario.schema.json");
  const auto schema = nlohmann::json::parse(in);
  std::set<std::string> from_schema;
  for (const auto& m : schema["$defs"]["fault"]["properties"]["message"]["enum"]) from_schema.insert(m.get<std::string>());
  EXPECT_EQ(from_schema, from_dbc);
}

TEST(FaultSpecTest, YamlFlowFormReloadsToTheSameFault) {
  FaultSpec f;
  f.kind = FaultKind::kSolverOverrun;
  f.at_s = 12.345678901234567;
  f.duration_s = 0.7;
  f.component = GraphComponent::kTrailer;
  f.extra_ms = 250.5;
  const std::string flow = to_yaml_flow(f);
  EXPECT_EQ(flow, "{kind: solver_overrun, at_s: 12.345678901234567, duration_s: 0.69999999999999996, component: "
                  "trailer, extra_ms: 250.5}");
  const auto reloaded = faults_of("name: x\nfaults:\n  - " + flow + "\n");
  ASSERT_EQ(reloaded.size(), 1u);
  EXPECT_EQ(reloaded[0].at_s, f.at_s);
  EXPECT_EQ(reloaded[0].duration_s, f.duration_s);
  EXPECT_EQ(reloaded[0].component, f.component);
  EXPECT_EQ(reloaded[0].extra_ms, f.extra_ms);
}

TEST(FaultSpecTest, EveryKindNameParsesBackToItsKind) {
  for (int k = 0; k < kFaultKindCount; ++k) {
    const auto kind = static_cast<FaultKind>(k);
    EXPECT_EQ(fault_kind_from_string(to_string(kind)), kind) << to_string(kind);
  }
  EXPECT_FALSE(fault_kind_from_string("gps").has_value());
}

}  // namespace fault_spec_local
}  // namespace hitch::hil
