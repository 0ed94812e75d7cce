#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "framework/runtime/deployment.hpp"
#include "framework/runtime/test/test_components.hpp"

namespace hitch::rt::testing {
namespace {

std::string source_dir() {
  const char* dir = std::getenv("HITCH_SOURCE_DIR");
  return dir != nullptr ? dir : ".";
}

std::string first_error(const std::string& yaml) {
  const DeploymentResult result = parse_deployment(yaml, "d.yaml");
  return result.errors.empty() ? std::string() : result.errors.front().to_string();
}

constexpr const char* kMinimal = R"(base_rate_hz: 100
rate_groups: [{name: all, divisor: 1}]
components:
  - {name: src, type: tick_source, rate_group: all, budget_ms: 5}
)";

TEST(DeploymentTest, ParsesTheExampleRatesWithDefaults) {
  const DeploymentResult result = load_deployment(source_dir() + "/framework/runtime/test/data/rates.yaml");
  ASSERT_TRUE(result.deployment) << config::join_errors(result.errors);
  const Deployment& d = *result.deployment;
  EXPECT_EQ(d.base_period_ns, 10'000'000);
  EXPECT_EQ(d.seed, 7u);
  EXPECT_EQ(d.realtime.fifo_priority, 80);
  ASSERT_EQ(d.components.size(), 5u);
  EXPECT_TRUE(d.components[2].worker);
  EXPECT_EQ(d.components[2].budget_ns, 200'000'000);
  EXPECT_FALSE(d.components[0].worker);            // default
  EXPECT_EQ(d.components[0].overrun_limit, 6u);    // default
  EXPECT_EQ(d.rate_groups[3].offset, 1u);
  EXPECT_EQ(d.connections[0].max_age_ns, 100'000'000);
}

TEST(DeploymentTest, UnknownKeyIsRefusedWithFileLineAndKey) {
  EXPECT_EQ(first_error(std::string(kMinimal) + "  - {name: b, type: gain, rate_group: all, budget_ms: 1, budjet: 2}\n"),
            "d.yaml:5: components[1].budjet: unknown key (allowed: name, type, rate_group, budget_ms, worker, events, publish, "
            "overrun_limit, parameters)");
}

TEST(DeploymentTest, TypeErrorIsRefusedWithLine) {
  EXPECT_EQ(first_error("base_rate_hz: fast\nrate_groups: [{name: all, divisor: 1}]\n"
                        "components: [{name: a, type: gain, rate_group: all, budget_ms: 1}]\n"),
            "d.yaml:1: base_rate_hz: expected number, got 'fast'");
}

TEST(DeploymentTest, OffsetMustBeBelowDivisor) {
  EXPECT_EQ(first_error("base_rate_hz: 100\nrate_groups: [{name: all, divisor: 2, offset: 2}]\n"
                        "components: [{name: a, type: gain, rate_group: all, budget_ms: 1}]\n"),
            "d.yaml:2: rate_groups[0].offset: must be < divisor (2)");
}

TEST(DeploymentTest, UnknownRateGroupIsRefused) {
  EXPECT_EQ(first_error("base_rate_hz: 100\nrate_groups: [{name: all, divisor: 1}]\n"
                        "components: [{name: a, type: gain, rate_group: fast, budget_ms: 1}]\n"),
            "d.yaml:3: components[0].rate_group: no rate group named 'fast'");
}

TEST(DeploymentTest, WorkerBudgetMustFitBetweenOneTickAndItsPeriod) {
  const std::string error = first_error("base_rate_hz: 100\nrate_groups: [{name: slow, divisor: 4}]\n"
                                        "components: [{name: a, type: planner, rate_group: slow, budget_ms: 50, worker: true}]\n");
  EXPECT_EQ(error.rfind("d.yaml:3: components[0].budget_ms: a worker's budget must lie between", 0), 0u) << error;
}

TEST(DeploymentTest, InputWithTwoWritersIsRefused) {
  EXPECT_EQ(first_error(std::string(kMinimal) + "  - {name: g, type: gain, rate_group: all, budget_ms: 1}\n"
                                               "connections:\n  - {from: src.out, to: g.in}\n  - {from: g.out, to: g.in}\n"),
            "d.yaml:8: connections[1].to: input 'g.in' already has a writer");
}

TEST(DeploymentTest, MalformedEndpointIsRefused) {
  EXPECT_EQ(first_error(std::string(kMinimal) + "connections: [{from: src, to: src.in}]\n"),
            "d.yaml:5: connections[0].from: expected 'component.port', got 'src'");
}

BuildResult build(const std::string& yaml) {
  const DeploymentResult parsed = parse_deployment(yaml, "d.yaml");
  EXPECT_TRUE(parsed.deployment) << config::join_errors(parsed.errors);
  ComponentRegistry registry;
  register_test_components(registry);
  return Runtime::build(*parsed.deployment, registry);
}

TEST(RuntimeBuildTest, UnknownComponentTypeIsRefused) {
  const BuildResult built = build(std::string(kMinimal) + "  - {name: b, type: kalman, rate_group: all, budget_ms: 1}\n");
  ASSERT_EQ(built.errors.size(), 1u);
  EXPECT_EQ(built.errors[0].to_string(),
            "d.yaml:5: components[1].type: unknown component type 'kalman' (registered: event_sink, gain, "
            "noisy_filter, picky, plan_monitor, planner, tick_source)");
}

TEST(RuntimeBuildTest, UnknownPortIsRefusedAndListsThePorts) {
  const BuildResult built = build(std::string(kMinimal) + "  - {name: g, type: gain, rate_group: all, budget_ms: 1}\n"
                                                         "connections: [{from: src.output, to: g.in}]\n");
  ASSERT_EQ(built.errors.size(), 1u);
  EXPECT_EQ(built.errors[0].to_string(),
            "d.yaml:6: connections[0].from: component 'src' has no output 'output' (outputs: health, out)");
}

TEST(RuntimeBuildTest, PortTypeMismatchIsRefused) {
  const BuildResult built = build(std::string(kMinimal) + "  - {name: g, type: gain, rate_group: all, budget_ms: 1}\n"
                                                         "connections: [{from: src.health, to: g.in}]\n");
  ASSERT_EQ(built.errors.size(), 1u);
  EXPECT_EQ(built.errors[0].to_string(),
            "d.yaml:6: connections[0]: type mismatch: src.health is hitch::rt::ComponentHealth, g.in is "
            "hitch::rt::testing::TickSample");
}

TEST(RuntimeBuildTest, UndelayedCycleIsRefusedAndADelayedEdgeBreaksIt) {
  const std::string graph = "base_rate_hz: 100\nrate_groups: [{name: all, divisor: 1}]\ncomponents:\n"
                            "  - {name: a, type: gain, rate_group: all, budget_ms: 1}\n"
                            "  - {name: b, type: gain, rate_group: all, budget_ms: 1}\n"
                            "connections:\n  - {from: a.out, to: b.in}\n";
  const BuildResult cyclic = build(graph + "  - {from: b.out, to: a.in}\n");
  ASSERT_EQ(cyclic.errors.size(), 1u);
  EXPECT_EQ(cyclic.errors[0].message,
            "data-flow cycle among or downstream of: a, b; mark one connection of the cycle 'delayed: true'");
  EXPECT_EQ(cyclic.errors[0].line, 7);  // the first undelayed connection of the cycle
  EXPECT_EQ(cyclic.errors[0].key, "connections[0]");
  const BuildResult delayed = build(graph + "  - {from: b.out, to: a.in, delayed: true}\n");
  EXPECT_TRUE(delayed.runtime) << config::join_errors(delayed.errors);
}

TEST(RuntimeBuildTest, ComponentRefusingItsConfigurationIsReported) {
  const BuildResult built = build(std::string(kMinimal) +
                                  "  - {name: p, type: picky, rate_group: all, budget_ms: 1, parameters: {fail: true}}\n");
  ASSERT_EQ(built.errors.size(), 1u);
  EXPECT_EQ(built.errors[0].to_string(), "d.yaml:5: components[1].parameters: component 'p' refused its configuration");
}

TEST(RuntimeBuildTest, AComponentsReasonForRefusingIsReportedAtItsLine) {
  const BuildResult built = build(std::string(kMinimal) +
                                  "  - {name: p, type: picky, rate_group: all, budget_ms: 1,"
                                  " parameters: {fail_because: 'gain must be > 0'}}\n");
  ASSERT_EQ(built.errors.size(), 1u);
  EXPECT_EQ(built.errors[0].to_string(),
            "d.yaml:5: components[1].parameters: component 'p' refused its configuration: gain must be > 0");
}

// An independent check of the schema and the example with the reference Python validator.
TEST(DeploymentSchemaTest, ExampleDeploymentPassesPythonJsonschema) {
  const std::string script =
      "import json, sys, yaml, jsonschema\n"
      "schema = json.load(open(sys.argv[1]))\n"
      "jsonschema.Draft7Validator.check_schema(schema)\n"
      "jsonschema.validate(yaml.safe_load(open(sys.argv[2])), schema)\n"
      "bad = yaml.safe_load(open(sys.argv[2])); bad['components'][0]['budjet'] = 1\n"
      "errors = list(jsonschema.Draft7Validator(schema).iter_errors(bad))\n"
      "sys.exit(0 if len(errors) == 1 else 3)\n";
  const std::string path = ::testing::TempDir() + "check_schema.py";
  std::ofstream(path) << script;
  const std::string command = "/usr/bin/python3 " + path + " " + source_dir() + "/schemas/deployment.schema.json " +
                              source_dir() + "/framework/runtime/test/data/rates.yaml";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
}

}  // namespace
}  // namespace hitch::rt::testing
