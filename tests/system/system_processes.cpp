#include "tests/system/system_processes.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace hitch::system_test {

std::int64_t monotonic_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1000000000 + now.tv_nsec;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Child::Child(const std::vector<std::string>& args, const std::string& log_path) : Child(HITCH_CLI, args, log_path) {}

Child::Child(const std::string& program, const std::vector<std::string>& args, const std::string& log_path)
    : log_path_(log_path) {
  std::vector<std::string> owned{program};
  owned.insert(owned.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : owned) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  if (posix_spawn(&pid_, program.c_str(), &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
  posix_spawn_file_actions_destroy(&actions);
}

Child::~Child() {
  if (pid_ > 0) kill_and_wait(SIGKILL);
}

bool Child::exited() {
  if (pid_ <= 0) return true;
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) == pid_) {
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    pid_ = -1;
    return true;
  }
  return false;
}

int Child::kill_and_wait(int sig) {
  int status = -1;
  if (pid_ > 0) {
    ::kill(pid_, sig);
    ::waitpid(pid_, &status, 0);
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    pid_ = -1;
  }
  return status;
}

bool Child::wait_exit(double timeout_s) {
  const std::int64_t end = monotonic_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
  while (monotonic_ns() < end) {
    if (exited()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return exited();
}

int run_cli(const std::vector<std::string>& args, std::string& output, double timeout_s) {
  const std::string log = "/tmp/hitch-system-cli-" + std::to_string(::getpid()) + ".out";
  int code = -1;
  {
    Child child(args, log);
    if (child.wait_exit(timeout_s)) code = child.exit_code();
  }
  output = read_file(log);
  ::unlink(log.c_str());
  return code;
}

namespace {

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

}  // namespace

SystemRun make_system_run(const std::string& name) {
  SystemRun run;
  run.dir = "/tmp/hitch-system-" + name + "-" + std::to_string(::getpid());
  ::mkdir(run.dir.c_str(), 0700);
  run.hil_out = run.dir + "/hil";
  run.partition = "system-" + name + "-" + std::to_string(::getpid());
  run.graph_yaml = run.dir + "/graph.yaml";
  std::ofstream(run.graph_yaml) << replaced(read_file(HITCH_GRAPH_DEPLOYMENT), "partition: hitch", "partition: " + run.partition);
  run.key_path = run.dir + "/operator.key";
  run.wrong_key_path = run.dir + "/wrong.key";
  ::unlink(run.key_path.c_str());  // a second test in the same process makes its own keys
  ::unlink(run.wrong_key_path.c_str());
  run.system_yaml = run.dir + "/system.yaml";
  std::ofstream out(run.system_yaml);
  out << "dds:\n"
      << "  domain_id: 0\n"
      << "  partition: " << run.partition << "\n"
      << "  qos:\n"
      << "    controller: {reliability: reliable, depth: 1, deadline_s: 0.25, liveliness: automatic, lease_s: 0.3}\n"
      << "    telemetry: {reliability: best_effort, depth: 1, lifespan_s: 1.0}\n"
      << "    status: {reliability: reliable, depth: 1, durability: transient_local}\n"
      << "    stream: {reliability: reliable, history: keep_all}\n"
      << "  publish:\n"
      // The standby supervisor's status shares the graph's topic: the key `source` keeps them apart.
      << "    - {port: supervisor.status, topic: hitch_standby_status, qos: status}\n"
      << "    - {port: supervisor.events, topic: hitch_event, qos: stream}\n"
      << "    - {port: operator.command, topic: hitch_operator_command, qos: stream}\n"
      << "  subscribe:\n"
      << "    - {port: supervisor.controller_command, topic: hitch_control_command, qos: controller}\n"
      << "    - {port: supervisor.operator_command, topic: hitch_operator_command, qos: stream}\n"
      << "    - {port: operator.events, topic: hitch_event, qos: stream}\n"
      << "    - {port: monitor.state, topic: hitch_vehicle_state, qos: telemetry}\n"
      << "    - {port: monitor.command, topic: hitch_control_command, qos: controller}\n"
      << "    - {port: monitor.status, topic: hitch_supervisor_status, qos: status}\n"
      << "    - {port: monitor.standby_status, topic: hitch_standby_status, qos: status}\n"
      << "    - {port: monitor.health, topic: hitch_health_report, qos: telemetry}\n"
      << "    - {port: monitor.events, topic: hitch_event, qos: stream}\n"
      << "supervisor:\n"
      << "  can: {transport: userspace, socket: " << run.hil_out << "/can.sock, node: supervisor}\n"
      << "  dbc: " << HITCH_DBC_PATH << "\n"
      << "  key_file: " << run.key_path << "\n"
      << "  log: " << run.dir << "/supervisor.log\n"
      << "  loop_period_s: 0.01\n";
  return run;
}

std::optional<std::string> start_hil(const SystemRun& run, std::unique_ptr<Child>& hil) {
  // The HIL reads the vehicle's modes in the run's partition, as the vehicle's DDS configuration.
  hil = std::make_unique<Child>(std::vector<std::string>{"hil", "run", "--realtime", "--vehicle", "external", "--scenario",
                                                         HITCH_SYSTEM_SCENARIO, "--out", run.hil_out, "--no-plots",
                                                         "--dds-config", run.system_yaml},
                                run.dir + "/hil.log");
  const std::int64_t end = monotonic_ns() + 10'000'000'000;
  while (monotonic_ns() < end) {
    const std::string log = read_file(hil->log_path());
    if (log.find("hil ready: ") != std::string::npos) return std::nullopt;
    if (hil->exited()) {
      if (log.find("external") != std::string::npos && log.find("vehicle") != std::string::npos &&
          (log.find("unknown") != std::string::npos || log.find("not") != std::string::npos ||
           log.find("extras") != std::string::npos)) {
        return "unsupported: hitch hil run has no --vehicle external mode in this build: " + log;
      }
      return "the HIL exited before it was ready: " + log;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return "the HIL did not print 'hil ready' within 10 s: " + read_file(hil->log_path());
}

std::vector<TraceRow> read_trace(const std::string& path) {
  std::vector<TraceRow> rows;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (in.eof()) break;  // a line still being written
    TraceRow r;
    char mode[64];
    if (std::sscanf(line.c_str(), "%lf,%63[^,],%lf,%lf", &r.t_s, mode, &r.x_m, &r.y_m) == 4) rows.push_back(r);
  }
  return rows;
}

double moved_over_last(const std::vector<TraceRow>& rows, double window_s) {
  if (rows.empty()) return 0.0;
  const TraceRow& last = rows.back();
  for (auto it = rows.rbegin(); it != rows.rend(); ++it) {
    if (last.t_s - it->t_s >= window_s) return std::hypot(last.x_m - it->x_m, last.y_m - it->y_m);
  }
  return std::hypot(last.x_m - rows.front().x_m, last.y_m - rows.front().y_m);
}

}  // namespace hitch::system_test
