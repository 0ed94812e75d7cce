#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstring>
#include <memory>
#include <thread>

#include "framework/runtime/port.hpp"
#include "framework/runtime/test/test_components.hpp"

namespace hitch::rt::testing {
namespace {

class TwoPorts final : public Component {
 public:
  OutputPort<TickSample> out{*this, "out"};
  InputPort<TickSample> in{*this, "in"};

 protected:
  ReturnCode step(const StepContext&) noexcept override { return ReturnCode::ok; }
};

TEST(PortTest, InputHasNoValueUntilAWriteIsCommitted) {
  TwoPorts writer, reader;
  reader.in.connect(writer.out);
  writer.out.write({7, 1.5});
  reader.in.latch(100, 0);
  EXPECT_FALSE(reader.in.has_value());
  writer.out.commit(90);
  reader.in.latch(100, 0);
  ASSERT_TRUE(reader.in.has_value());
  EXPECT_TRUE(reader.in.updated());
  EXPECT_EQ(reader.in.value().tick, 7u);
  EXPECT_EQ(reader.in.stamp_ns(), 90);
  EXPECT_EQ(reader.in.age_ns(), 10);
}

TEST(PortTest, LatchedValueDoesNotChangeUntilTheNextLatch) {
  TwoPorts writer, reader;
  reader.in.connect(writer.out);
  writer.out.write({1, 1.0});
  writer.out.commit(0);
  reader.in.latch(0, 0);
  writer.out.write({2, 2.0});
  writer.out.commit(10);
  EXPECT_EQ(reader.in.value().tick, 1u);
  reader.in.latch(10, 0);
  EXPECT_EQ(reader.in.value().tick, 2u);
  reader.in.latch(20, 0);
  EXPECT_FALSE(reader.in.updated());
}

TEST(PortTest, NeverWrittenInputAgesFromActivation) {
  TwoPorts writer, reader;
  reader.in.connect(writer.out);
  reader.in.latch(500, 200);
  EXPECT_FALSE(reader.in.has_value());
  EXPECT_EQ(reader.in.age_ns(), 300);
}

TEST(PortTest, FallbackShiftsTheLastCommittedSample) {
  Planner planner;
  planner.plan.set_fallback(&Planner::shift_plan);
  Plan p;
  p.steering_rad = {0.1, 0.2, 0.3, 0.4};
  planner.plan.write(p);
  planner.plan.commit(0);
  ASSERT_TRUE(planner.plan.apply_fallback(50));
  Plan seen;
  std::int64_t stamp = 0;
  ASSERT_EQ(planner.plan.read_latest(seen, &stamp), 2u);
  EXPECT_EQ(seen.steering_rad[0], 0.2);
  EXPECT_EQ(seen.steering_rad[2], 0.4);
  EXPECT_EQ(seen.shifts, 1u);
  EXPECT_EQ(stamp, 50);
}

TEST(PortTest, FallbackWithoutShiftHoldsTheSampleSoItAges) {
  TwoPorts writer;
  writer.out.write({3, 3.0});
  writer.out.commit(10);
  EXPECT_FALSE(writer.out.apply_fallback(99));
  TickSample seen;
  std::int64_t stamp = 0;
  EXPECT_EQ(writer.out.read_latest(seen, &stamp), 1u);
  EXPECT_EQ(stamp, 10);
}

TEST(PortTest, ConcurrentReaderNeverSeesATornSample) {
  Seqlock<Plan> buffer;
  std::atomic<bool> done{false};
  std::atomic<bool> reading{false};
  std::thread writer([&] {
    while (!reading.load()) {
    }
    for (int k = 1; k <= 200000; ++k) {
      Plan p;
      p.steering_rad.fill(static_cast<double>(k));
      p.computed_at_tick = static_cast<std::uint64_t>(k);
      buffer.store(p);
    }
    done.store(true);
  });
  std::uint64_t torn = 0, reads = 0;
  reading.store(true);
  while (!done.load() || reads == 0) {
    Plan p;
    if (buffer.load(p) == 0) continue;
    ++reads;
    for (double v : p.steering_rad) torn += v != static_cast<double>(p.computed_at_tick);
  }
  writer.join();
  EXPECT_GT(reads, 0u);
  EXPECT_EQ(torn, 0u);
}

struct TimedSample {
  double value = 0.0;
  double solve_time_s = 0.0;  // a wall-clock measurement: not compared in replay
  double other = 0.0;
};

class TimedSource final : public Component {
 public:
  OutputPort<TimedSample> out{*this, "out"};

 protected:
  ReturnCode step(const StepContext&) noexcept override { return ReturnCode::ok; }
};

TEST(PortReplayTest, ASkippedFieldIsNotComparedAndEveryOtherByteIs) {
  TimedSource source;
  source.out.skip_in_replay(offsetof(TimedSample, solve_time_s), sizeof(double));
  source.out.write(TimedSample{1.5, 0.002, 7.0});
  const TimedSample same_but_slower{1.5, 0.9, 7.0};
  const TimedSample other_value{1.5, 0.002, 7.5};
  EXPECT_TRUE(source.out.staged_matches(&same_but_slower));
  EXPECT_FALSE(source.out.staged_matches(&other_value));
  TimedSource strict;
  strict.out.write(TimedSample{1.5, 0.002, 7.0});
  EXPECT_FALSE(strict.out.staged_matches(&same_but_slower));
}

struct Padded {
  bool flag = false;  // seven bytes of padding follow
  double value = 0.0;
};

class KeepsAPaddedSample final : public Component {
 public:
  Padded kept;  // default-initialised: only the allocation decides its padding

 protected:
  ReturnCode step(const StepContext&) noexcept override { return ReturnCode::ok; }
};

TEST(PortReplayTest, AComponentIsBuiltOnZeroedMemory) {
  // Its members' padding is then the same in every run: a record compares bit for bit.
  for (int i = 0; i < 3; ++i) {
    void* scratch = ::operator new(sizeof(KeepsAPaddedSample));
    std::memset(scratch, 0xa5, sizeof(KeepsAPaddedSample));
    ::operator delete(scratch);
    auto component = std::make_unique<KeepsAPaddedSample>();
    const auto* bytes = reinterpret_cast<const unsigned char*>(&component->kept);
    for (std::size_t b = 0; b < sizeof(Padded); ++b) EXPECT_EQ(bytes[b], 0u) << b;
  }
}

}  // namespace
}  // namespace hitch::rt::testing
