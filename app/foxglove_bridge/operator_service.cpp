#include "app/foxglove_bridge/operator_service.hpp"

#include <fmt/core.h>

#include <openssl/crypto.h>
#include <openssl/rand.h>

#include "app/foxglove_bridge/command_process.hpp"
#include "app/operator/command_sender.hpp"
#include "framework/dds/participant.hpp"

namespace hitch::foxglove_bridge {
namespace {

using nlohmann::json;

const char* result_name(operator_io::CommandOutcome::Result r) {
  using R = operator_io::CommandOutcome::Result;
  switch (r) {
    case R::kAccepted: return "accepted";
    case R::kRefused: return "refused";
    case R::kNoSupervisor: return "no_supervisor";
    case R::kNoVerdict: return "no_verdict";
    case R::kError: return "error";
  }
  return "error";
}

}  // namespace

std::string make_session_token() {
  unsigned char bytes[16];
  if (RAND_bytes(bytes, sizeof bytes) != 1) return {};
  std::string out;
  for (unsigned char b : bytes) out += fmt::format("{:02x}", b);
  return out;
}

bool call_has_token(const json& request, const std::string& token, const char* service) {
  const std::string given =
      request.contains("token") && request["token"].is_string() ? request["token"].get<std::string>() : "";
  if (given.size() == token.size() && !token.empty() && CRYPTO_memcmp(given.data(), token.data(), token.size()) == 0) {
    return true;
  }
  fmt::print(stderr, "hitch foxglove: {} refused: {} token\n", service, given.empty() ? "no" : "wrong");
  return false;
}

ServiceAdvert operator_command_service(const dds::DdsSettings& settings, const operator_io::CommandKey& key,
                                       const std::string& token, const std::string& operator_id,
                                       const std::string& config_path, const std::string& key_path) {
  const bool secured = !dds::identity_directory(settings, "bridge").empty();
  ServiceAdvert s;
  s.name = "/hitch/operator_command";
  s.type = "hitch.OperatorCommand";
  s.request_schema_name = "hitch.OperatorCommandRequest";
  s.request_schema = json({{"type", "object"},
                           {"properties",
                            {{"token", {{"type", "string"}}},
                             {"command", {{"enum", {"engage", "resume", "ack", "stop", "mode"}}}},
                             {"mode", {{"type", "string"}}}}},
                           {"required", {"token", "command"}}})
                         .dump();
  s.response_schema_name = "hitch.OperatorCommandResponse";
  s.response_schema = json({{"type", "object"},
                            {"properties",
                             {{"accepted", {{"type", "boolean"}}},
                              {"result", {{"type", "string"}}},
                              {"text", {{"type", "string"}}},
                              {"sequence_number", {{"type", "integer"}}}}},
                            {"required", {"accepted", "result", "text"}}})
                          .dump();
  s.handle = [settings, key, token, operator_id, secured, config_path, key_path](const json& request,
                                                                                 std::string& error) -> json {
    if (!call_has_token(request, token, "operator command")) {
      error = "refused: the call carries no valid token (the one `hitch foxglove` printed at start)";
      return {};
    }
    const std::string word = request.contains("command") && request["command"].is_string() ? request["command"].get<std::string>() : "";
    operator_io::CommandRequest command;
    command.operator_id = operator_id;
    if (!operator_io::parse_command_kind(word, command.kind)) {
      error = "unknown command \"" + word + "\" (engage, resume, ack, stop, mode)";
      return {};
    }
    if (command.kind == hitch_msg_COMMAND_REQUEST_MODE) {
      if (!request.contains("mode") || !request["mode"].is_string()) {
        error = "command mode needs \"mode\": a supervisor mode name";
        return {};
      }
      command.mode = request["mode"].get<std::string>();
    }
    if (secured) {
      std::vector<std::string> args = {word};
      if (!command.mode.empty()) args.push_back(command.mode);
      args.insert(args.end(), {"--config", config_path, "--key", key_path, "--operator", operator_id});
      const auto run = run_command_process(args);
      const char* result = run.exit_code == 0   ? "accepted"
                           : run.exit_code == 1 ? "refused"
                           : run.exit_code == 3 ? (run.output.find("no supervisor") != std::string::npos ? "no_supervisor"
                                                                                                         : "no_verdict")
                                                : "error";
      fmt::print(stderr, "hitch foxglove: operator command {} {} (as operator-{}): {}\n", word, result, operator_id,
                 run.output);
      return {{"accepted", run.exit_code == 0}, {"result", result}, {"text", run.output}};
    }
    const auto outcome = operator_io::send_operator_command(settings, key, command);
    fmt::print(stderr, "hitch foxglove: operator command {} {}: {}\n", word, result_name(outcome.result), outcome.text);
    return {{"accepted", outcome.result == operator_io::CommandOutcome::Result::kAccepted},
            {"result", result_name(outcome.result)},
            {"text", outcome.text},
            {"sequence_number", outcome.sequence_number}};
  };
  return s;
}

}  // namespace hitch::foxglove_bridge
