#include "hil/campaign/process_pool.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

extern char** environ;

namespace hitch::hil::campaign {
namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  std::size_t index = 0;
  pid_t pid = 0;
  Clock::time_point started;
  bool killed_for_time = false;
};

ChildResult spawn(const ChildJob& job, pid_t& pid) {
  ChildResult result;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, job.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const auto& a : job.argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int status = job.argv.empty() ? EINVAL : ::posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (status != 0) {
    result.error = "cannot start " + (job.argv.empty() ? std::string("(no command)") : job.argv[0]) + ": " +
                   std::strerror(status);
    return result;
  }
  result.started = true;
  return result;
}

}  // namespace

std::string ChildResult::describe() const {
  if (!started) return error;
  if (interrupted) return "interrupted";
  if (timed_out) return "timed out after " + std::to_string(static_cast<long>(wall_time_s)) + " s";
  if (exited) return "exit " + std::to_string(exit_code);
  return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
}

std::vector<ChildResult> run_children(const std::vector<ChildJob>& jobs, const PoolOptions& options,
                                      const std::function<void(std::size_t, const ChildResult&)>& on_done) {
  std::vector<ChildResult> results(jobs.size());
  std::vector<Running> running;
  const std::size_t width = static_cast<std::size_t>(options.jobs < 1 ? 1 : options.jobs);
  std::size_t next = 0;
  bool stopping = false;
  bool killed_after_grace = false;
  Clock::time_point stop_seen;
  const auto stop_requested = [&] { return options.stop != nullptr && options.stop->load() != 0; };
  while ((next < jobs.size() && !stopping) || !running.empty()) {
    if (!stopping && stop_requested()) {
      stopping = true;
      stop_seen = Clock::now();
      for (const auto& r : running) ::kill(r.pid, SIGTERM);
    }
    if (stopping && !killed_after_grace &&
        std::chrono::duration<double>(Clock::now() - stop_seen).count() > options.stop_grace_s) {
      for (const auto& r : running) ::kill(r.pid, SIGKILL);
      killed_after_grace = true;
    }
    while (!stopping && next < jobs.size() && running.size() < width) {
      pid_t pid = 0;
      results[next] = spawn(jobs[next], pid);
      if (results[next].started) {
        running.push_back({next, pid, Clock::now(), false});
      } else if (on_done) {
        on_done(next, results[next]);
      }
      ++next;
    }
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t done = ::waitpid(it->pid, &status, WNOHANG);
      const double elapsed_s = std::chrono::duration<double>(Clock::now() - it->started).count();
      if (done < 0 && errno == EINTR) {
        ++it;
        continue;
      }
      if (done == 0) {
        if (!it->killed_for_time && elapsed_s > options.time_limit_s) {
          ::kill(it->pid, SIGKILL);
          it->killed_for_time = true;
        }
        ++it;
        continue;
      }
      ChildResult& result = results[it->index];
      result.wall_time_s = elapsed_s;
      if (done < 0) {
        result.error = std::string("waitpid: ") + std::strerror(errno);
        result.started = false;
      } else if (WIFEXITED(status)) {
        result.exited = true;
        result.exit_code = WEXITSTATUS(status);
      } else if (WIFSIGNALED(status)) {
        result.signal = WTERMSIG(status);
        result.timed_out = it->killed_for_time;
      }
      result.interrupted = (stopping || stop_requested()) && !(result.exited && result.exit_code == 0);
      if (on_done) on_done(it->index, result);
      it = running.erase(it);
      reaped = true;
    }
    if (!reaped && !running.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return results;
}

}  // namespace hitch::hil::campaign
