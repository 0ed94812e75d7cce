// The vehicle graph's deployment files: the shipped ones load, and bad io / dds / mission
// values are refused with "file:line: key".
#include "app/vehicle_graph/graph_deployment.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

namespace hitch::vehicle_graph {
namespace {

std::string shipped(const std::string& name) { return std::string(HITCH_DEPLOYMENTS_DIR) + "/" + name; }

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string first_error(const GraphDeploymentLoad& load) {
  return load.errors.empty() ? std::string() : load.errors.front().to_string();
}

int line_containing(const std::string& text, const std::string& needle) {
  int line = 1;
  for (std::size_t i = 0; i < text.find(needle) && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

TEST(GraphDeploymentTest, HilRealtimeFileResolvesItsIoPathsAgainstTheBaseDirectory) {
  const auto load = load_graph_deployment(shipped("hil-realtime.yaml"), "/tmp/hil-out");
  ASSERT_TRUE(load.ok()) << first_error(load);
  const auto& d = *load.deployment;
  EXPECT_EQ(d.io.can.backend, vehicle_io::CanBackend::kUserspace);
  EXPECT_EQ(d.io.can.socket_path, "/tmp/hil-out/can.sock");
  EXPECT_EQ(d.io.can.node_name, "HITCH_CTRL");
  EXPECT_EQ(d.io.gps.tractor.device_path, "/tmp/hil-out/gps-tractor");
  EXPECT_EQ(d.io.gps.trailer.device_path, "/tmp/hil-out/gps-trailer");
  EXPECT_EQ(d.runtime.clock, rt::ClockKind::monotonic);
  EXPECT_EQ(d.mission.segments.size(), 5u);  // the paper's field-row path
  ASSERT_NE(d.dds.find_publish("graph.command"), nullptr);
  EXPECT_EQ(d.dds.find_publish("graph.command")->topic, "hitch_control_command");
  EXPECT_DOUBLE_EQ(d.dds.profile(*d.dds.find_publish("graph.command")).lease_s, 0.3);
}

TEST(GraphDeploymentTest, VehicleFileUsesSocketCanAndTheReceiversDevicesAsWritten) {
  const auto load = load_graph_deployment(shipped("vehicle.yaml"), "/tmp/ignored");
  ASSERT_TRUE(load.ok()) << first_error(load);
  const auto& d = *load.deployment;
  EXPECT_EQ(d.io.can.backend, vehicle_io::CanBackend::kSocketCan);
  EXPECT_EQ(d.io.can.interface_name, "can0");
  EXPECT_EQ(d.io.gps.tractor.device_path, "/dev/gps-tractor");
  EXPECT_EQ(d.io.gps.trailer.device_path, "/dev/gps-trailer");
}

TEST(GraphDeploymentTest, BothFilesDifferOnlyInTheirIoSection) {
  auto graph_of = [](const std::string& text) { return text.substr(text.find("base_rate_hz"), text.find("\nio:") - text.find("base_rate_hz")); };
  EXPECT_EQ(graph_of(read_file(shipped("hil-realtime.yaml"))), graph_of(read_file(shipped("vehicle.yaml"))));
}

TEST(GraphDeploymentTest, RefusesAnUnknownCanBackendWithItsLine) {
  const std::string text = replaced(read_file(shipped("vehicle.yaml")), "backend: socketcan", "backend: ethercat");
  const auto load = parse_graph_deployment(text, "bad.yaml", "");
  ASSERT_FALSE(load.ok());
  EXPECT_EQ(load.errors.front().key, "io.can.backend");
  EXPECT_EQ(load.errors.front().line, line_containing(text, "backend: ethercat"));
  EXPECT_EQ(first_error(load).rfind("bad.yaml:", 0), 0u);
}

TEST(GraphDeploymentTest, RefusesAUserspaceBackendWithoutASocket) {
  const std::string text = replaced(read_file(shipped("hil-realtime.yaml")), "socket: can.sock, ", "");
  const auto load = parse_graph_deployment(text, "bad.yaml", "");
  ASSERT_FALSE(load.ok());
  EXPECT_EQ(load.errors.front().key, "io.can.socket");
  EXPECT_GT(load.errors.front().line, 0);
}

TEST(GraphDeploymentTest, RefusesABindingToAMissingQosProfileWithItsLine) {
  const std::string from = "{port: graph.state, topic: hitch_vehicle_state, qos: telemetry}";
  const std::string text = replaced(read_file(shipped("vehicle.yaml")), from, "{port: graph.state, topic: hitch_vehicle_state, qos: fast}");
  const auto load = parse_graph_deployment(text, "bad.yaml", "");
  ASSERT_FALSE(load.ok());
  EXPECT_EQ(load.errors.front().key, "dds.publish[1].qos");
  EXPECT_EQ(load.errors.front().line, line_containing(text, "qos: fast"));
}

TEST(GraphDeploymentTest, RefusesAQosValueOutOfRangeThroughTheSchema) {
  const std::string text = replaced(read_file(shipped("vehicle.yaml")), "lease_s: 0.3", "lease_s: -1");
  const auto load = parse_graph_deployment(text, "bad.yaml", "");
  ASSERT_FALSE(load.ok());
  EXPECT_EQ(load.errors.front().key, "dds.qos.controller.lease_s");
  EXPECT_EQ(load.errors.front().line, line_containing(text, "lease_s: -1"));
}

TEST(GraphDeploymentTest, RefusesAnUnknownKeyInTheIoSection) {
  const std::string text = replaced(read_file(shipped("vehicle.yaml")), "baud: 115200", "baud: 115200\n    parity: none");
  const auto load = parse_graph_deployment(text, "bad.yaml", "");
  ASSERT_FALSE(load.ok());
  EXPECT_EQ(load.errors.front().key, "io.gps.parity");
}

TEST(GraphDeploymentTest, RefusesAnUnknownPathPreset) {
  const std::string text = replaced(read_file(shipped("vehicle.yaml")), "preset: paper", "preset: orchard");
  const auto load = parse_graph_deployment(text, "bad.yaml", "");
  ASSERT_FALSE(load.ok());
  EXPECT_EQ(load.errors.front().key, "mission.path.preset");
  EXPECT_EQ(load.errors.front().line, line_containing(text, "preset: orchard"));
}

TEST(GraphDeploymentTest, RefusesADeploymentWithoutAnIoSection) {
  const std::string text = read_file(shipped("vehicle.yaml"));
  const auto load = parse_graph_deployment(text.substr(0, text.find("\nio:") + 1), "bad.yaml", "");
  ASSERT_FALSE(load.ok());
  EXPECT_EQ(load.errors.front().key, "io");
}

TEST(GraphDeploymentTest, AbsoluteIoPathsIgnoreTheBaseDirectory) {
  EXPECT_EQ(resolve_io_path("/out", "can.sock"), "/out/can.sock");
  EXPECT_EQ(resolve_io_path("/out/", "can.sock"), "/out/can.sock");
  EXPECT_EQ(resolve_io_path("/out", "/run/can.sock"), "/run/can.sock");
  EXPECT_EQ(resolve_io_path("", "can.sock"), "can.sock");
}

}  // namespace
}  // namespace hitch::vehicle_graph
