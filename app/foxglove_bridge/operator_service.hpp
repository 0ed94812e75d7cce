#pragma once
// The operator commands as a Foxglove service, offered only with --allow-commands --key FILE:
// `/hitch/operator_command` takes {token, command: engage|resume|ack|stop|mode, mode} in JSON.
// A call whose token is not the one this process printed at start is refused (and logged on
// stderr) without reaching DDS; an accepted call is signed with the operator key and published
// like `hitch command`, and its response carries the supervisors' verdicts. Under DDS Security
// the operator's identity `operator-<--operator-id>` must exist (`hitch security add-operator`).
#include <string>

#include "app/foxglove_bridge/foxglove_server.hpp"
#include "components/operator/command_auth.hpp"
#include "framework/dds/dds_settings.hpp"

namespace hitch::foxglove_bridge {

// 128 random bits as 32 hex digits, from the kernel's random source.
std::string make_session_token();

// Whether a call's request carries the session token (compared in constant time); a refusal
// is logged on stderr naming the service.
bool call_has_token(const nlohmann::json& request, const std::string& token, const char* service);

// The key and the deployment as loaded, and as files (config_path, key_path): under DDS
// Security the command is sent by a `hitch command` process of its own
// (command_process.hpp), which opens the operator's identity `operator-<operator_id>`.
ServiceAdvert operator_command_service(const dds::DdsSettings& settings, const operator_io::CommandKey& key,
                                       const std::string& token, const std::string& operator_id,
                                       const std::string& config_path, const std::string& key_path);

}  // namespace hitch::foxglove_bridge
