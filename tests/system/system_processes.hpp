#pragma once
// The processes of an end-to-end run, each a child of the test with its output in a file:
// the real-time HIL with an external vehicle, the vehicle graph, the standby supervisor, and
// one-shot CLI calls. Every child is killed (SIGKILL) when its object goes, so a failed
// assertion leaves nothing running.
#include <sys/types.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hitch::system_test {

std::int64_t monotonic_ns();
std::string read_file(const std::string& path);

class Child {
 public:
  // Runs HITCH_CLI with args; stdout and stderr go to log_path.
  Child(const std::vector<std::string>& args, const std::string& log_path);
  // Runs another program (a test helper) the same way.
  Child(const std::string& program, const std::vector<std::string>& args, const std::string& log_path);
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  bool started() const { return pid_ > 0; }
  bool exited();                      // reaps it if it has ended
  int kill_and_wait(int sig);         // waitpid status
  bool wait_exit(double timeout_s);   // true when it ended within the time
  int exit_code() const { return exit_code_; }
  const std::string& log_path() const { return log_path_; }

 private:
  pid_t pid_ = -1;
  int exit_code_ = -1;
  std::string log_path_;
};

// Runs HITCH_CLI with args to completion (at most timeout_s); its exit code, output in `output`.
int run_cli(const std::vector<std::string>& args, std::string& output, double timeout_s);

// A test's directory, DDS partition of its own, the deployment copies and the operator keys.
struct SystemRun {
  std::string dir;
  std::string hil_out;        // the HIL's out directory: can.sock, gps-tractor, gps-trailer, trace.csv
  std::string graph_yaml;     // hil-realtime.yaml with this run's partition
  std::string system_yaml;    // dds and supervisor sections for hitch supervisor, monitor, command
  std::string key_path;       // the operator key the graph and supervisor trust
  std::string wrong_key_path; // another key: its commands carry a bad tag
  std::string partition;
};
SystemRun make_system_run(const std::string& name);

// Starts the HIL and waits for "hil ready: OUT"; nullopt with `why` if it did not come up
// (why starts with "unsupported" when the HIL has no external-vehicle mode).
std::optional<std::string> start_hil(const SystemRun& run, std::unique_ptr<Child>& hil);

struct TraceRow {
  double t_s = 0, x_m = 0, y_m = 0;
};
// The complete rows of OUT/trace.csv so far (true tractor position).
std::vector<TraceRow> read_trace(const std::string& path);
// Distance the tractor moved over the last window_s of the trace.
double moved_over_last(const std::vector<TraceRow>& rows, double window_s);

}  // namespace hitch::system_test
