#include "app/foxglove_bridge/ws_server.hpp"

#define ASIO_STANDALONE
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <map>

namespace hitch::foxglove_bridge {

using Server = websocketpp::server<websocketpp::config::asio>;
using Connection = Server::connection_ptr;

struct WsServer::Impl {
  Server server;
  WsServerOptions options;
  WsHandlers handlers;
  std::map<ClientId, websocketpp::connection_hdl> clients;
  std::map<const void*, ClientId> ids;  // by the connection's address
  ClientId next_id = 1;
  unsigned short bound_port = 0;

  Connection connection(ClientId client) {
    const auto it = clients.find(client);
    if (it == clients.end()) return nullptr;
    std::error_code ec;
    auto c = server.get_con_from_hdl(it->second, ec);
    return ec ? nullptr : c;
  }
  ClientId id_of(websocketpp::connection_hdl hdl) {
    const auto it = ids.find(hdl.lock().get());
    return it == ids.end() ? 0 : it->second;
  }
};

WsServer::WsServer() : impl_(std::make_unique<Impl>()) {}
WsServer::~WsServer() = default;

bool WsServer::listen(const WsServerOptions& options, WsHandlers handlers, std::string& error) {
  Impl& m = *impl_;
  m.options = options;
  m.handlers = std::move(handlers);
  Server& s = m.server;
  s.clear_access_channels(websocketpp::log::alevel::all);
  s.clear_error_channels(websocketpp::log::elevel::all);
  std::error_code ec;
  s.init_asio(ec);
  if (ec) {
    error = "cannot start the network I/O: " + ec.message();
    return false;
  }
  s.set_reuse_addr(true);
  s.set_max_message_size(options.max_message_bytes);
  s.set_validate_handler([&m](websocketpp::connection_hdl hdl) {
    auto c = m.server.get_con_from_hdl(hdl);
    for (const auto& p : c->get_requested_subprotocols()) {
      if (p == m.options.subprotocol) {
        c->select_subprotocol(p);
        return true;
      }
    }
    c->set_status(websocketpp::http::status_code::bad_request);
    c->set_body("this server speaks the WebSocket subprotocol " + m.options.subprotocol + "\n");
    return false;
  });
  s.set_open_handler([&m](websocketpp::connection_hdl hdl) {
    const ClientId id = m.next_id++;
    m.clients[id] = hdl;
    m.ids[hdl.lock().get()] = id;
    if (m.handlers.on_open) m.handlers.on_open(id);
  });
  auto gone = [&m](websocketpp::connection_hdl hdl) {
    const ClientId id = m.id_of(hdl);
    if (id == 0) return;
    m.ids.erase(hdl.lock().get());
    m.clients.erase(id);
    if (m.handlers.on_close) m.handlers.on_close(id);
  };
  s.set_close_handler(gone);
  s.set_fail_handler(gone);
  s.set_message_handler([&m](websocketpp::connection_hdl hdl, Server::message_ptr msg) {
    const ClientId id = m.id_of(hdl);
    if (id == 0 || !m.handlers.on_message) return;
    m.handlers.on_message(id, msg->get_payload(), msg->get_opcode() == websocketpp::frame::opcode::binary);
  });
  s.set_http_handler([&m](websocketpp::connection_hdl hdl) {
    auto c = m.server.get_con_from_hdl(hdl);
    HttpResponse r;
    if (m.handlers.on_http) r = m.handlers.on_http(c->get_request().get_method(), c->get_resource());
    c->set_status(static_cast<websocketpp::http::status_code::value>(r.status));
    c->replace_header("Content-Type", r.content_type);
    c->replace_header("Cache-Control", "no-store");
    // websocketpp closes the connection after the response: say so, or a client reusing it
    // for its next request sees the close instead of an answer.
    c->replace_header("Connection", "close");
    c->set_body(r.body);
  });
  asio::ip::address address = asio::ip::make_address(options.bind_address, ec);
  if (ec) {
    error = "--bind " + options.bind_address + ": not an IP address";
    return false;
  }
  s.listen(asio::ip::tcp::endpoint(address, options.port), ec);
  if (ec) {
    error = "cannot listen on " + options.bind_address + ":" + std::to_string(options.port) + ": " + ec.message();
    return false;
  }
  s.start_accept(ec);
  if (ec) {
    error = "cannot accept connections: " + ec.message();
    return false;
  }
  asio::error_code aec;
  const auto endpoint = s.get_local_endpoint(aec);
  m.bound_port = aec ? options.port : endpoint.port();
  return true;
}

unsigned short WsServer::port() const noexcept { return impl_->bound_port; }

void WsServer::run_for(std::chrono::milliseconds duration) {
  auto& io = impl_->server.get_io_service();
  if (io.stopped()) io.restart();
  io.run_for(duration);
}

SendResult WsServer::send(ClientId client, const std::string& payload, bool binary) {
  auto c = impl_->connection(client);
  if (!c || c->get_state() != websocketpp::session::state::open) return SendResult::kGone;
  if (c->get_buffered_amount() + payload.size() > impl_->options.max_buffered_bytes) return SendResult::kBackedUp;
  const auto ec = c->send(payload, binary ? websocketpp::frame::opcode::binary : websocketpp::frame::opcode::text);
  return ec ? SendResult::kGone : SendResult::kSent;
}

std::size_t WsServer::buffered_bytes(ClientId client) const {
  auto c = impl_->connection(client);
  return c ? c->get_buffered_amount() : 0;
}

void WsServer::close(ClientId client, std::uint16_t code, const std::string& reason) {
  auto c = impl_->connection(client);
  if (!c) return;
  std::error_code ec;
  c->close(code, reason, ec);
}

void WsServer::shut_down(std::chrono::milliseconds grace) {
  Impl& m = *impl_;
  std::error_code ec;
  m.server.stop_listening(ec);
  for (const auto& [id, hdl] : std::map<ClientId, websocketpp::connection_hdl>(m.clients)) {
    m.server.close(hdl, websocketpp::close::status::going_away, "server shutting down", ec);
  }
  const auto end = std::chrono::steady_clock::now() + grace;
  while (!m.clients.empty() && std::chrono::steady_clock::now() < end) run_for(std::chrono::milliseconds(10));
}

}  // namespace hitch::foxglove_bridge
