#include "components/gps_receiver/gps_receiver.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdint>
#include <string>

#include "hil/pxi/gps_receiver_emulator.hpp"
#include "hil/pxi/pseudo_terminal.hpp"

namespace hitch::gps_receiver {
namespace {

using namespace std::chrono_literals;

constexpr std::int64_t kTick_ns = 10'000'000;

// The emulator's count of the lines it wrote, as the HIL gives it to a lockstep receiver;
// `extra` lines claimed beyond it stand for lines that never reach the line.
class EmulatorLines final : public LineCounter {
 public:
  explicit EmulatorLines(const hil::pxi::GpsReceiverEmulator& emulator) : emulator_(emulator) {}
  std::uint64_t lines_written() const noexcept override { return emulator_.counts().sentences_written + extra; }
  std::uint64_t extra = 0;

 private:
  const hil::pxi::GpsReceiverEmulator& emulator_;
};

class GpsReceiverLockstepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(pty_.open(error)) << error;
    devices_.serial[0].device_path = pty_.slave_path();
    devices_.serial[0].silence_timeout = 200ms;
    devices_.serial[0].reconnect_initial_backoff = 100ms;
    devices_.datum = emulator_config_.datum;
    devices_.lockstep_lines[0] = &lines_;
    YAML::Node parameters;
    parameters["antenna"] = "tractor";
    ASSERT_EQ(receiver_.configure(parameters, 1), rt::ReturnCode::ok);
    ASSERT_EQ(receiver_.activate(), rt::ReturnCode::ok);
  }

  // One lockstep tick: the emulator writes first, then the receiver steps.
  void tick() {
    const std::int64_t now = k_++ * kTick_ns;
    emulator_.tick(now, 12.5, -3.0);
    rt::StepContext context;
    context.tick = static_cast<std::uint64_t>(k_);
    context.now_ns = now;
    context.period_ns = kTick_ns;
    ASSERT_EQ(receiver_.run_step(context), rt::ReturnCode::ok);
  }

  std::uint64_t lines_read() const {
    const auto& c = receiver_.driver().counters();
    return c.accepted + c.rejected_total();
  }

  hil::pxi::GpsReceiverConfig emulator_config_ = [] {
    hil::pxi::GpsReceiverConfig c;
    c.sigma_m = 0.0;
    return c;
  }();
  hil::pxi::PseudoTerminal pty_;
  hil::pxi::GpsReceiverEmulator emulator_{emulator_config_, &pty_, nullptr};
  EmulatorLines lines_{emulator_};
  GpsReceiverDevices devices_;
  GpsReceiver receiver_{devices_};
  std::int64_t k_ = 0;
};

TEST_F(GpsReceiverLockstepTest, ReadsEveryLineTheEmulatorWroteInTheSameTick) {
  for (int i = 0; i < 100; ++i) {
    tick();
    ASSERT_EQ(lines_read(), emulator_.counts().sentences_written) << "tick " << i;
  }
  EXPECT_EQ(emulator_.counts().sentences_written, 60u);  // 20 epochs of GGA, RMC and GST in 1 s
  EXPECT_EQ(receiver_.lockstep_shortfalls(), 0u);
}

// A dropout long enough for the driver to close a silent line: the epochs that the emulator
// writes while the line is closed are flushed by the reopen and must not be waited for, or
// every later tick would poll to its bound.
TEST_F(GpsReceiverLockstepTest, LinesFlushedByAReopenAreNotWaitedFor) {
  for (int i = 0; i < 50; ++i) tick();
  emulator_.set_stopped(true);
  while (receiver_.driver().counters().silent_reopens == 0) {
    tick();
    ASSERT_LT(k_, 200) << "the driver never closed the silent line";
  }
  emulator_.set_stopped(false);  // the next epochs reach the line while the driver has it closed
  const std::uint64_t accepted_while_closed = receiver_.driver().counters().accepted;
  for (int i = 0; i < 100; ++i) tick();

  const auto& counters = receiver_.driver().counters();
  EXPECT_EQ(counters.connects, 2u);
  EXPECT_GT(emulator_.counts().sentences_written, lines_read()) << "no line was written while the line was closed";
  // 1 s of epochs (60 lines) less the one flushed and the latency at either end.
  EXPECT_GE(counters.accepted - accepted_while_closed, 54u);
  EXPECT_EQ(receiver_.lockstep_shortfalls(), 0u);
}

TEST_F(GpsReceiverLockstepTest, ALineThatNeverArrivesIsCountedAsAShortfallEachTick) {
  for (int i = 0; i < 10; ++i) tick();
  lines_.extra = 1;
  for (int i = 0; i < 3; ++i) tick();
  EXPECT_EQ(receiver_.lockstep_shortfalls(), 3u);
  EXPECT_EQ(lines_read() + 1, lines_.lines_written());
}

}  // namespace
}  // namespace hitch::gps_receiver
