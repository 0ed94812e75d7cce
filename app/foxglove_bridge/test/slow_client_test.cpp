// A client that subscribes to everything and never reads: once 4 MiB (the default limit) wait
// for it, hitch foxglove drops its messages and keeps it connected, while another client gets
// every message at the full rate; when it reads again it gets messages again, with the dropped
// ones missing. The publisher sends 128 KiB every 5 ms at most (about 5 MB/s on an idle
// machine) until 200 messages were dropped.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "app/foxglove_bridge/test/raw_ws_client.hpp"
#include "app/foxglove_bridge/test/server_fixture.hpp"

namespace hitch::foxglove_bridge::test {
namespace {

using namespace std::chrono_literals;

std::uint64_t frame_time(const WsFrame& f) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(f.payload[5 + static_cast<std::size_t>(i)]);
  return v;
}

std::unique_ptr<RawWsClient> subscribed_client(unsigned short port, int receive_buffer) {
  auto c = std::make_unique<RawWsClient>();
  EXPECT_TRUE(c->connect(port, receive_buffer));
  EXPECT_EQ(c->handshake(port), 101);
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(c->read());  // serverInfo, advertise
  EXPECT_TRUE(c->send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1},{"id":2,"channelId":2}]})"));
  return c;
}

TEST(SlowClientTest, ItsMessagesAreDroppedAtTheLimitWhileAnotherGetsEveryOne) {
  ServerThread server;
  std::string error;
  const WsServerOptions defaults;
  ASSERT_EQ(defaults.max_buffered_bytes, 4U * 1024U * 1024U);
  ASSERT_TRUE(server.start({{"/a", "hitch.A", "{}"}, {"/b", "hitch.B", "{}"}}, {}, nullptr, error)) << error;
  // The stalled client's kernel buffer is made small so the server's queue is what fills.
  auto stalled = subscribed_client(server.port(), 4096);
  auto good = subscribed_client(server.port(), 0);
  // Both subscriptions of both clients in place before the first message.
  auto subscriptions_in = [&] {
    // One message on each channel must reach the good client (the stalled one reads it later).
    server.on([](FoxgloveServer& s) {
      s.publish(0, 0, "{}");
      s.publish(1, 0, "{}");
      return 0;
    });
    return good->read_op(0x2, 200ms) && good->read_op(0x2, 200ms);
  };
  bool in = false;
  for (int i = 0; i < 20 && !in; ++i) in = subscriptions_in();
  ASSERT_TRUE(in);

  std::atomic<std::uint64_t> received{0};
  std::atomic<bool> out_of_order{false};
  std::atomic<bool> reading{true};
  std::thread reader([&] {
    std::uint64_t expected = 1;
    while (reading.load()) {
      const auto f = good->read(100ms);
      if (!f || f->opcode != 0x2) continue;
      const std::uint64_t t = frame_time(*f);
      if (t == 0) continue;  // the subscription probes
      if (t != expected) out_of_order = true;
      expected = t + 1;
      received.fetch_add(1);
    }
  });

  const std::string payload = "{\"blob\":\"" + std::string(16 * 1024, 'x') + "\"}";
  std::uint64_t published = 0;
  std::size_t largest_queue = 0;
  std::uint64_t dropped = 0;
  // Until 200 messages were dropped (the stalled client's queue and kernel buffers hold about
  // 260 of them), whatever the machine's speed; 60 s at most.
  const auto start = std::chrono::steady_clock::now();
  while (dropped < 200 && std::chrono::steady_clock::now() - start < 60s) {
    const auto [queue, so_far] = server.on([&](FoxgloveServer& s) {
      for (int k = 0; k < 8; ++k) {
        ++published;
        s.publish(static_cast<std::size_t>(published % 2), published, payload);
      }
      return std::make_pair(s.largest_queue_bytes(), s.counters().messages_dropped);
    });
    largest_queue = std::max(largest_queue, queue);
    dropped = so_far;
    std::this_thread::sleep_for(5ms);
  }
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The good client catches up with what was sent.
  for (int i = 0; i < 300 && received.load() < published; ++i) std::this_thread::sleep_for(10ms);
  reading = false;
  reader.join();

  const auto counters = server.on([](FoxgloveServer& s) { return s.counters(); });
  const std::size_t clients = server.on([](FoxgloveServer& s) { return s.clients(); });
  const double rate_mbps = static_cast<double>(published) * static_cast<double>(payload.size()) / elapsed_s / 1e6;
  std::printf("published %llu messages of %zu bytes in %.1f s (%.1f MB/s); good client %llu; dropped %llu; largest queue %zu\n",
              static_cast<unsigned long long>(published), payload.size(), elapsed_s, rate_mbps,
              static_cast<unsigned long long>(received.load()), static_cast<unsigned long long>(counters.messages_dropped),
              largest_queue);
  EXPECT_EQ(received.load(), published) << "the reading client got every message";
  EXPECT_FALSE(out_of_order.load());
  EXPECT_GE(counters.messages_dropped, 200U) << "the stalled client's messages were dropped";
  EXPECT_LE(largest_queue, defaults.max_buffered_bytes);
  EXPECT_GT(largest_queue, defaults.max_buffered_bytes - 2 * payload.size()) << "its queue reached the limit";
  EXPECT_EQ(clients, 2U) << "the stalled client stays connected";

  // It reads again: what was queued, the oldest in order without a gap (the newest were the
  // ones dropped: each message is either delivered or counted dropped), then new messages.
  std::uint64_t last = 0;
  bool gap = false;
  std::uint64_t seen = 0;
  for (;;) {
    const auto f = stalled->read(500ms);
    if (!f) break;
    if (f->opcode != 0x2) continue;
    const std::uint64_t t = frame_time(*f);
    if (t == 0) continue;
    if (last != 0 && t != last + 1) gap = true;
    EXPECT_GT(t, last);
    last = t;
    ++seen;
  }
  EXPECT_FALSE(gap);
  EXPECT_GT(seen, 100U);
  EXPECT_EQ(seen + counters.messages_dropped, published);
  EXPECT_LT(last, published);
  server.on([&](FoxgloveServer& s) {
    s.publish(0, published + 1000, "{}");
    return 0;
  });
  const auto after = stalled->read_op(0x2);
  ASSERT_TRUE(after);
  EXPECT_EQ(frame_time(*after), published + 1000);
}

}  // namespace
}  // namespace hitch::foxglove_bridge::test
