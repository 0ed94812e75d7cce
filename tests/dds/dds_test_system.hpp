#pragma once
// What the multi-process DDS tests share: a deployment file with a domain and partition of
// their own (ctest may run them in parallel), and child processes of hitch_dds_node.
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

extern char** environ;

#include "framework/dds/security/vehicle_pki.hpp"

namespace hitch::dds_test {

// The operator every test's commands come from (the identity operator-test-operator).
inline constexpr const char* kTestOperator = "test-operator";

// The same tests with DDS Security on (ctest's *.security_on): every process of the test,
// this one included, opens its participant with the identity of the role it stands in for,
// from a vehicle made for the test's partition as `hitch security init` makes one.
inline bool security_on() {
  const char* on = std::getenv("HITCH_TEST_DDS_SECURITY");
  return on != nullptr && on[0] == '1';
}

inline std::int64_t monotonic_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1000000000 + now.tv_nsec;
}

struct TestSystem {
  std::string dir;
  std::string config_path;
  std::string can_socket;
  std::string key_path;
  std::string log_path;
  std::string security_dir;  // empty with security off
  std::uint32_t domain_id = 0;
};

// The deployment every process of a test reads. The controller offers a 250 ms deadline and
// a 300 ms automatic-liveliness lease on its commands; the supervisor requests the same.
inline TestSystem make_test_system(const std::string& name) {
  TestSystem system;
  const std::string id = std::to_string(::getpid());
  system.dir = "/tmp/hitch-dds-" + name + "-" + id;
  ::mkdir(system.dir.c_str(), 0700);
  system.config_path = system.dir + "/deployment.yaml";
  system.can_socket = system.dir + "/can.sock";
  system.key_path = system.dir + "/operator.key";
  system.log_path = system.dir + "/supervisor.log";
  system.domain_id = 1 + static_cast<std::uint32_t>(::getpid()) % 200;
  const std::string partition = "test-" + name + "-" + id;
  if (security_on()) {
    system.security_dir = system.dir + "/security";
    std::filesystem::remove_all(system.security_dir);  // a second test in the same process makes its own
    dds::security::InitOptions options;
    options.vehicle = "test-vehicle";
    options.partition = partition;
    std::string error;
    const std::time_t now = std::time(nullptr);
    if (!dds::security::init_vehicle(system.security_dir, options, error) ||
        !dds::security::add_operator(system.security_dir, kTestOperator, now - 60, now + 3600, error)) {
      std::fprintf(stderr, "make_test_system: the test vehicle's security: %s\n", error.c_str());
      std::abort();  // no test may run with security half set up
    }
  }
  std::ofstream out(system.config_path);
  out << "dds:\n"
      << "  domain_id: " << system.domain_id << "\n"
      << "  partition: " << partition << "\n"
      << (system.security_dir.empty() ? std::string() : "  security_dir: " + system.security_dir + "\n")
      << "  qos:\n"
      << "    controller: {reliability: reliable, depth: 1, deadline_s: 0.25, liveliness: automatic, lease_s: 0.3}\n"
      << "    reliable_all: {reliability: reliable, history: keep_all}\n"
      << "    latest: {reliability: reliable, depth: 1}\n"
      << "  publish:\n"
      << "    - {port: controller.command, topic: hitch_control_command, qos: controller}\n"
      << "    - {port: supervisor.status, topic: hitch_standby_status, qos: latest}\n"
      << "    - {port: graph.status, topic: hitch_supervisor_status, qos: latest}\n"
      << "    - {port: supervisor.events, topic: hitch_event, qos: reliable_all}\n"
      << "    - {port: operator.command, topic: hitch_operator_command, qos: reliable_all}\n"
      << "    - {port: echo.state_out, topic: hitch_vehicle_state_echo, qos: reliable_all}\n"
      << "    - {port: test.state, topic: hitch_vehicle_state, qos: reliable_all}\n"
      << "    - {port: tractor.plan, topic: hitch_plan_tractor, qos: reliable_all}\n"
      << "    - {port: trailer.plan, topic: hitch_plan_trailer, qos: reliable_all}\n"
      << "  subscribe:\n"
      << "    - {port: supervisor.controller_command, topic: hitch_control_command, qos: controller}\n"
      << "    - {port: supervisor.operator_command, topic: hitch_operator_command, qos: reliable_all}\n"
      << "    - {port: operator.events, topic: hitch_event, qos: reliable_all}\n"
      << "    - {port: echo.state_in, topic: hitch_vehicle_state, qos: reliable_all}\n"
      << "    - {port: test.state_echo, topic: hitch_vehicle_state_echo, qos: reliable_all}\n"
      << "    - {port: trailer.tractor_plan, topic: hitch_plan_tractor, qos: reliable_all}\n"
      << "    - {port: tractor.trailer_plan, topic: hitch_plan_trailer, qos: reliable_all}\n"
      << "    - {port: monitor.status, topic: hitch_supervisor_status, qos: latest}\n"
      << "    - {port: monitor.standby_status, topic: hitch_standby_status, qos: latest}\n"
      << "    - {port: monitor.command, topic: hitch_control_command, qos: controller}\n"
      << "    - {port: monitor.events, topic: hitch_event, qos: reliable_all}\n"
      << "supervisor:\n"
      << "  can: {transport: userspace, socket: " << system.can_socket << ", node: supervisor}\n"
      << "  dbc: " << HITCH_DBC_PATH << "\n"
      << "  key_file: " << system.key_path << "\n"
      << "  log: " << system.log_path << "\n"
      << "  loop_period_s: 0.01\n";
  return system;
}

inline void remove_test_system(const TestSystem& system) {
  for (const std::string& file : {system.config_path, system.can_socket, system.key_path, system.log_path}) ::unlink(file.c_str());
  if (!system.security_dir.empty()) std::filesystem::remove_all(system.security_dir);
  ::rmdir(system.dir.c_str());
}

// A child running hitch_dds_node with args; killed (SIGKILL) when the object goes.
class ChildProcess {
 public:
  explicit ChildProcess(std::vector<std::string> args) {
    std::vector<char*> argv;
    std::string program = HITCH_DDS_NODE;
    argv.push_back(program.data());
    for (std::string& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, HITCH_DDS_NODE, nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~ChildProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  bool running() const { return pid_ > 0; }
  // Sends sig and reaps the child; returns its exit status as waitpid reports it.
  int signal_and_wait(int sig) {
    int status = -1;
    if (pid_ > 0) {
      ::kill(pid_, sig);
      ::waitpid(pid_, &status, 0);
      pid_ = -1;
    }
    return status;
  }

 private:
  pid_t pid_ = -1;
};

}  // namespace hitch::dds_test
