#pragma once
// A child process (the trailer process spawned by the tractor side, or by a test): started with
// posix_spawn, ended with a signal and reaped. The destructor kills (SIGKILL) a child still running.
#include <sys/types.h>

#include <string>
#include <vector>

namespace hitch::distributed {

class ChildProcess {
 public:
  ChildProcess(const std::string& program, const std::vector<std::string>& args);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const noexcept { return pid_ > 0; }
  pid_t pid() const noexcept { return pid_; }
  // Sends sig, waits for the child and returns its waitpid status (-1 when not running).
  int signal_and_wait(int sig) noexcept;
  // True while the child has not exited (reaps it if it has).
  bool running() noexcept;

 private:
  pid_t pid_ = -1;
};

}  // namespace hitch::distributed
