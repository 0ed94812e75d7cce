// `hitch foxglove`: the Foxglove WebSocket bridge (foxglove.websocket.v1) over hitch's DDS
// topics, in a process of its own, and the bench page over HTTP on the same port
// (docs/foxglove.md). Read-only unless --allow-commands --key FILE.
#include <fmt/core.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/foxglove_bridge/bench_page.hpp"
#include "app/foxglove_bridge/dds_telemetry.hpp"
#include "app/foxglove_bridge/foxglove_server.hpp"
#include "app/foxglove_bridge/operator_service.hpp"
#include "contracts/path/path.hpp"
#include "framework/foxglove/foxglove_schemas.hpp"
#include "hil/plant/rich_plant_config.hpp"
#include "hil/run/live_faults.hpp"
#include "hil/scenario/scenario.hpp"
#include "tools/hitch/command_registry.hpp"
#include "tools/hitch/stop_signals.hpp"

namespace {

namespace fb = hitch::foxglove_bridge;

struct FoxgloveOptions {
  std::string config = "framework/dds/hitch-dds.yaml";
  std::string bind = "127.0.0.1";
  unsigned port = 8765;
  std::size_t client_queue_kib = 4096;
  bool allow_commands = false;
  std::string key;
  std::string operator_id = "foxglove";
  std::string scenario;
  std::string hil_out;
};

// The bench page's fault buttons: `hitch hil inject` as a service, for a real-time HIL on OUT.
fb::ServiceAdvert hil_inject_service(const std::string& hil_out, const std::string& token) {
  using nlohmann::json;
  fb::ServiceAdvert s;
  s.name = "/hitch/hil_inject";
  s.type = "hitch.HilInject";
  s.request_schema_name = "hitch.HilInjectRequest";
  s.request_schema = json({{"type", "object"},
                           {"properties",
                            {{"token", {{"type", "string"}}},
                             {"kind", {{"type", "string"}}},
                             {"fields", {{"type", "array"}, {"items", {{"type", "string"}}}}}}},
                           {"required", {"token", "kind"}}})
                         .dump();
  s.response_schema_name = "hitch.HilInjectResponse";
  s.response_schema = json({{"type", "object"},
                            {"properties", {{"accepted", {{"type", "boolean"}}}, {"result", {{"type", "string"}}},
                                            {"text", {{"type", "string"}}}}},
                            {"required", {"accepted", "result", "text"}}})
                          .dump();
  s.handle = [hil_out, token](const json& request, std::string& error) -> json {
    if (!fb::call_has_token(request, token, "fault injection")) {
      error = "refused: the call carries no valid token (the one `hitch foxglove` printed at start)";
      return {};
    }
    const std::string kind = request.contains("kind") && request["kind"].is_string() ? request["kind"].get<std::string>() : "";
    std::vector<std::string> fields;
    if (request.contains("fields") && request["fields"].is_array()) {
      for (const auto& f : request["fields"]) {
        if (f.is_string()) fields.push_back(f.get<std::string>());
      }
    }
    const auto outcome = hitch::hil::inject_live_fault(hil_out, kind, fields, 3.0);
    fmt::print(stderr, "hitch foxglove: fault injection {}: {}", kind, outcome.message);
    return {{"accepted", outcome.exit_code == 0},
            {"result", outcome.exit_code == 0 ? "injected" : outcome.exit_code == 2 ? "refused" : "no_hil"},
            {"text", outcome.message}};
  };
  return s;
}

int run_foxglove(const FoxgloveOptions& options) {
  std::string error;
  const auto settings = hitch::dds::load_dds_settings(options.config, error);
  if (!settings) {
    fmt::print(stderr, "hitch foxglove: {}\n", error);
    return 2;
  }
  if (options.allow_commands != !options.key.empty()) {
    fmt::print(stderr, "hitch foxglove: --allow-commands and --key FILE go together\n");
    return 2;
  }
  if (!options.hil_out.empty() && !options.allow_commands) {
    fmt::print(stderr, "hitch foxglove: --hil-out (fault injection) needs --allow-commands --key FILE (its calls carry the token)\n");
    return 2;
  }
  fb::SceneSettings scene;
  std::string static_scene;
  if (!options.scenario.empty()) {
    const auto load = hitch::hil::load_scenario_file(options.scenario);
    if (!load.ok()) {
      for (const auto& e : load.errors) fmt::print(stderr, "{}\n", e.to_string());
      return 2;
    }
    const auto& s = *load.scenario;
    std::string path_error;
    const auto built = hitch::reference::Path::create(s.path_start, s.segments, path_error);
    if (!built) {
      fmt::print(stderr, "{}: path: {}\n", options.scenario, path_error);
      return 2;
    }
    const hitch::reference::Path& path = *built;
    std::vector<hitch::foxglove::Point2> points;
    for (double at = 0.0; at < path.length_m(); at += 0.5) points.push_back({path.at(at).x_m, path.at(at).y_m});
    points.push_back({path.at(path.length_m()).x_m, path.at(path.length_m()).y_m});
    static_scene = hitch::foxglove::scene_path(0, points, s.corridor_m).dump();
    const auto& g = hitch::hil::rich_plant_config_from(s.plant, s.seed).geometry;
    scene.tractor_box = {g.tractor_wheelbase_m + 0.6, g.rear_track_m + 0.3, g.tractor_wheelbase_m / 2.0};
    scene.trailer_box = {g.rj2_to_trailer_axle_m + 0.6, g.rear_track_m + 0.3, g.rj2_to_trailer_axle_m / 2.0};
  }
  hitch::operator_io::CommandKey key;
  std::string token;
  std::vector<fb::ServiceAdvert> services;
  if (options.allow_commands) {
    if (!hitch::operator_io::load_key_file(options.key, key, error)) {
      fmt::print(stderr, "hitch foxglove: {}\n", error);
      return 2;
    }
    token = fb::make_session_token();
    if (token.empty()) {
      fmt::print(stderr, "hitch foxglove: no random source for the session token\n");
      return 1;
    }
    services.push_back(fb::operator_command_service(*settings, key, token, options.operator_id, options.config, options.key));
    if (!options.hil_out.empty()) services.push_back(hil_inject_service(options.hil_out, token));
  }
  fb::DdsTelemetry telemetry;
  if (!telemetry.open(*settings, scene, error)) {
    fmt::print(stderr, "hitch foxglove: {}\n", error);
    return 2;
  }
  std::vector<fb::ChannelAdvert> channels;
  for (const auto& c : hitch::foxglove::vehicle_channels()) {
    channels.push_back({c.topic, hitch::foxglove::schema_name(c.schema), hitch::foxglove::schema_text(c.schema)});
  }
  fb::WsServerOptions ws;
  ws.bind_address = options.bind;
  ws.port = static_cast<unsigned short>(options.port);
  ws.max_buffered_bytes = options.client_queue_kib * 1024;
  fb::FoxgloveServer server;
  if (!server.start(ws, "hitch", channels, std::move(services), fb::serve_bench_page, error)) {
    fmt::print(stderr, "hitch foxglove: {}\n", error);
    return 1;
  }
  const std::size_t scene_channel = 8;  // /scene in vehicle_channels()
  if (!static_scene.empty()) server.publish(scene_channel, 0, static_scene, true);
  hitch::cli::install_stop_signals();
  fmt::print("hitch foxglove: serving foxglove.websocket.v1 on ws://{}:{} and the bench page on http://{}:{}/\n",
             options.bind, server.port(), options.bind, server.port());
  if (!token.empty()) fmt::print("hitch foxglove: operator commands allowed; token {}\n", token);
  std::fflush(stdout);
  const fb::ChannelSink sink = [&server](std::size_t channel, std::uint64_t ns, const std::string& json, bool latched) {
    server.publish(channel, ns, json, latched);
  };
  while (!hitch::cli::stop_requested().load()) {
    server.run_for(std::chrono::milliseconds(5));
    telemetry.poll(sink);
  }
  server.shut_down();
  const auto& c = server.counters();
  fmt::print("hitch foxglove: stopped; {} messages sent, {} dropped for clients that did not read, {} protocol errors, "
             "{} service calls ({} failed)\n",
             c.messages_sent, c.messages_dropped, c.protocol_errors, c.service_calls, c.service_failures);
  std::fflush(stdout);
  return hitch::cli::exit_code_after_signals(0);
}

const bool registered = hitch::cli::register_command(
    "foxglove", "Serve the vehicle's DDS topics to Foxglove (WebSocket) and the bench page", [](CLI::App& sub) {
      auto options = std::make_shared<FoxgloveOptions>();
      sub.add_option("--config", options->config, "deployment file with the dds section")->capture_default_str();
      sub.add_option("--bind", options->bind, "address to listen on")->capture_default_str();
      sub.add_option("--port", options->port, "TCP port (0: any free port, printed)")
          ->check(CLI::Range(0, 65535))
          ->capture_default_str();
      sub.add_option("--client-queue-kib", options->client_queue_kib,
                     "bytes [KiB] queued for a client that does not read before its messages are dropped")
          ->check(CLI::Range(std::size_t{64}, std::size_t{1024 * 1024}))
          ->capture_default_str();
      sub.add_flag("--allow-commands", options->allow_commands,
                   "offer the operator commands as a service (needs --key; calls carry the printed token)");
      sub.add_option("--key", options->key, "operator key file the accepted commands are signed with");
      sub.add_option("--operator-id", options->operator_id, "operator id of the signed commands")->capture_default_str();
      sub.add_option("--hil-out", options->hil_out,
                     "a running real-time HIL's output folder: offer its fault injection (with --allow-commands)");
      sub.add_option("--scenario", options->scenario, "scenario file: draw its path and corridor, its bodies' sizes");
      sub.callback([options] { hitch::cli::set_exit_code(run_foxglove(*options)); });
    });

}  // namespace
