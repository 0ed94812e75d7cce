#pragma once
// Runs child processes, at most `jobs` at a time, each with stdout and stderr into its own log
// file. A child that crashes, exits non-zero or outlives its time limit (then killed with
// SIGKILL) is a result like any other: the pool goes on with the rest. Children are reaped by
// pid, polling every 10 ms, so other children of the calling process are left alone.
//
// Stopping (SIGINT/SIGTERM of the caller, which sets `stop`): no child is started any more, the
// running ones get SIGTERM (and SIGKILL after stop_grace_s), and each one that did not exit 0
// is reported with interrupted set, so the caller can tell it from a run that failed by itself.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace hitch::hil::campaign {

struct ChildJob {
  std::vector<std::string> argv;  // argv[0] is the executable's path
  std::string log_path;
};

struct ChildResult {
  bool started = false;
  bool exited = false;     // exited normally (then exit_code holds its status)
  int exit_code = -1;
  int signal = 0;          // the signal that ended it, 0 when it exited
  bool timed_out = false;  // killed because it ran longer than the limit
  bool interrupted = false;  // ended, other than by exit 0, after the pool was told to stop
  double wall_time_s = 0.0;
  std::string error;       // why it could not be started
  std::string describe() const;  // "exit 0", "killed by signal 11", "timed out after 300 s" ...
};

struct PoolOptions {
  int jobs = 1;
  double time_limit_s = 600.0;
  const std::atomic<int>* stop = nullptr;  // non-zero: stop (the signal's number, or any)
  double stop_grace_s = 10.0;
};

// on_done is called on the calling thread as each child ends, with its index in jobs; jobs never
// started because the pool was stopped get no call and keep started == false.
std::vector<ChildResult> run_children(const std::vector<ChildJob>& jobs, const PoolOptions& options,
                                      const std::function<void(std::size_t, const ChildResult&)>& on_done);

}  // namespace hitch::hil::campaign
