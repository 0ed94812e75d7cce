#pragma once
// An operator command sent by a `hitch command` process of its own, for `hitch foxglove` under
// DDS Security: a process's DDS domain has one identity, the bridge's (`bridge`, which may
// only read), so a command signed for the operator's identity (`operator-ID`) is published
// from a child process, exactly as the operator would from a shell. The child is this
// executable (/proc/self/exe); its exit code and output are the verdict.
#include <string>
#include <vector>

namespace hitch::foxglove_bridge {

struct CommandProcessOutcome {
  int exit_code = 2;  // hitch command's: 0 accepted, 1 refused, 3 no supervisor or no verdict, 2 error
  std::string output;  // its stdout and stderr, as printed
};

// Runs `hitch command ARGS...` and waits for it (it bounds its own wait: --timeout-s).
CommandProcessOutcome run_command_process(const std::vector<std::string>& args);

}  // namespace hitch::foxglove_bridge
