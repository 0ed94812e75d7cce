#pragma once
// The WebSocket and HTTP transport of `hitch foxglove` (websocketpp over standalone asio, one
// thread: the caller's, inside run_for). It knows nothing of Foxglove: clients are numbers,
// messages are bytes. What protects the other clients from a bad one:
//  - a frame over max_message_bytes closes that connection (1009, message too big);
//  - a client that does not read: send() refuses once its queue holds max_buffered_bytes (the
//    caller drops the message and may tell it), so a stalled client costs memory bounded by
//    that, never time;
//  - a WebSocket handshake without the subprotocol is refused (400).
// This header and ws_server.cpp are C++17: websocketpp 0.8 does not compile as C++20.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace hitch::foxglove_bridge {

using ClientId = std::uint64_t;

struct WsServerOptions {
  std::string bind_address = "127.0.0.1";
  unsigned short port = 8765;  // 0: any free port (port() says which)
  std::string subprotocol = "foxglove.websocket.v1";
  std::size_t max_message_bytes = 64 * 1024;
  std::size_t max_buffered_bytes = 4 * 1024 * 1024;
};

struct HttpResponse {
  int status = 404;
  std::string content_type = "text/plain; charset=utf-8";
  std::string body;
};

struct WsHandlers {
  std::function<void(ClientId)> on_open;
  std::function<void(ClientId)> on_close;
  std::function<void(ClientId, const std::string& payload, bool binary)> on_message;
  std::function<HttpResponse(const std::string& method, const std::string& path)> on_http;
};

enum class SendResult { kSent, kBackedUp, kGone };

class WsServer {
 public:
  WsServer();
  ~WsServer();
  WsServer(const WsServer&) = delete;
  WsServer& operator=(const WsServer&) = delete;

  bool listen(const WsServerOptions& options, WsHandlers handlers, std::string& error);
  unsigned short port() const noexcept;
  // Runs the I/O (accepts, reads, writes, handlers) for at most this long.
  void run_for(std::chrono::milliseconds duration);
  SendResult send(ClientId client, const std::string& payload, bool binary);
  void close(ClientId client, std::uint16_t code, const std::string& reason);
  std::size_t buffered_bytes(ClientId client) const;
  // Stops accepting and closes every connection (1001, going away), then runs the I/O until
  // the closes are written or the time is up.
  void shut_down(std::chrono::milliseconds grace);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hitch::foxglove_bridge
