#include "components/vehicle_io/gps_link.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "components/gps/test/nmea_test_support.hpp"
#include "hil/pxi/gps_receiver_emulator.hpp"
#include "hil/pxi/pseudo_terminal.hpp"

namespace hitch::vehicle_io {
namespace {

constexpr std::int64_t kTick_ns = 10'000'000;

class GpsLinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(tractor_pty_.open(error)) << error;
    ASSERT_TRUE(trailer_pty_.open(error)) << error;
    GpsLinkConfig config;
    config.tractor.device_path = tractor_pty_.slave_path();
    config.trailer.device_path = trailer_pty_.slave_path();
    config.datum = receiver_config_.datum;
    ASSERT_EQ(link_.configure(config), "");
  }

  void run_ticks(int ticks) {
    for (int i = 0; i < ticks; ++i, ++k_) {
      const std::int64_t now = k_ * kTick_ns;
      tractor_.tick(now, 12.5, -3.0);
      trailer_.tick(now, 10.0, -3.0);
      ASSERT_TRUE(link_.poll_lockstep(now, tractor_.counts().sentences_written, trailer_.counts().sentences_written));
    }
  }

  hil::pxi::GpsReceiverConfig receiver_config_ = [] {
    hil::pxi::GpsReceiverConfig c;
    c.sigma_m = 0.0;
    return c;
  }();
  hil::pxi::PseudoTerminal tractor_pty_, trailer_pty_;
  hil::pxi::GpsReceiverEmulator tractor_{receiver_config_, &tractor_pty_, nullptr};
  hil::pxi::GpsReceiverEmulator trailer_{receiver_config_, &trailer_pty_, nullptr};
  GpsLink link_;
  int k_ = 0;
};

TEST_F(GpsLinkTest, RefusesAnEmptyDevicePathNamingTheReceiver) {
  GpsLink link;
  GpsLinkConfig config;
  config.tractor.device_path = "/dev/null";
  EXPECT_EQ(link.configure(config), "trailer receiver: device_path is empty");
}

TEST_F(GpsLinkTest, DeliversEachAntennasFixInTheLocalFrame) {
  run_ticks(20);
  const AntennaFix& t = link_.fix(Antenna::kTractor);
  const AntennaFix& i = link_.fix(Antenna::kTrailer);
  ASSERT_TRUE(t.has_fix);
  EXPECT_NEAR(t.east_m, 12.5, 1e-4);  // 1e-8 minutes of latitude is 0.02 mm
  EXPECT_NEAR(t.north_m, -3.0, 1e-4);
  EXPECT_NEAR(i.east_m, 10.0, 1e-4);
  EXPECT_EQ(t.quality, gps::FixQuality::kRtkFixed);
  EXPECT_EQ(t.satellites, 16);
  EXPECT_DOUBLE_EQ(t.sigma_m, 0.0);
  EXPECT_EQ(t.fixes, 4u);  // epochs 0, 50, 100, 150 ms, each out 30 ms later (last at 180 ms)
  EXPECT_EQ(link_.lockstep_counts().shortfalls, 0u);
}

TEST_F(GpsLinkTest, FixAgeGrowsWhileTheReceiverIsSilent) {
  run_ticks(20);
  tractor_.set_stopped(true);
  run_ticks(50);
  const std::int64_t now = (k_ - 1) * kTick_ns;
  EXPECT_NEAR(link_.fix(Antenna::kTractor).fix_age_s(now), 0.51, 1e-9);  // last fix at 180 ms
  EXPECT_LT(link_.fix(Antenna::kTrailer).fix_age_s(now), 0.05);
}

TEST_F(GpsLinkTest, ReportsADegradedQuality) {
  tractor_.set_degradation(hil::pxi::GpsDegradation{gps::FixQuality::kDgps, 0.5, 7, 2.0});
  run_ticks(10);
  EXPECT_EQ(link_.fix(Antenna::kTractor).quality, gps::FixQuality::kDgps);
  EXPECT_DOUBLE_EQ(link_.fix(Antenna::kTractor).sigma_m, 0.5);
}

TEST_F(GpsLinkTest, ANoFixSentenceKeepsTheLastFixAndMarksTheQualityInvalid) {
  run_ticks(10);
  tractor_.set_degradation(hil::pxi::GpsDegradation{gps::FixQuality::kInvalid, 0.0, 3, 9.9});
  run_ticks(10);
  const AntennaFix& t = link_.fix(Antenna::kTractor);
  EXPECT_EQ(t.quality, gps::FixQuality::kInvalid);
  EXPECT_TRUE(t.has_fix);
  EXPECT_NEAR(t.east_m, 12.5, 1e-4);
}

TEST_F(GpsLinkTest, LockstepPollGivesUpOnALineThatIsDown) {
  GpsLink link;
  GpsLinkConfig config;
  config.tractor.device_path = "/nonexistent/tty";
  config.trailer.device_path = trailer_pty_.slave_path();
  ASSERT_EQ(link.configure(config), "");
  EXPECT_FALSE(link.poll_lockstep(0, 1, 0));
  EXPECT_EQ(link.lockstep_counts().shortfalls, 1u);
  EXPECT_EQ(link.driver(Antenna::kTractor).counters().open_failures, 1u);
}


// Lines written straight to the tractor's line, as a receiver configured for them sends them
// (at the datum: 50.8640 N 4.6790 E, 13 m MSL + 47 m geoid = the datum's 60 m).
class GpsLinkSentencesTest : public GpsLinkTest {
 protected:
  void send_and_poll(const std::vector<std::string>& bodies) {
    if (lines_ == 0) link_.poll(0);  // opens the line (which flushes what was queued before)
    for (const auto& body : bodies) {
      const std::string line = gps::test::with_checksum(body) + "\r\n";
      ASSERT_EQ(tractor_pty_.write(std::span<const char>(line.data(), line.size())), line.size());
      ++lines_;
    }
    k_ += 5;
    ASSERT_TRUE(link_.poll_lockstep(k_ * kTick_ns, lines_, 0));
  }
  std::uint64_t lines_ = 0;
};

TEST_F(GpsLinkSentencesTest, AReceiverSendingGnsInsteadOfGgaGivesItsFixes) {
  send_and_poll({"GNGNS,100000.00,5051.84000,N,00440.74000,E,RRRR,21,0.6,13.0,47.0,1.0,0031,S"});
  send_and_poll({"GNGNS,100000.05,5051.84000,N,00440.74000,E,FFFF,19,0.8,13.0,47.0,1.0,0031,S"});
  const AntennaFix& t = link_.fix(Antenna::kTractor);
  ASSERT_TRUE(t.has_fix);
  EXPECT_EQ(t.fixes, 2u);
  EXPECT_EQ(t.quality, gps::FixQuality::kRtkFloat);
  EXPECT_EQ(t.satellites, 19);
  EXPECT_DOUBLE_EQ(t.hdop, 0.8);
  EXPECT_NEAR(t.east_m, 0.0, 1e-3);
  EXPECT_NEAR(t.north_m, 0.0, 1e-3);
  EXPECT_NEAR(t.up_m, 0.0, 1e-3);
  send_and_poll({"GNGNS,100000.10,,,,,NNNN,00,,,,,,V"});
  EXPECT_EQ(t.quality, gps::FixQuality::kInvalid);
  EXPECT_EQ(t.fixes, 2u);
  EXPECT_TRUE(t.has_fix);
}

TEST_F(GpsLinkSentencesTest, GgaAndGnsOfOneEpochAreOneFix) {
  for (const char* time : {"100000.00", "100000.05", "100000.10"}) {
    send_and_poll({std::string("GNGGA,") + time + ",5051.84000,N,00440.74000,E,4,21,0.6,13.0,M,47.0,M,1.0,0031",
                   std::string("GNGNS,") + time + ",5051.84000,N,00440.74000,E,RR,21,0.6,13.0,47.0,1.0,0031,S"});
  }
  EXPECT_EQ(link_.fix(Antenna::kTractor).fixes, 3u);
  EXPECT_EQ(link_.fix(Antenna::kTractor).quality, gps::FixQuality::kRtkFixed);
}

}  // namespace
}  // namespace hitch::vehicle_io
