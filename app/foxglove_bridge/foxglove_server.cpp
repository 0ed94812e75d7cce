#include "app/foxglove_bridge/foxglove_server.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cstring>

namespace hitch::foxglove_bridge {
namespace {

using nlohmann::json;

constexpr std::uint8_t kMessageData = 0x01;          // server -> client
constexpr std::uint8_t kServiceCallResponse = 0x03;  // server -> client
constexpr std::uint8_t kClientMessageData = 0x01;    // client -> server
constexpr std::uint8_t kServiceCallRequest = 0x02;   // client -> server
constexpr int kError = 2;

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
}
void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
}
std::uint32_t get_u32(const std::string& in, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(in[at + static_cast<std::size_t>(i)]);
  return v;
}

// A JSON number that is a non-negative integer fitting in 32 bits.
bool u32_into(const json& j, std::uint32_t& out) {
  if (j.is_number_unsigned()) {
    const auto v = j.get<std::uint64_t>();
    if (v > 0xFFFFFFFFU) return false;
    out = static_cast<std::uint32_t>(v);
    return true;
  }
  if (!j.is_number_integer()) return false;
  const auto v = j.get<std::int64_t>();
  if (v < 0 || v > 0xFFFFFFFF) return false;
  out = static_cast<std::uint32_t>(v);
  return true;
}

}  // namespace

bool FoxgloveServer::start(const WsServerOptions& options, std::string name, std::vector<ChannelAdvert> channels,
                           std::vector<ServiceAdvert> services,
                           std::function<HttpResponse(const std::string&, const std::string&)> http, std::string& error) {
  name_ = std::move(name);
  queue_limit_bytes_ = options.max_buffered_bytes;
  channels_ = std::move(channels);
  services_ = std::move(services);
  WsHandlers handlers;
  handlers.on_open = [this](ClientId id) { on_open(id); };
  handlers.on_close = [this](ClientId id) { clients_.erase(id); };
  handlers.on_message = [this](ClientId id, const std::string& payload, bool binary) {
    if (binary) {
      on_binary(id, payload);
    } else {
      on_text(id, payload);
    }
  };
  handlers.on_http = std::move(http);
  return ws_.listen(options, std::move(handlers), error);
}

void FoxgloveServer::send_json(ClientId id, const json& j) { ws_.send(id, j.dump(), false); }

void FoxgloveServer::status(ClientId id, int level, const std::string& message) {
  send_json(id, {{"op", "status"}, {"level", level}, {"message", message}});
}

void FoxgloveServer::protocol_error(ClientId id, const std::string& message) {
  ++counters_.protocol_errors;
  auto it = clients_.find(id);
  if (it == clients_.end()) return;
  status(id, kError, message);
  if (++it->second.errors >= kMaxProtocolErrors) {
    ws_.close(id, 1008, "too many protocol errors");
  }
}

void FoxgloveServer::on_open(ClientId id) {
  clients_[id] = Client{};
  json capabilities = json::array();
  if (!services_.empty()) capabilities.push_back("services");
  send_json(id, {{"op", "serverInfo"},
                 {"name", name_},
                 {"capabilities", capabilities},
                 {"supportedEncodings", {"json"}},
                 {"metadata", {{"product", "hitch"}}}});
  json adverts = json::array();
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    adverts.push_back({{"id", i + 1},
                       {"topic", channels_[i].topic},
                       {"encoding", "json"},
                       {"schemaName", channels_[i].schema_name},
                       {"schema", channels_[i].schema},
                       {"schemaEncoding", "jsonschema"}});
  }
  send_json(id, {{"op", "advertise"}, {"channels", adverts}});
  if (!services_.empty()) {
    json list = json::array();
    for (std::size_t i = 0; i < services_.size(); ++i) {
      const auto& s = services_[i];
      list.push_back({{"id", i + 1},
                      {"name", s.name},
                      {"type", s.type},
                      {"request",
                       {{"encoding", "json"}, {"schemaName", s.request_schema_name}, {"schemaEncoding", "jsonschema"},
                        {"schema", s.request_schema}}},
                      {"response",
                       {{"encoding", "json"}, {"schemaName", s.response_schema_name}, {"schemaEncoding", "jsonschema"},
                        {"schema", s.response_schema}}}});
    }
    send_json(id, {{"op", "advertiseServices"}, {"services", list}});
  }
}

void FoxgloveServer::on_text(ClientId id, const std::string& text) {
  auto it = clients_.find(id);
  if (it == clients_.end()) return;
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return protocol_error(id, "malformed message: not a JSON object");
  if (!j.contains("op") || !j["op"].is_string()) return protocol_error(id, "malformed message: no \"op\"");
  const std::string op = j["op"].get<std::string>();
  Client& client = it->second;
  if (op == "subscribe") {
    if (!j.contains("subscriptions") || !j["subscriptions"].is_array()) {
      return protocol_error(id, "subscribe: \"subscriptions\" must be an array");
    }
    for (const auto& s : j["subscriptions"]) {
      std::uint32_t sub = 0;
      std::uint32_t channel = 0;
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !u32_into(s["id"], sub) ||
          !u32_into(s["channelId"], channel)) {
        protocol_error(id, "subscribe: each subscription needs an integer \"id\" and \"channelId\"");
        continue;
      }
      if (channel == 0 || channel > channels_.size()) {
        protocol_error(id, fmt::format("subscribe: unknown channel id {}", channel));
        continue;
      }
      if (client.subscriptions.count(sub) != 0) {
        protocol_error(id, fmt::format("subscribe: subscription id {} is already in use", sub));
        continue;
      }
      const std::size_t index = channel - 1U;
      client.subscriptions[sub] = index;
      if (const auto l = latched_.find(index); l != latched_.end()) {
        send_message_data(id, sub, l->second.first, l->second.second);
      }
    }
    return;
  }
  if (op == "unsubscribe") {
    if (!j.contains("subscriptionIds") || !j["subscriptionIds"].is_array()) {
      return protocol_error(id, "unsubscribe: \"subscriptionIds\" must be an array");
    }
    for (const auto& s : j["subscriptionIds"]) {
      std::uint32_t sub = 0;
      if (!u32_into(s, sub) || client.subscriptions.erase(sub) == 0) {
        protocol_error(id, fmt::format("unsubscribe: unknown subscription id {}", s.dump()));
      }
    }
    return;
  }
  protocol_error(id, "unsupported operation \"" + op + "\" (this server offers " +
                         (services_.empty() ? std::string("subscriptions only") : std::string("subscriptions and services")) +
                         ")");
}

void FoxgloveServer::call_failure(ClientId id, std::uint32_t service_id, std::uint32_t call_id,
                                  const std::string& message) {
  ++counters_.service_failures;
  send_json(id, {{"op", "serviceCallFailure"}, {"serviceId", service_id}, {"callId", call_id}, {"message", message}});
}

void FoxgloveServer::on_binary(ClientId id, const std::string& bytes) {
  if (clients_.count(id) == 0) return;
  if (bytes.empty()) return protocol_error(id, "empty binary message");
  const auto opcode = static_cast<std::uint8_t>(bytes[0]);
  if (opcode == kClientMessageData) return protocol_error(id, "client publishing is not offered by this server");
  if (opcode != kServiceCallRequest) return protocol_error(id, fmt::format("unknown binary opcode 0x{:02x}", opcode));
  if (bytes.size() < 13) return protocol_error(id, "service call request: shorter than its header");
  const std::uint32_t service_id = get_u32(bytes, 1);
  const std::uint32_t call_id = get_u32(bytes, 5);
  const std::uint32_t encoding_length = get_u32(bytes, 9);
  if (encoding_length > bytes.size() - 13) return protocol_error(id, "service call request: encoding longer than the message");
  const std::string encoding = bytes.substr(13, encoding_length);
  const std::string payload = bytes.substr(13 + encoding_length);
  ++counters_.service_calls;
  if (service_id == 0 || service_id > services_.size()) {
    return call_failure(id, service_id, call_id, fmt::format("unknown service id {}", service_id));
  }
  if (encoding != "json") return call_failure(id, service_id, call_id, "unsupported encoding \"" + encoding + "\" (json)");
  const json request = json::parse(payload, nullptr, false);
  if (request.is_discarded()) return call_failure(id, service_id, call_id, "malformed request: not JSON");
  const auto& handle = services_[service_id - 1U].handle;
  calls_.push_back({id, service_id, call_id, std::async(std::launch::async, [handle, request] {
                      std::string error;
                      json response = handle(request, error);
                      return std::make_pair(error.empty() ? response.dump() : std::string(), error);
                    })});
}

void FoxgloveServer::finish_calls() {
  for (auto it = calls_.begin(); it != calls_.end();) {
    if (it->result.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
      ++it;
      continue;
    }
    const auto [response, error] = it->result.get();
    if (clients_.count(it->client) != 0) {
      if (!error.empty()) {
        call_failure(it->client, it->service_id, it->call_id, error);
      } else {
        std::string frame;
        frame.push_back(static_cast<char>(kServiceCallResponse));
        put_u32(frame, it->service_id);
        put_u32(frame, it->call_id);
        put_u32(frame, 4);
        frame += "json";
        frame += response;
        ws_.send(it->client, frame, true);
      }
    }
    it = calls_.erase(it);
  }
}

void FoxgloveServer::send_message_data(ClientId id, std::uint32_t subscription, std::uint64_t time_ns,
                                       const std::string& payload) {
  std::string frame;
  frame.reserve(13 + payload.size());
  frame.push_back(static_cast<char>(kMessageData));
  put_u32(frame, subscription);
  put_u64(frame, time_ns);
  frame += payload;
  Client& client = clients_[id];
  switch (ws_.send(id, frame, true)) {
    case SendResult::kSent:
      ++counters_.messages_sent;
      // Back once its queue is down to half the limit, so that a client hovering at the
      // limit is not logged at every message.
      if (client.backed_up && ws_.buffered_bytes(id) <= queue_limit_bytes_ / 2) {
        fmt::print(stderr, "hitch foxglove: client {} reads again; {} messages were dropped for it\n", id, client.dropped);
        client.backed_up = false;
        client.dropped = 0;
      }
      break;
    case SendResult::kBackedUp:
      ++counters_.messages_dropped;
      if (!client.backed_up) {
        fmt::print(stderr, "hitch foxglove: client {} is not reading: {} bytes wait for it; its messages are dropped\n",
                   id, ws_.buffered_bytes(id));
      }
      client.backed_up = true;
      ++client.dropped;
      break;
    case SendResult::kGone:
      break;
  }
}

void FoxgloveServer::publish(std::size_t channel_index, std::uint64_t time_ns, const std::string& payload, bool latched) {
  if (latched) latched_[channel_index] = {time_ns, payload};
  for (auto& [id, client] : clients_) {
    for (const auto& [sub, index] : client.subscriptions) {
      if (index == channel_index) send_message_data(id, sub, time_ns, payload);
    }
  }
}

std::size_t FoxgloveServer::largest_queue_bytes() const {
  std::size_t largest = 0;
  for (const auto& [id, client] : clients_) largest = std::max(largest, ws_.buffered_bytes(id));
  return largest;
}

bool FoxgloveServer::has_subscribers(std::size_t channel_index) const {
  for (const auto& [id, client] : clients_) {
    for (const auto& [sub, index] : client.subscriptions) {
      if (index == channel_index) return true;
    }
  }
  return false;
}

void FoxgloveServer::run_for(std::chrono::milliseconds duration) {
  ws_.run_for(duration);
  finish_calls();
}

void FoxgloveServer::shut_down() {
  for (auto& call : calls_) call.result.wait();
  finish_calls();
  ws_.shut_down(std::chrono::milliseconds(500));
}

}  // namespace hitch::foxglove_bridge
