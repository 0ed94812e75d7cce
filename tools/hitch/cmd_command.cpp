// `hitch command engage|resume|ack|stop|mode NAME`: one signed operator command over DDS to
// the processes that take commands (the vehicle graph, the standby supervisor); prints each
// one's verdict. `hitch command keygen` makes a key.
// Exit code: 0 all accepted, 1 refused, 3 no supervisor or no verdict, 2 usage or setup error.
#include <fmt/core.h>

#include <cctype>
#include <cstdlib>
#include <memory>
#include <string>

#include "app/operator/command_sender.hpp"
#include "tools/hitch/command_registry.hpp"

namespace {

using hitch::operator_io::CommandOutcome;

struct CommandOptions {
  std::string action;
  std::string mode;
  std::string config = "framework/dds/hitch-dds.yaml";
  std::string key;
  std::string operator_id;
  double timeout_s = 5;
};

int run_command(const CommandOptions& options) {
  std::string error;
  if (options.key.empty()) {
    fmt::print(stderr, "hitch command: no key: give --key FILE or set HITCH_OPERATOR_KEY\n");
    return 2;
  }
  if (options.action == "keygen") {
    if (!hitch::operator_io::create_key_file(options.key, error)) {
      fmt::print(stderr, "hitch command: {}\n", error);
      return 2;
    }
    fmt::print("new operator key in {} (mode 0600); copy it to the supervisor's key_file\n", options.key);
    return 0;
  }
  hitch::operator_io::CommandRequest request;
  if (!hitch::operator_io::parse_command_kind(options.action, request.kind)) {
    fmt::print(stderr, "hitch command: unknown action '{}' (engage, resume, ack, stop, mode NAME, keygen)\n", options.action);
    return 2;
  }
  if ((request.kind == hitch_msg_COMMAND_REQUEST_MODE) != !options.mode.empty()) {
    fmt::print(stderr, "hitch command: a mode NAME goes with 'mode' and only with it\n");
    return 2;
  }
  // Mode names are the supervisor's (COOPERATIVE, ...); the operator may type them in any case.
  request.mode = options.mode;
  for (char& c : request.mode) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  request.timeout_s = options.timeout_s;
  const char* user = std::getenv("USER");
  request.operator_id = !options.operator_id.empty() ? options.operator_id : user != nullptr ? user : "operator";
  const auto settings = hitch::dds::load_dds_settings(options.config, error);
  hitch::operator_io::CommandKey key;
  if (!settings || !hitch::operator_io::load_key_file(options.key, key, error)) {
    fmt::print(stderr, "hitch command: {}\n", error);
    return 2;
  }
  const CommandOutcome outcome = hitch::operator_io::send_operator_command(*settings, key, request);
  switch (outcome.result) {
    case CommandOutcome::Result::kAccepted: fmt::print("{}\n", outcome.text); return 0;
    case CommandOutcome::Result::kRefused: fmt::print("{}\n", outcome.text); return 1;
    case CommandOutcome::Result::kNoSupervisor:
    case CommandOutcome::Result::kNoVerdict: fmt::print(stderr, "hitch command: {}\n", outcome.text); return 3;
    case CommandOutcome::Result::kError: break;
  }
  fmt::print(stderr, "hitch command: {}\n", outcome.text);
  return 2;
}

const bool registered = hitch::cli::register_command(
    "command", "Send a signed operator command to the supervisor: engage, resume, ack, stop, mode NAME (or keygen)",
    [](CLI::App& sub) {
      auto options = std::make_shared<CommandOptions>();
      const char* key = std::getenv("HITCH_OPERATOR_KEY");
      if (key != nullptr) options->key = key;
      sub.add_option("action", options->action, "engage, resume, ack, stop, mode, keygen")->required();
      sub.add_option("mode", options->mode, "for 'mode': a supervisor mode name (cooperative, centralized, decentralized; any case)");
      sub.add_option("--config", options->config, "deployment file with the dds section")->capture_default_str();
      sub.add_option("--key", options->key, "operator key file, owner-only (default: $HITCH_OPERATOR_KEY)");
      sub.add_option("--operator", options->operator_id, "operator name carried in the command (default: $USER)");
      sub.add_option("--timeout-s", options->timeout_s, "wait this long for the supervisor")->capture_default_str();
      sub.callback([options] { hitch::cli::set_exit_code(run_command(*options)); });
    });

}  // namespace
