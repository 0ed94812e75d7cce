#include "hil/pxi/gps_receiver_emulator.hpp"

#include <gtest/gtest.h>

#include <string>
#include <variant>

#include "components/gps/enu.hpp"
#include "components/gps/nmea_framer.hpp"
#include "components/gps/nmea_parser.hpp"
#include "hil/pxi/test/memory_sink.hpp"

namespace hitch::hil::pxi {
namespace {

constexpr std::int64_t kReceiverTick_ns = 10'000'000;

struct Parsed {
  std::vector<gps::GgaData> gga;
  int rmc = 0;
  int gst = 0;
  int rejected = 0;
};

Parsed parse_all(const std::string& bytes) {
  Parsed out;
  gps::NmeaFramer framer;
  framer.feed(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), [&](const gps::FramedLine& line) {
    gps::Sentence s;
    if (line.kind != gps::FramedLineKind::kComplete || !gps::parse_nmea_sentence(line.text, s).ok()) {
      ++out.rejected;
      return;
    }
    if (const auto* gga = std::get_if<gps::GgaData>(&s.data)) out.gga.push_back(*gga);
    if (std::holds_alternative<gps::RmcData>(s.data)) ++out.rmc;
    if (std::holds_alternative<gps::GstData>(s.data)) ++out.gst;
  });
  return out;
}

// Runs the receiver for `ticks` at a fixed antenna position; `at` changes faults per tick.
template <typename At>
std::string run(GpsReceiverEmulator& receiver, test::MemorySink& sink, int ticks, At at) {
  for (int k = 0; k < ticks; ++k) {
    at(k);
    receiver.tick(k * kReceiverTick_ns, 10.0, 20.0);
  }
  return sink.bytes;
}

TEST(GpsReceiverEmulatorTest, SendsGgaRmcGstAt20HzAfterItsLatency) {
  test::MemorySink sink;
  GpsReceiverConfig config;
  GpsReceiverEmulator receiver(config, &sink, nullptr);
  receiver.tick(0, 10.0, 20.0);
  receiver.tick(kReceiverTick_ns, 10.0, 20.0);
  receiver.tick(2 * kReceiverTick_ns, 10.0, 20.0);
  EXPECT_TRUE(sink.bytes.empty());  // 30 ms of latency
  receiver.tick(3 * kReceiverTick_ns, 10.0, 20.0);
  EXPECT_FALSE(sink.bytes.empty());
  for (int k = 4; k <= 102; ++k) receiver.tick(k * kReceiverTick_ns, 10.0, 20.0);
  const Parsed p = parse_all(sink.bytes);
  EXPECT_EQ(p.rejected, 0);
  EXPECT_EQ(p.gga.size(), 20u);  // epochs 0 .. 0.95 s, each out 30 ms later, by 1.02 s
  EXPECT_EQ(p.rmc, 20);
  EXPECT_EQ(p.gst, 20);
  EXPECT_EQ(receiver.counts().sentences_written, 60u);
}

TEST(GpsReceiverEmulatorTest, PositionIsTheDatumFrameWithRtkNoise) {
  test::MemorySink sink(4 << 20);
  GpsReceiverConfig config;
  GpsReceiverEmulator receiver(config, &sink, nullptr);
  const Parsed p = parse_all(run(receiver, sink, 2000, [](int) {}));  // 400 epochs
  const gps::LocalEnuFrame frame(config.datum);
  double sum_e = 0.0, sum_sq_e = 0.0;
  for (const auto& gga : p.gga) {
    const auto enu = frame.to_enu({*gga.lat_deg, *gga.lon_deg, *gga.alt_msl_m + *gga.geoid_separation_m});
    sum_e += enu.east_m - 10.0;
    sum_sq_e += (enu.east_m - 10.0) * (enu.east_m - 10.0);
    EXPECT_NEAR(enu.north_m, 20.0, 0.1);
    EXPECT_NEAR(enu.up_m, config.antenna_height_m, 0.25);
  }
  const double n = static_cast<double>(p.gga.size());
  EXPECT_NEAR(sum_e / n, 0.0, 0.005);
  EXPECT_NEAR(std::sqrt(sum_sq_e / n), config.sigma_m, 0.003);
}

TEST(GpsReceiverEmulatorTest, StoppedReceiverIsSilentAndResumesOnItsGrid) {
  test::MemorySink sink;
  GpsReceiverEmulator receiver(GpsReceiverConfig{}, &sink, nullptr);
  const Parsed p = parse_all(run(receiver, sink, 100, [&](int k) { receiver.set_stopped(k >= 20 && k < 60); }));
  // Epochs at 0..0.15 s before the stop, then 0.6 .. 0.95 s: 4 + 8 epochs.
  EXPECT_EQ(p.gga.size(), 12u);
}

TEST(GpsReceiverEmulatorTest, DegradedFixReportsItsQualityAndSigma) {
  test::MemorySink sink;
  GpsReceiverEmulator receiver(GpsReceiverConfig{}, &sink, nullptr);
  receiver.set_degradation(GpsDegradation{gps::FixQuality::kRtkFloat, 0.3, 9, 1.6});
  const Parsed p = parse_all(run(receiver, sink, 50, [](int) {}));
  ASSERT_FALSE(p.gga.empty());
  EXPECT_EQ(p.gga.back().fix_quality, gps::FixQuality::kRtkFloat);
  EXPECT_EQ(*p.gga.back().satellites_used, 9);
  EXPECT_DOUBLE_EQ(*p.gga.back().hdop, 1.6);
}

TEST(GpsReceiverEmulatorTest, OffsetShiftsTheReportedPosition) {
  test::MemorySink sink;
  GpsReceiverConfig config;
  config.sigma_m = 0.0;
  GpsReceiverEmulator receiver(config, &sink, nullptr);
  receiver.set_offset(5.0, 0.0);
  const Parsed p = parse_all(run(receiver, sink, 20, [](int) {}));
  ASSERT_FALSE(p.gga.empty());
  const auto enu = gps::LocalEnuFrame(config.datum).to_enu({*p.gga[0].lat_deg, *p.gga[0].lon_deg, 0.0});
  EXPECT_NEAR(enu.east_m, 15.0, 1e-3);
  EXPECT_NEAR(enu.north_m, 20.0, 1e-3);
}

TEST(GpsReceiverEmulatorTest, LogGetsTheSameBytesAsTheLine) {
  test::MemorySink line;
  test::MemorySink log;
  GpsReceiverEmulator receiver(GpsReceiverConfig{}, &line, &log);
  run(receiver, line, 50, [](int) {});
  EXPECT_EQ(line.bytes, log.bytes);
}

TEST(GpsReceiverEmulatorTest, CountsBytesTheLineCouldNotTake) {
  test::MemorySink line(100);
  GpsReceiverEmulator receiver(GpsReceiverConfig{}, &line, nullptr);
  run(receiver, line, 50, [](int) {});
  EXPECT_EQ(receiver.counts().bytes_written, 100u);
  EXPECT_GT(receiver.counts().bytes_lost, 0u);
  EXPECT_EQ(receiver.counts().sentences_written, 1u);  // only the first GGA fit whole
}

TEST(GpsReceiverEmulatorTest, SameSeedSameBytesOtherSeedOtherBytes) {
  auto bytes = [](std::uint64_t seed) {
    test::MemorySink sink;
    GpsReceiverConfig config;
    config.seed = seed;
    GpsReceiverEmulator receiver(config, &sink, nullptr);
    return run(receiver, sink, 100, [](int) {});
  };
  EXPECT_EQ(bytes(3), bytes(3));
  EXPECT_NE(bytes(3), bytes(4));
}

}  // namespace
}  // namespace hitch::hil::pxi
