// The protocol layer of `hitch foxglove` (foxglove.websocket.v1) byte by byte, against
// FoxgloveServer on a loopback port with a client that speaks raw WebSocket frames: what a
// client gets on connect, every client operation and each way to get it wrong, the binary
// frames' layout (opcode, ids and timestamp little-endian), service calls and their token
// check, oversized frames and handshakes, and the HTTP side's path check.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/foxglove_bridge/bench_page.hpp"
#include "app/foxglove_bridge/operator_service.hpp"
#include "app/foxglove_bridge/test/raw_ws_client.hpp"
#include "app/foxglove_bridge/test/server_fixture.hpp"

namespace hitch::foxglove_bridge::test {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

constexpr const char* kToken = "00112233445566778899aabbccddeeff";

std::uint32_t u32_at(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}
std::uint64_t u64_at(const std::string& b, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}
std::string u32_le(std::uint32_t v) {
  std::string s;
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
  return s;
}
std::string call_frame(std::uint32_t service, std::uint32_t call, const std::string& encoding, const std::string& payload) {
  return std::string(1, '\x02') + u32_le(service) + u32_le(call) + u32_le(static_cast<std::uint32_t>(encoding.size())) +
         encoding + payload;
}

class FoxgloveProtocolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::vector<ChannelAdvert> channels = {{"/hitch/a", "hitch.A", R"({"title":"hitch.A","type":"object"})"},
                                           {"/hitch/b", "hitch.B", R"({"title":"hitch.B","type":"object"})"}};
    ServiceAdvert echo;
    echo.name = "/echo";
    echo.type = "hitch.Echo";
    echo.request_schema_name = echo.response_schema_name = "hitch.Echo";
    echo.request_schema = echo.response_schema = R"({"type":"object"})";
    echo.handle = [](const json& request, std::string& error) -> json {
      if (!call_has_token(request, kToken, "echo")) {
        error = "refused: the call carries no valid token";
        return {};
      }
      return {{"echo", request.value("say", "")}};
    };
    std::string error;
    ASSERT_TRUE(server_.start(channels, {echo}, serve_bench_page, error)) << error;
  }

  // A client past the handshake and the three greeting messages.
  std::unique_ptr<RawWsClient> client() {
    auto c = std::make_unique<RawWsClient>();
    EXPECT_TRUE(c->connect(server_.port()));
    EXPECT_EQ(c->handshake(server_.port()), 101);
    for (const char* op : {"serverInfo", "advertise", "advertiseServices"}) {
      const auto f = c->read();
      EXPECT_TRUE(f && f->opcode == 0x1) << op;
      if (f) {
        EXPECT_EQ(json::parse(f->payload)["op"], op);
      }
    }
    return c;
  }
  // The next status message's text (ERROR level), or "" when none came.
  static std::string error_status(RawWsClient& c) {
    const auto f = c.read_op(0x1);
    if (!f || f->opcode != 0x1) return "";
    const json j = json::parse(f->payload);
    EXPECT_EQ(j["op"], "status");
    EXPECT_EQ(j["level"], 2);
    return j.value("message", "");
  }

  ServerThread server_;
};

TEST_F(FoxgloveProtocolTest, ConnectGetsServerInfoChannelsAndServices) {
  RawWsClient c;
  ASSERT_TRUE(c.connect(server_.port()));
  ASSERT_EQ(c.handshake(server_.port()), 101);
  const json info = json::parse(c.read()->payload);
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "hitch");
  EXPECT_EQ(info["capabilities"], json::array({"services"}));
  EXPECT_EQ(info["supportedEncodings"], json::array({"json"}));
  const json advertise = json::parse(c.read()->payload);
  ASSERT_EQ(advertise["channels"].size(), 2U);
  EXPECT_EQ(advertise["channels"][0]["id"], 1);
  EXPECT_EQ(advertise["channels"][1]["id"], 2);
  EXPECT_EQ(advertise["channels"][1]["topic"], "/hitch/b");
  EXPECT_EQ(advertise["channels"][1]["encoding"], "json");
  EXPECT_EQ(advertise["channels"][1]["schemaEncoding"], "jsonschema");
  EXPECT_EQ(advertise["channels"][1]["schemaName"], "hitch.B");
  const json services = json::parse(c.read()->payload);
  EXPECT_EQ(services["op"], "advertiseServices");
  ASSERT_EQ(services["services"].size(), 1U);
  EXPECT_EQ(services["services"][0]["id"], 1);
  EXPECT_EQ(services["services"][0]["name"], "/echo");
  EXPECT_EQ(services["services"][0]["request"]["encoding"], "json");
}

TEST_F(FoxgloveProtocolTest, MessageDataFrameIsOpcodeSubscriptionAndTimestampLittleEndian) {
  auto c = client();
  ASSERT_TRUE(c->send_text(R"({"op":"subscribe","subscriptions":[{"id":16909060,"channelId":2}]})"));
  // Subscribed once the server has read it: wait for it on the server's thread.
  for (int i = 0; i < 200 && !server_.on([](FoxgloveServer& s) { return s.has_subscribers(1); }); ++i) std::this_thread::sleep_for(5ms);
  server_.on([](FoxgloveServer& s) {
    s.publish(0, 1, R"({"not":"subscribed"})");
    s.publish(1, 0x1122334455667788ULL, R"({"x":1.5})");
    return 0;
  });
  const auto f = c->read();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->opcode, 0x2);
  ASSERT_EQ(f->payload.size(), 1U + 4U + 8U + 9U);
  EXPECT_EQ(static_cast<unsigned char>(f->payload[0]), 0x01);
  EXPECT_EQ(static_cast<unsigned char>(f->payload[1]), 0x04);  // 16909060 = 0x01020304, low byte first
  EXPECT_EQ(u32_at(f->payload, 1), 16909060U);
  EXPECT_EQ(static_cast<unsigned char>(f->payload[5]), 0x88);
  EXPECT_EQ(u64_at(f->payload, 5), 0x1122334455667788ULL);
  EXPECT_EQ(f->payload.substr(13), R"({"x":1.5})");

  // Unsubscribed: nothing more on that channel.
  ASSERT_TRUE(c->send_text(R"({"op":"unsubscribe","subscriptionIds":[16909060]})"));
  for (int i = 0; i < 200 && server_.on([](FoxgloveServer& s) { return s.has_subscribers(1); }); ++i) std::this_thread::sleep_for(5ms);
  server_.on([](FoxgloveServer& s) {
    s.publish(1, 2, R"({"x":2})");
    return 0;
  });
  EXPECT_FALSE(c->read(300ms));
}

TEST_F(FoxgloveProtocolTest, ALatchedMessageReachesALaterSubscriber) {
  server_.on([](FoxgloveServer& s) {
    s.publish(0, 42, R"({"scene":"path"})", true);
    s.publish(0, 43, R"({"not":"latched"})");
    return 0;
  });
  auto c = client();
  ASSERT_TRUE(c->send_text(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1}]})"));
  const auto f = c->read();
  ASSERT_TRUE(f);
  EXPECT_EQ(u32_at(f->payload, 1), 7U);
  EXPECT_EQ(u64_at(f->payload, 5), 42U);
  EXPECT_EQ(f->payload.substr(13), R"({"scene":"path"})");
}

TEST_F(FoxgloveProtocolTest, EveryMalformedTextOperationGetsAnErrorStatus) {
  auto c = client();
  const std::pair<const char*, const char*> cases[] = {
      {"{not json", "malformed message: not a JSON object"},
      {"[1,2]", "malformed message: not a JSON object"},
      {R"({"subscriptions":[]})", "malformed message: no \"op\""},
      {R"({"op":7})", "malformed message: no \"op\""},
      {R"({"op":"subscribe"})", "subscribe: \"subscriptions\" must be an array"},
      {R"({"op":"subscribe","subscriptions":{"id":1}})", "subscribe: \"subscriptions\" must be an array"},
      {R"({"op":"subscribe","subscriptions":[{"id":1}]})", "subscribe: each subscription needs an integer \"id\" and \"channelId\""},
      {R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})", "subscribe: each subscription needs an integer \"id\" and \"channelId\""},
      {R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})", "subscribe: each subscription needs an integer \"id\" and \"channelId\""},
      {R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})", "subscribe: each subscription needs an integer \"id\" and \"channelId\""},
      {R"({"op":"subscribe","subscriptions":[{"id":"1","channelId":1}]})", "subscribe: each subscription needs an integer \"id\" and \"channelId\""},
      {R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":0}]})", "subscribe: unknown channel id 0"},
      {R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":3}]})", "subscribe: unknown channel id 3"},
      {R"({"op":"unsubscribe"})", "unsubscribe: \"subscriptionIds\" must be an array"},
      {R"({"op":"unsubscribe","subscriptionIds":[5]})", "unsubscribe: unknown subscription id 5"},
      {R"({"op":"unsubscribe","subscriptionIds":["x"]})", "unsubscribe: unknown subscription id \"x\""},
      {R"({"op":"advertise","channels":[]})", "unsupported operation \"advertise\" (this server offers subscriptions and services)"},
      {R"({"op":"getParameters","parameterNames":[]})", "unsupported operation \"getParameters\" (this server offers subscriptions and services)"},
  };
  for (const auto& [text, message] : cases) {
    ASSERT_TRUE(c->send_text(text));
    EXPECT_EQ(error_status(*c), message) << text;
  }
  // A subscription id in use, then the good one still works.
  ASSERT_TRUE(c->send_text(R"({"op":"subscribe","subscriptions":[{"id":9,"channelId":1},{"id":9,"channelId":2}]})"));
  EXPECT_EQ(error_status(*c), "subscribe: subscription id 9 is already in use");
  server_.on([](FoxgloveServer& s) {
    s.publish(1, 5, "{}");
    s.publish(0, 6, "{}");
    return 0;
  });
  const auto f = c->read();
  ASSERT_TRUE(f && f->opcode == 0x2);
  EXPECT_EQ(u32_at(f->payload, 1), 9U);
  EXPECT_EQ(u64_at(f->payload, 5), 6U);  // channel 1's message; channel 2 has no subscription 9
  EXPECT_EQ(server_.on([](FoxgloveServer& s) { return s.counters().protocol_errors; }), std::size(cases) + 1);
}

TEST_F(FoxgloveProtocolTest, BinaryOperationsAndServiceCalls) {
  auto c = client();
  // Binary mistakes: status errors.
  const std::pair<std::string, const char*> bad[] = {
      {std::string(), "empty binary message"},
      {std::string("\x01\x01\x00\x00\x00{}", 7), "client publishing is not offered by this server"},
      {std::string("\x07\x01\x02", 3), "unknown binary opcode 0x07"},
      {std::string("\x02\x01\x00\x00\x00\x02\x00\x00\x00\x04\x00\x00", 12), "service call request: shorter than its header"},
      {std::string(1, '\x02') + u32_le(1) + u32_le(3) + u32_le(5) + "json", "service call request: encoding longer than the message"},
  };
  for (const auto& [bytes, message] : bad) {
    ASSERT_TRUE(c->send_binary(bytes));
    EXPECT_EQ(error_status(*c), message);
  }
  // Calls that fail: serviceCallFailure naming the call.
  const std::tuple<std::string, std::uint32_t, const char*> failing[] = {
      {call_frame(2, 11, "json", "{}"), 11, "unknown service id 2"},
      {call_frame(0, 12, "json", "{}"), 12, "unknown service id 0"},
      {call_frame(1, 13, "cbor", "{}"), 13, "unsupported encoding \"cbor\" (json)"},
      {call_frame(1, 14, "json", "{nope"), 14, "malformed request: not JSON"},
      {call_frame(1, 15, "json", R"({"say":"hi"})"), 15, "refused: the call carries no valid token"},
      {call_frame(1, 16, "json", R"({"say":"hi","token":"00112233445566778899aabbccddeefe"})"), 16,
       "refused: the call carries no valid token"},
      {call_frame(1, 17, "json", R"({"say":"hi","token":"0011223344556677"})"), 17, "refused: the call carries no valid token"},
      {call_frame(1, 18, "json", R"({"say":"hi","token":7})"), 18, "refused: the call carries no valid token"},
  };
  for (const auto& [bytes, call, message] : failing) {
    ASSERT_TRUE(c->send_binary(bytes));
    const auto f = c->read_op(0x1);
    ASSERT_TRUE(f && f->opcode == 0x1);
    const json j = json::parse(f->payload);
    EXPECT_EQ(j["op"], "serviceCallFailure");
    EXPECT_EQ(j["callId"], call);
    EXPECT_EQ(j["message"], message);
  }
  // With the token: the response frame, 0x03, service and call ids and the encoding's length
  // little-endian, the encoding, the JSON.
  ASSERT_TRUE(c->send_binary(call_frame(1, 0x0A0B0C0D, "json", std::string(R"({"say":"hi","token":")") + kToken + "\"}")));
  const auto r = c->read_op(0x2);
  ASSERT_TRUE(r && r->opcode == 0x2);
  ASSERT_GE(r->payload.size(), 17U);
  EXPECT_EQ(static_cast<unsigned char>(r->payload[0]), 0x03);
  EXPECT_EQ(u32_at(r->payload, 1), 1U);
  EXPECT_EQ(static_cast<unsigned char>(r->payload[5]), 0x0D);
  EXPECT_EQ(u32_at(r->payload, 5), 0x0A0B0C0DU);
  EXPECT_EQ(u32_at(r->payload, 9), 4U);
  EXPECT_EQ(r->payload.substr(13, 4), "json");
  EXPECT_EQ(json::parse(r->payload.substr(17)), json({{"echo", "hi"}}));
  const auto counters = server_.on([](FoxgloveServer& s) { return s.counters(); });
  EXPECT_EQ(counters.service_calls, std::size(failing) + 1);
  EXPECT_EQ(counters.service_failures, std::size(failing));
}

TEST_F(FoxgloveProtocolTest, OversizedFramesAndTooManyErrorsCloseOnlyThatConnection) {
  auto good = client();
  ASSERT_TRUE(good->send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})"));
  auto big = client();
  ASSERT_TRUE(big->send_text(std::string(65 * 1024, ' ')));
  auto closed = big->read_op(0x8);
  ASSERT_TRUE(closed);
  EXPECT_EQ(closed->opcode, 0x8);
  EXPECT_EQ(closed->close_code(), 1009);

  auto noisy = client();
  for (int i = 0; i < FoxgloveServer::kMaxProtocolErrors; ++i) ASSERT_TRUE(noisy->send_text("garbage"));
  for (int i = 0; i < FoxgloveServer::kMaxProtocolErrors; ++i) EXPECT_NE(error_status(*noisy), "") << i;
  closed = noisy->read_op(0x8);
  ASSERT_TRUE(closed);
  EXPECT_EQ(closed->close_code(), 1008);

  // The first client was never touched.
  server_.on([](FoxgloveServer& s) {
    s.publish(0, 99, "{}");
    return 0;
  });
  const auto f = good->read();
  ASSERT_TRUE(f && f->opcode == 0x2);
  EXPECT_EQ(u64_at(f->payload, 5), 99U);
  EXPECT_EQ(server_.on([](FoxgloveServer& s) { return s.clients(); }), 1U);
}

TEST_F(FoxgloveProtocolTest, AHandshakeWithoutTheSubprotocolIsRefused) {
  RawWsClient none;
  ASSERT_TRUE(none.connect(server_.port()));
  EXPECT_EQ(none.handshake(server_.port(), nullptr), 400);
  RawWsClient other;
  ASSERT_TRUE(other.connect(server_.port()));
  EXPECT_EQ(other.handshake(server_.port(), "foxglove.websocket.v2"), 400);
}

TEST_F(FoxgloveProtocolTest, HttpServesOnlyThePage) {
  auto get = [&](const std::string& method, const std::string& path) {
    RawWsClient c;
    EXPECT_TRUE(c.connect(server_.port()));
    return c.http(method + " " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 0\r\n\r\n");
  };
  EXPECT_EQ(get("GET", "/"), 200);
  EXPECT_EQ(get("GET", "/index.html"), 200);
  EXPECT_EQ(get("GET", "/?token=abc"), 200);
  for (const char* path : {"/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/etc/passwd", "/index.js", "//",
                           "/index.html/..", "/./index.html", "/.git/config", "/..%2findex.html"}) {
    EXPECT_EQ(get("GET", path), 404) << path;
  }
  EXPECT_EQ(get("POST", "/"), 405);
  EXPECT_EQ(get("PUT", "/index.html"), 405);
  EXPECT_EQ(get("DELETE", "/"), 405);

  // The handler itself: the page's text for the page only.
  const auto page = serve_bench_page("GET", "/");
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_NE(page.body.find("<title>hitch bench</title>"), std::string::npos);
  const auto outside = serve_bench_page("GET", "/../" + std::string(1000, 'a'));
  EXPECT_EQ(outside.status, 404);
  EXPECT_LT(outside.body.size(), 300U);  // the path is cut in the answer
  EXPECT_EQ(serve_bench_page("HEAD", "/").status, 200);
}

TEST(OperatorTokenTest, OnlyTheExactTokenPasses) {
  EXPECT_TRUE(call_has_token({{"token", kToken}}, kToken, "test"));
  EXPECT_FALSE(call_has_token(json::object(), kToken, "test"));
  EXPECT_FALSE(call_has_token({{"token", ""}}, kToken, "test"));
  EXPECT_FALSE(call_has_token({{"token", std::string(kToken) + "0"}}, kToken, "test"));
  EXPECT_FALSE(call_has_token({{"token", std::string(kToken).substr(1)}}, kToken, "test"));
  EXPECT_FALSE(call_has_token({{"token", json::array({kToken})}}, kToken, "test"));
  EXPECT_FALSE(call_has_token({{"token", ""}}, "", "test"));  // no session token: nothing passes
  const std::string a = make_session_token(), b = make_session_token();
  EXPECT_EQ(a.size(), 32U);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_NE(a, b);
}

}  // namespace
}  // namespace hitch::foxglove_bridge::test
