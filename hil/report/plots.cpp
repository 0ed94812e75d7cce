#include "hil/report/plots.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

extern char** environ;

namespace hitch::hil {
namespace {

std::string from_environment_or(const char* name, const char* fallback) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? value : fallback;
}

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.pop_back();
  return text;
}

// Runs argv[0] with argv, its stdout and stderr into one pipe; returns the exit status (or -1
// with error set when it could not be started or did not exit normally) and what it printed.
int run_capturing(const std::vector<std::string>& argv, std::string& printed, std::string& error) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) {
    error = std::string("pipe: ") + std::strerror(errno);
    return -1;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[1]);
  if (spawned != 0) {
    ::close(pipe_fds[0]);
    error = "cannot run " + argv[0] + ": " + std::strerror(spawned);
    return -1;
  }
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(pipe_fds[0], buffer, sizeof buffer);
    if (n > 0) {
      printed.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(pipe_fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      error = std::string("waitpid: ") + std::strerror(errno);
      return -1;
    }
  }
  if (!WIFEXITED(status)) {
    error = argv[0] + " was killed by signal " + std::to_string(WTERMSIG(status));
    return -1;
  }
  return WEXITSTATUS(status);
}

}  // namespace

bool write_run_plots(const std::string& out_dir, std::string& error) {
  const std::string python = from_environment_or("HITCH_PYTHON", HITCH_REPORT_PYTHON);
  const std::string script = from_environment_or("HITCH_REPORT_DIR", HITCH_REPORT_SOURCE_DIR) + "/plot_run.py";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(script, ec)) {
    error = "plot script " + script + " not found (HITCH_REPORT_DIR names its folder)";
    return false;
  }
  if (!std::filesystem::is_directory(out_dir, ec)) {
    error = "run folder " + out_dir + " does not exist";
    return false;
  }
  std::string printed;
  const int status = run_capturing({python, script, out_dir}, printed, error);
  if (status < 0) return false;
  if (status != 0) {
    error = trimmed(printed);
    if (error.empty()) error = script + " exited with status " + std::to_string(status);
    return false;
  }
  return true;
}

}  // namespace hitch::hil
