#include "framework/can/inprocess_can_bus.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "tests/support/allocation_counter.hpp"

namespace hitch::can {
namespace {

can_frame frame(std::uint32_t id, std::uint8_t first_byte) {
  can_frame f{};
  f.can_id = id;
  f.len = 2;
  f.data[0] = first_byte;
  return f;
}

TEST(InProcessCanBusTest, FrameReachesEveryOtherEndpointNotTheSender) {
  InProcessCanBus bus({3, 8, 0});
  bus.set_time_ns(1'000);
  ASSERT_EQ(bus.endpoint(0).send(frame(0x120, 7)), CanIoStatus::kOk);
  CanReceived got;
  EXPECT_EQ(bus.endpoint(0).receive(got), CanIoStatus::kWouldBlock);
  for (std::size_t node : {1u, 2u}) {
    ASSERT_EQ(bus.endpoint(node).receive(got), CanIoStatus::kOk);
    EXPECT_EQ(got.frame.can_id, 0x120u);
    EXPECT_EQ(got.frame.data[0], 7);
    EXPECT_EQ(got.timestamp_ns, 1'000);
  }
}

TEST(InProcessCanBusTest, DelayedFrameArrivesAtSimulatedTimeInOrder) {
  InProcessCanBus bus({2, 8, 0});
  ASSERT_TRUE(bus.faults().add_rule({0x110, 0.0, 0.0, 1.0, 5'000'000}));
  bus.set_time_ns(0);
  ASSERT_EQ(bus.endpoint(0).send(frame(0x110, 1)), CanIoStatus::kOk);  // delayed 5 ms
  ASSERT_EQ(bus.endpoint(0).send(frame(0x120, 2)), CanIoStatus::kOk);  // on time
  CanReceived got;
  ASSERT_EQ(bus.endpoint(1).receive(got), CanIoStatus::kOk);
  EXPECT_EQ(got.frame.can_id, 0x120u);
  EXPECT_EQ(bus.endpoint(1).receive(got), CanIoStatus::kWouldBlock);
  bus.set_time_ns(4'999'999);
  EXPECT_EQ(bus.endpoint(1).receive(got), CanIoStatus::kWouldBlock);
  bus.set_time_ns(5'000'000);
  ASSERT_EQ(bus.endpoint(1).receive(got), CanIoStatus::kOk);
  EXPECT_EQ(got.frame.can_id, 0x110u);
  EXPECT_EQ(got.timestamp_ns, 5'000'000);
}

// What a SocketCAN controller reports for a disturbance of its transmissions (warning, passive,
// bus-off), then the restart 20 ms later (restart-ms) and its 128 x 11 bit wait (2.816 ms at
// 500 kbit/s) before it sends again.
TEST(InProcessCanBusTest, BusOffIsReportedAsARealControllerWouldAndEndsAfterTheRestartAndTheIsoWait) {
  InProcessCanBus bus({2, 8, 0});
  bus.set_time_ns(100);
  ASSERT_TRUE(bus.inject_bus_off(0, 1'000));  // over before the restart: one bus-off
  CanReceived got;
  ASSERT_EQ(bus.endpoint(0).receive(got), CanIoStatus::kBusError);
  EXPECT_TRUE(got.error.error_warning);
  EXPECT_EQ(got.error.tx_error_count, 96);
  ASSERT_EQ(bus.endpoint(0).receive(got), CanIoStatus::kBusError);
  EXPECT_TRUE(got.error.error_passive);
  EXPECT_EQ(got.error.tx_error_count, 128);
  ASSERT_EQ(bus.endpoint(0).receive(got), CanIoStatus::kBusError);
  EXPECT_TRUE(got.error.bus_off);
  EXPECT_EQ(got.timestamp_ns, 100);
  EXPECT_EQ(bus.endpoint(0).bus_state(), CanBusState::kBusOff);
  EXPECT_EQ(bus.endpoint(0).send(frame(0x100, 1)), CanIoStatus::kBusOff);
  EXPECT_EQ(bus.endpoint(1).receive(got), CanIoStatus::kWouldBlock);
  EXPECT_EQ(bus.counts().refused_bus_off, 1u);
  // Off the bus it receives nothing either.
  ASSERT_EQ(bus.endpoint(1).send(frame(0x120, 5)), CanIoStatus::kOk);
  bus.set_time_ns(100 + 20'000'000 - 1);
  EXPECT_EQ(bus.endpoint(0).receive(got), CanIoStatus::kWouldBlock);
  bus.set_time_ns(100 + 20'000'000);
  ASSERT_EQ(bus.endpoint(0).receive(got), CanIoStatus::kBusError);
  EXPECT_TRUE(got.error.restarted);
  EXPECT_EQ(got.timestamp_ns, 100 + 20'000'000);
  EXPECT_EQ(bus.endpoint(0).send(frame(0x100, 1)), CanIoStatus::kBusOff);  // inside the wait
  bus.set_time_ns(100 + 20'000'000 + 2'816'000);
  EXPECT_EQ(bus.endpoint(0).send(frame(0x100, 2)), CanIoStatus::kOk);
  ASSERT_EQ(bus.endpoint(1).receive(got), CanIoStatus::kOk);
  EXPECT_EQ(got.frame.data[0], 2);
  EXPECT_EQ(bus.controller(0).bus_offs(), 1u);
  EXPECT_EQ(bus.controller(0).restarts(), 1u);
}

TEST(InProcessCanBusTest, DisturbanceOutlastingARestartIsABusOffAgainAfterTheWait) {
  InProcessCanBus bus({2, 8, 0});
  bus.set_time_ns(0);
  ASSERT_TRUE(bus.inject_bus_off(0, 50'000'000));
  // 22.816 ms per retry: bus-off again at 22.816 and 45.632 ms, on the bus at 68.448 ms.
  bus.set_time_ns(68'447'999);
  EXPECT_EQ(bus.endpoint(0).send(frame(0x100, 1)), CanIoStatus::kBusOff);
  EXPECT_EQ(bus.controller(0).bus_offs(), 3u);
  EXPECT_EQ(bus.controller(0).restarts(), 3u);
  bus.set_time_ns(68'448'000);
  EXPECT_EQ(bus.endpoint(0).send(frame(0x100, 1)), CanIoStatus::kOk);
  CanReceived got;
  int bus_offs = 0;
  int restarts = 0;
  while (bus.endpoint(0).receive(got) == CanIoStatus::kBusError) {
    bus_offs += got.error.bus_off ? 1 : 0;
    restarts += got.error.restarted ? 1 : 0;
  }
  EXPECT_EQ(bus_offs, 3);
  EXPECT_EQ(restarts, 3);
}

TEST(InProcessCanBusTest, FullQueueIsReportedAsRxOverflow) {
  InProcessCanBus bus({2, 2, 0});
  for (int i = 0; i < 3; ++i) ASSERT_EQ(bus.endpoint(0).send(frame(0x100, static_cast<std::uint8_t>(i))), CanIoStatus::kOk);
  EXPECT_EQ(bus.counts().rx_overflows, 1u);
  CanReceived got;
  ASSERT_EQ(bus.endpoint(1).receive(got), CanIoStatus::kBusError);
  EXPECT_TRUE(got.error.rx_overflow);
  ASSERT_EQ(bus.endpoint(1).receive(got), CanIoStatus::kOk);
  EXPECT_EQ(got.frame.data[0], 0);
  ASSERT_EQ(bus.endpoint(1).receive(got), CanIoStatus::kOk);
  EXPECT_EQ(got.frame.data[0], 1);
}

TEST(InProcessCanBusTest, SameSeedGivesSameDeliveries) {
  const auto run = [](std::uint64_t seed) {
    InProcessCanBus bus({2, 64, seed});
    EXPECT_TRUE(bus.faults().add_rule({kEveryId, 0.3, 0.3, 0.3, 2'000}));
    std::vector<std::uint64_t> trace;
    for (int step = 0; step < 100; ++step) {
      bus.set_time_ns(step * 1'000);
      EXPECT_EQ(bus.endpoint(0).send(frame(0x100, static_cast<std::uint8_t>(step))), CanIoStatus::kOk);
      CanReceived got;
      while (bus.endpoint(1).receive(got) == CanIoStatus::kOk) {
        trace.push_back(static_cast<std::uint64_t>(got.timestamp_ns) << 16 | got.frame.data[0] << 8 | got.frame.data[1]);
      }
    }
    return trace;
  };
  EXPECT_EQ(run(42), run(42));
  EXPECT_NE(run(42), run(43));
}

TEST(InProcessCanBusTest, SendAndReceiveDoNotAllocate) {
  InProcessCanBus bus({3, 16, 0});
  ASSERT_TRUE(bus.faults().add_rule({kEveryId, 0.1, 0.1, 0.1, 1'000}));
  CanReceived got;
  hitch::testing::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) {
    bus.set_time_ns(i * 10'000);
    (void)bus.endpoint(0).send(frame(0x100, 1));
    while (bus.endpoint(1).receive(got) != CanIoStatus::kWouldBlock) {
    }
    while (bus.endpoint(2).receive(got) != CanIoStatus::kWouldBlock) {
    }
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

TEST(InProcessCanBusTest, RefusesInvalidFrames) {
  InProcessCanBus bus({2, 4, 0});
  can_frame too_long = frame(0x100, 0);
  too_long.len = 9;
  EXPECT_EQ(bus.endpoint(0).send(too_long), CanIoStatus::kInvalidFrame);
  EXPECT_EQ(bus.endpoint(0).send(make_bus_off_error_frame()), CanIoStatus::kInvalidFrame);
  EXPECT_FALSE(bus.inject_bus_off(5, 10));
}

}  // namespace
}  // namespace hitch::can
