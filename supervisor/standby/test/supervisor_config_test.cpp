#include "supervisor/standby/supervisor_process.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

namespace hitch::operator_io {
namespace {

TEST(SupervisorConfigTest, ShippedDeploymentBindsEveryPortTheProcessesUse) {
  std::string error;
  const auto config = load_supervisor_config(HITCH_SHIPPED_DDS_YAML, error);
  ASSERT_TRUE(config) << error;
  for (const char* port : {"supervisor.controller_command", "supervisor.operator_command", "operator.events",
                           "monitor.status", "monitor.command", "monitor.state", "trailer.tractor_plan"}) {
    EXPECT_NE(config->dds.find_subscribe(port), nullptr) << port;
  }
  for (const char* port : {"controller.command", "supervisor.status", "supervisor.events", "operator.command", "tractor.plan"}) {
    EXPECT_NE(config->dds.find_publish(port), nullptr) << port;
  }
  const dds::QosProfile& watched = config->dds.profile(*config->dds.find_subscribe("supervisor.controller_command"));
  EXPECT_LE(watched.lease_s, 0.3);
  EXPECT_GT(watched.deadline_s, 0.2);  // one 5 Hz sample period, plus margin
  EXPECT_EQ(config->can.kind, CanAccess::Kind::userspace);
}

TEST(SupervisorConfigTest, RefusesUnknownNominalMode) {
  const std::string path = "/tmp/hitch-supervisor-config-" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << "dds: {}\nsupervisor: {can: {transport: socketcan, interface: can0}, dbc: x.dbc, nominal_mode: FAST}\n";
  std::string error;
  EXPECT_FALSE(load_supervisor_config(path, error));
  EXPECT_EQ(error, path + ": supervisor.nominal_mode: 'FAST' is not a supervisor mode");
  std::remove(path.c_str());
}

TEST(SupervisorConfigTest, RefusesCanWithoutItsAddress) {
  const std::string path = "/tmp/hitch-supervisor-config-can-" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << "dds: {}\nsupervisor: {can: {transport: userspace}, dbc: x.dbc}\n";
  std::string error;
  EXPECT_FALSE(load_supervisor_config(path, error));
  EXPECT_EQ(error, path + ": supervisor.can: userspace needs socket, socketcan needs interface");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace hitch::operator_io
