#pragma once
// The Foxglove WebSocket protocol (foxglove.websocket.v1) over WsServer: serverInfo, advertise
// and advertiseServices on connect, subscribe/unsubscribe, message data frames, service calls.
// Every client's mistakes are answered on its own connection (a status message of level
// ERROR, or serviceCallFailure for a call) and touch no one else; a client that keeps sending
// garbage (kMaxProtocolErrors) is closed with 1008. A client that does not read has its
// messages dropped once its queue is full (WsServerOptions::max_buffered_bytes), logged on
// stderr when it starts and when it reads again; the others are served as before. Single-threaded: everything runs inside
// run_for, on the caller's thread; a service call's handler runs on a thread of its own so a
// slow command never holds up the messages.
#include <chrono>
#include <cstdint>
#include <functional>
#include <future>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/foxglove_bridge/ws_server.hpp"

namespace hitch::foxglove_bridge {

struct ChannelAdvert {
  std::string topic;
  std::string schema_name;
  std::string schema;  // JSON Schema text
};

struct ServiceAdvert {
  std::string name;
  std::string type;
  std::string request_schema_name, request_schema;
  std::string response_schema_name, response_schema;
  // Runs on its own thread with the parsed JSON request; returns the JSON response, or an
  // error text (the call fails with it).
  std::function<nlohmann::json(const nlohmann::json& request, std::string& error)> handle;
};

struct ServerCounters {
  std::uint64_t messages_sent = 0;
  std::uint64_t messages_dropped = 0;  // a client's queue was full
  std::uint64_t protocol_errors = 0;
  std::uint64_t service_calls = 0;
  std::uint64_t service_failures = 0;
};

class FoxgloveServer {
 public:
  static constexpr int kMaxProtocolErrors = 20;

  // Channel ids are the index in `channels` + 1, service ids the index in `services` + 1.
  bool start(const WsServerOptions& options, std::string name, std::vector<ChannelAdvert> channels,
             std::vector<ServiceAdvert> services,
             std::function<HttpResponse(const std::string& method, const std::string& path)> http, std::string& error);
  unsigned short port() const noexcept { return ws_.port(); }

  // Sends to every subscriber of the channel. A latched message is also kept and sent to each
  // later subscriber when it subscribes (the static scene, the newest status).
  void publish(std::size_t channel_index, std::uint64_t time_ns, const std::string& json, bool latched = false);
  bool has_subscribers(std::size_t channel_index) const;

  void run_for(std::chrono::milliseconds duration);
  void shut_down();

  const ServerCounters& counters() const noexcept { return counters_; }
  // The longest queue of bytes waiting for one client (at most WsServerOptions::max_buffered_bytes).
  std::size_t largest_queue_bytes() const;
  std::size_t clients() const noexcept { return clients_.size(); }

 private:
  struct Client {
    std::map<std::uint32_t, std::size_t> subscriptions;  // subscription id -> channel index
    int errors = 0;
    bool backed_up = false;        // its queue is full: messages to it are dropped (and logged once)
    std::uint64_t dropped = 0;     // while backed up
  };
  struct PendingCall {
    ClientId client;
    std::uint32_t service_id, call_id;
    std::future<std::pair<std::string, std::string>> result;  // (response JSON, error)
  };

  void on_open(ClientId id);
  void on_text(ClientId id, const std::string& text);
  void on_binary(ClientId id, const std::string& bytes);
  void protocol_error(ClientId id, const std::string& message);
  void status(ClientId id, int level, const std::string& message);
  void send_json(ClientId id, const nlohmann::json& j);
  void send_message_data(ClientId id, std::uint32_t subscription, std::uint64_t time_ns, const std::string& json);
  void call_failure(ClientId id, std::uint32_t service_id, std::uint32_t call_id, const std::string& message);
  void finish_calls();

  WsServer ws_;
  std::string name_;
  std::size_t queue_limit_bytes_ = 0;
  std::vector<ChannelAdvert> channels_;
  std::vector<ServiceAdvert> services_;
  std::map<ClientId, Client> clients_;
  std::map<std::size_t, std::pair<std::uint64_t, std::string>> latched_;
  std::vector<PendingCall> calls_;
  ServerCounters counters_;
};

}  // namespace hitch::foxglove_bridge
