#include "supervisor/ride_through_limits.hpp"
#include "supervisor/supervisor_config_loader.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace hitch::supervisor {
namespace {

TEST(SupervisorConfigLoaderTest, EmptyDocumentGivesTheDocumentedDefaults) {
  SupervisorConfig config;
  config.hold_s = 99.0;
  std::string error;
  ASSERT_TRUE(load_supervisor_config_string("{}", "sup.yaml", config, error)) << error;
  EXPECT_DOUBLE_EQ(config.hold_s, 3.0);
  EXPECT_DOUBLE_EQ(config.gps.dropout_s, 0.25);
  EXPECT_EQ(config.nominal_mode, Mode::kCooperative);
}

// Every scalar of the configuration, for comparisons (sections' lists and faults excepted).
std::string describe(const SupervisorConfig& c) {
  std::ostringstream o;
  o.precision(17);
  o << static_cast<int>(c.nominal_mode) << ' ' << c.nominal_speed_limit_mps << ' ' << c.decentralized_speed_limit_mps
    << ' ' << c.hold_s << ' ' << c.resume_required << ' ' << c.measurement_filter_s << " | " << c.gps.dropout_s << ' '
    << c.gps.lost_s << ' ' << static_cast<int>(c.gps.min_quality) << ' ' << c.gps.degraded_s << ' '
    << c.gps.max_position_drms_m << " | " << c.estimator.max_bad_s << ' ' << c.estimator.initialization_s << ' '
    << c.estimator.heartbeat_timeout_s << " | " << c.solver.window_samples << ' ' << c.solver.overruns_in_window << ' '
    << c.solver.mild_failures_in_window << " | " << c.constraints.steering_bound_rad[0] << ' '
    << c.constraints.steering_bound_rad[1] << ' ' << c.constraints.jackknife_limit_rad << ' '
    << c.constraints.overspeed_margin_mps << ' ' << c.constraints.overspeed_s << ' ' << c.constraints.command_margin_rad << " | " << c.actuator.response_lag_s << ' '
    << c.actuator.rate_rad_per_s[0] << ' ' << c.actuator.rate_rad_per_s[1] << ' ' << c.actuator.rate_lag_s << ' ' << c.actuator.allowance_rad << ' ' << c.actuator.alarm_rad_s << ' ' << c.actuator.timing_s << ' ' << c.actuator.noise_floor_rad << ' ' << c.actuator.noise_allowance << ' ' << c.actuator.node_fault_s << ' ' << c.actuator.fresh_age_s << ' ' << c.actuator.feedback_max_age_s << " | " << c.tracking.warning_m << ' '
    << c.tracking.corridor_m << " | " << c.stuck_sensor.hitch_residual_rad << ' ' << c.stuck_sensor.speed_residual_mps
    << ' ' << c.stuck_sensor.speed_residual_ratio << ' ' << c.stuck_sensor.residual_s << ' '
    << c.stuck_sensor.ground_speed_window_s << ' ' << c.stuck_sensor.frozen_min_s << ' '
    << c.stuck_sensor.frozen_angle_rad << ' ' << c.stuck_sensor.frozen_speed_mps << ' '
    << static_cast<int>(c.stuck_sensor.hitch_geometry) << " | "
    << c.health.watchdog_margin_s << " | " << c.restart.max_restarts << ' ' << c.restart.window_s << " | " << c.can.required << ' ' << c.can.corrupt_failures << ' '
    << c.can.corrupt_window_s << ' ' << c.can.refused_send_streak << " | " << c.safe_stop.decel_mps2 << ' ' << c.safe_stop.emergency_decel_mps2 << ' '
    << c.safe_stop.standstill_mps << ' ' << c.safe_stop.lookahead_m << ' ' << c.safe_stop.min_lookahead_m << ' '
    << c.safe_stop.tractor_wheelbase_m;
  return o.str();
}

// For every defaulted scalar of the schema: loading its default changes nothing (the schema
// documents the code's default), and loading another value changes the configuration (the
// loader reads the key).
TEST(SupervisorConfigLoaderTest, SchemaDefaultsAreTheCodesDefaultsAndEveryKeyIsRead) {
  const YAML::Node schema = YAML::Load(supervisor_schema_json());
  const std::string defaults = describe(SupervisorConfig{});
  int compared = 0;
  const auto check = [&](const std::string& section, const std::string& key, const YAML::Node& property) {
    const YAML::Node def = property["default"];
    YAML::Node other;
    if (property["enum"]) {
      for (const auto& v : property["enum"]) {
        if (v.as<std::string>() != def.as<std::string>()) { other = v.as<std::string>(); break; }
      }
    } else if (property["type"].as<std::string>() == "boolean") {
      other = !def.as<bool>();
    } else if (property["type"].as<std::string>() == "integer") {
      other = def.as<int>() + 1;
    } else {
      other = def.as<double>() * 1.1 + 0.01;
    }
    for (const bool use_default : {true, false}) {
      YAML::Node doc(YAML::NodeType::Map);
      if (section.empty()) {
        doc[key] = use_default ? def : other;
      } else {
        doc[section][key] = use_default ? def : other;
      }
      SupervisorConfig loaded;
      std::string error;
      // Through text, as a file arrives (the validator reads a scalar's type from its text).
      ASSERT_TRUE(load_supervisor_config_string(YAML::Dump(doc), "defaults.yaml", loaded, error)) << section << "." << key << ": " << error;
      if (use_default) {
        EXPECT_EQ(describe(loaded), defaults) << section << "." << key << ": schema default differs from the code's";
      } else {
        EXPECT_NE(describe(loaded), defaults) << section << "." << key << ": not read";
      }
    }
    ++compared;
  };
  for (const auto& p : schema["properties"]) {
    const std::string name = p.first.as<std::string>();
    if (p.second["properties"]) {
      for (const auto& q : p.second["properties"]) {
        if (q.second["default"] && !q.second["default"].IsSequence()) check(name, q.first.as<std::string>(), q.second);
      }
    } else if (p.second["default"]) {
      check("", name, p.second);
    }
  }
  EXPECT_EQ(compared, 59);  // 6 top-level, gps 5, estimator 3, solver 3, constraints 6, actuator 12,
                            // tracking 2, stuck_sensor 9, health 1, restart 2, can 4, safe_stop 6
}

TEST(SupervisorConfigLoaderTest, ReadsEverySectionAndTheFaultPolicies) {
  const char* yaml = R"(
nominal_mode: centralized
hold_s: 5
gps: {dropout_s: 0.3, lost_s: 1.5, min_quality: rtk_float}
solver: {window_samples: 8, overruns_in_window: 2}
tracking: {warning_m: 0.4, corridor_m: 0.9}
safe_stop: {decel_mps2: 0.8, emergency_decel_mps2: 2.0}
health:
  components:
    - {name: estimator, period_s: 0.2, max_input_age_s: 0.5}
    - {name: tractor_nmpc, action: escalate}
can:
  required: true
  messages: [{name: SteeringReport, max_age_s: 0.25}]
faults:
  gps_jump: {action: report}
  jackknife: {latching: true}
)";
  SupervisorConfig c;
  std::string error;
  ASSERT_TRUE(load_supervisor_config_string(yaml, "sup.yaml", c, error)) << error;
  EXPECT_EQ(c.nominal_mode, Mode::kCentralized);
  EXPECT_DOUBLE_EQ(c.hold_s, 5.0);
  EXPECT_DOUBLE_EQ(c.gps.lost_s, 1.5);
  EXPECT_EQ(c.gps.min_quality, FixRank::kRtkFloat);
  EXPECT_EQ(c.solver.overruns_in_window, 2);
  EXPECT_DOUBLE_EQ(c.tracking.corridor_m, 0.9);
  EXPECT_DOUBLE_EQ(c.safe_stop.decel_mps2, 0.8);
  ASSERT_EQ(c.health.components.size(), 2u);
  EXPECT_EQ(c.health.components[1].name, "tractor_nmpc");
  EXPECT_EQ(c.health.components[1].action, FaultAction::kEscalate);
  EXPECT_DOUBLE_EQ(c.health.components[1].period_s, 0.2);
  EXPECT_DOUBLE_EQ(c.health.components[0].max_input_age_s, 0.5);
  ASSERT_EQ(c.can.messages.size(), 1u);
  EXPECT_DOUBLE_EQ(c.can.messages[0].max_age_s, 0.25);
  EXPECT_TRUE(c.can.required);
  EXPECT_EQ(c.faults[static_cast<std::size_t>(index_of(Fault::kGpsJump))].action, FaultAction::kReport);
  EXPECT_TRUE(c.faults[static_cast<std::size_t>(index_of(Fault::kJackknife))].latching);
  EXPECT_EQ(c.faults[static_cast<std::size_t>(index_of(Fault::kJackknife))].action, FaultAction::kSafeStop);
  EXPECT_TRUE(c.faults[static_cast<std::size_t>(index_of(Fault::kActuatorMismatch))].latching);
}

TEST(SupervisorConfigLoaderTest, UnknownKeyIsAnErrorWithFileLineAndKey) {
  SupervisorConfig c;
  std::string error;
  EXPECT_FALSE(load_supervisor_config_string("hold_s: 3\ngps:\n  dropuot_s: 0.3\n", "sup.yaml", c, error));
  EXPECT_NE(error.find("sup.yaml:3: gps.dropuot_s:"), std::string::npos) << error;
}

TEST(SupervisorConfigLoaderTest, DecelerationUnder0_5IsRejected) {
  SupervisorConfig c;
  std::string error;
  EXPECT_FALSE(load_supervisor_config_string("safe_stop:\n  decel_mps2: 0.3\n", "sup.yaml", c, error));
  EXPECT_NE(error.find("sup.yaml:2: safe_stop.decel_mps2:"), std::string::npos) << error;
}

TEST(SupervisorConfigLoaderTest, UnknownFaultOrActionIsRejected) {
  SupervisorConfig c;
  std::string error;
  EXPECT_FALSE(load_supervisor_config_string("faults:\n  gps_dropout: {action: panic}\n", "sup.yaml", c, error));
  EXPECT_NE(error.find("faults.gps_dropout.action"), std::string::npos) << error;
  EXPECT_FALSE(load_supervisor_config_string("faults:\n  meteor_strike: {action: report}\n", "sup.yaml", c, error));
  EXPECT_NE(error.find("faults.meteor_strike"), std::string::npos) << error;
}

TEST(SupervisorConfigLoaderTest, InconsistentThresholdsAreRejectedWithTheirRelation) {
  SupervisorConfig c;
  std::string error;
  EXPECT_FALSE(load_supervisor_config_string("gps: {dropout_s: 0.5, lost_s: 0.4}\n", "sup.yaml", c, error));
  EXPECT_NE(error.find("gps.lost_s must be > gps.dropout_s"), std::string::npos) << error;
  EXPECT_FALSE(load_supervisor_config_string("tracking: {warning_m: 0.9, corridor_m: 0.8}\n", "sup.yaml", c, error));
  EXPECT_NE(error.find("tracking.corridor_m must be > tracking.warning_m"), std::string::npos) << error;
}

TEST(SupervisorConfigLoaderTest, AFaultsResponseAndItsSubjectsAreRead) {
  const char* yaml = R"(
faults:
  gps_dropout: {action: report, speed_limit_mps: 0.6, hold_s: 0.5}
  non_finite_input: {action: decentralized, ride_through_s: 0.5, then: safe_stop}
  sensor_stuck:
    subjects:
      hitch_angle: {action: safe_stop, latching: true}
)";
  SupervisorConfig c;
  std::string error;
  ASSERT_TRUE(load_supervisor_config_string(yaml, "sup.yaml", c, error)) << error;
  const FaultPolicy& dropout = c.faults[static_cast<std::size_t>(index_of(Fault::kGpsDropout))];
  EXPECT_EQ(dropout.action, FaultAction::kReport);
  EXPECT_DOUBLE_EQ(dropout.speed_limit_mps, 0.6);
  EXPECT_DOUBLE_EQ(dropout.hold_s, 0.5);
  const FaultPolicy& nan = c.faults[static_cast<std::size_t>(index_of(Fault::kNonFiniteInput))];
  EXPECT_DOUBLE_EQ(nan.ride_through_s, 0.5);
  EXPECT_EQ(nan.action_after(0.4), FaultAction::kDecentralized);
  EXPECT_EQ(nan.action_after(0.5), FaultAction::kSafeStop);
  const FaultPolicy& stuck = c.faults[static_cast<std::size_t>(index_of(Fault::kSensorStuck))];
  EXPECT_EQ(stuck.for_subject("hitch_angle").action, FaultAction::kSafeStop);
  EXPECT_TRUE(stuck.for_subject("hitch_angle").latching);
  EXPECT_EQ(stuck.for_subject("speed").action, FaultAction::kDecentralized) << "the other subjects keep their defaults";
}

// The availability contract bounds the policy: what it lets hitch stop after may not be ridden
// through longer, and a malformed policy is refused, each at its line with its key.
struct RefusedPolicy {
  const char* name;
  const char* yaml;
  const char* where;  // "sup.yaml:LINE: key"
};

class RefusedPolicyTest : public ::testing::TestWithParam<RefusedPolicy> {};

TEST_P(RefusedPolicyTest, IsRefusedAtLoadWithFileLineAndKey) {
  SupervisorConfig c;
  std::string error;
  EXPECT_FALSE(load_supervisor_config_string(GetParam().yaml, "sup.yaml", c, error));
  EXPECT_EQ(error.rfind(GetParam().where, 0), 0u) << error;
}

INSTANTIATE_TEST_SUITE_P(
    Contract, RefusedPolicyTest,
    ::testing::Values(
        RefusedPolicy{"StuckActuatorRidingThrough", "faults:\n  actuator_mismatch: {action: decentralized}\n",
                      "sup.yaml:2: faults.actuator_mismatch.action: must be safe_stop or stop"},
        RefusedPolicy{"StuckSteeringSensorRidingThrough",
                      "faults:\n  sensor_stuck:\n    subjects:\n      trailer_steering: {action: report}\n",
                      "sup.yaml:4: faults.sensor_stuck.subjects.trailer_steering.action:"},
        RefusedPolicy{"NanRidingThroughBeyond1s",
                      "faults:\n  non_finite_input:\n    ride_through_s: 2.5\n",
                      "sup.yaml:3: faults.non_finite_input.ride_through_s: rides through 2.5 s, beyond"},
        RefusedPolicy{"NanNeverStopping", "faults:\n  non_finite_input: {then: decentralized}\n",
                      "sup.yaml:2: faults.non_finite_input.ride_through_s: rides through for ever"},
        RefusedPolicy{"BusOffRidingThroughBeyondTheActuatorsHold",
                      "faults:\n  can_bus_off: {action: report, ride_through_s: 1, then: safe_stop}\n",
                      "sup.yaml:2: faults.can_bus_off.ride_through_s:"},
        RefusedPolicy{"EstimatorOverrunRidingThroughFor10s",
                      "faults:\n  solver_overrun:\n    subjects:\n      estimator: {ride_through_s: 10}\n",
                      "sup.yaml:4: faults.solver_overrun.subjects.estimator.ride_through_s:"},
        RefusedPolicy{"NegativeHoldTime", "faults:\n  gps_dropout: {hold_s: -1}\n",
                      "sup.yaml:2: faults.gps_dropout.hold_s:"},
        RefusedPolicy{"NegativeHoldTimeOfASubject",
                      "faults:\n  sensor_stuck:\n    subjects:\n      speed: {hold_s: -0.5}\n",
                      "sup.yaml:4: faults.sensor_stuck.subjects.speed.hold_s:"},
        RefusedPolicy{"UnknownFaultKind", "hold_s: 3\nfaults:\n  gps_outage: {action: report}\n",
                      "sup.yaml:3: faults.gps_outage: unknown key"},
        RefusedPolicy{"UnknownSubject", "faults:\n  sensor_stuck:\n    subjects:\n      odometer: {action: report}\n",
                      "sup.yaml:4: faults.sensor_stuck.subjects.odometer: no monitor names this subject"},
        RefusedPolicy{"ThenMilderThanAction",
                      "faults:\n  gps_degraded: {action: safe_stop, ride_through_s: 1, then: report}\n",
                      "sup.yaml:2: faults.gps_degraded.then: must be at least as severe"},
        RefusedPolicy{"LatchingARideThroughFault", "faults:\n  gps_dropout: {action: decentralized, latching: true}\n",
                      "sup.yaml:2: faults.gps_dropout.latching: only a fault that stops may latch"}),
    [](const ::testing::TestParamInfo<RefusedPolicy>& param_info) { return std::string(param_info.param.name); });

TEST(SupervisorConfigLoaderTest, TheDefaultPolicyIsWithinTheContract) {
  EXPECT_EQ(check_fault_policies(SupervisorConfig{}), "");
}

TEST(SupervisorConfigLoaderTest, YamlSyntaxErrorNamesTheLine) {
  SupervisorConfig c;
  std::string error;
  EXPECT_FALSE(load_supervisor_config_string("gps:\n  dropout_s: [0.3\n", "sup.yaml", c, error));
  EXPECT_EQ(error.rfind("sup.yaml:", 0), 0u) << error;
}

TEST(SupervisorConfigLoaderTest, MissingFileIsAnError) {
  SupervisorConfig c;
  std::string error;
  EXPECT_FALSE(load_supervisor_config_file("/nonexistent/sup.yaml", c, error));
  EXPECT_NE(error.find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace hitch::supervisor
