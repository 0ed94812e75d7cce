#include "components/gps/nmea_framer.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace hitch::gps {
namespace {

struct Line {
  FramedLineKind kind;
  std::string text;
};

std::vector<Line> feed_in_chunks(NmeaFramer& framer, std::string_view bytes, std::size_t chunk) {
  std::vector<Line> lines;
  for (std::size_t at = 0; at < bytes.size(); at += chunk) {
    const std::string_view part = bytes.substr(at, chunk);
    framer.feed(std::span(reinterpret_cast<const std::uint8_t*>(part.data()), part.size()),
                [&](const FramedLine& line) { lines.push_back({line.kind, std::string(line.text)}); });
  }
  return lines;
}

TEST(NmeaFramerTest, ReassemblesLinesSplitAcrossReadsOfAnySize) {
  const std::string stream = "$GPHDT,274.07,T*03\r\n$GNVTG,,T,,M,0.013,N,0.024,K,D*3C\r\n";
  for (std::size_t chunk = 1; chunk <= stream.size(); ++chunk) {
    NmeaFramer framer;
    const auto lines = feed_in_chunks(framer, stream, chunk);
    ASSERT_EQ(lines.size(), 2U) << "chunk " << chunk;
    EXPECT_EQ(lines[0].text, "$GPHDT,274.07,T*03");
    EXPECT_EQ(lines[1].text, "$GNVTG,,T,,M,0.013,N,0.024,K,D*3C");
    EXPECT_EQ(framer.garbage_bytes(), 0U);
  }
}

TEST(NmeaFramerTest, CountsGarbageBetweenSentences) {
  NmeaFramer framer;
  const auto lines = feed_in_chunks(framer, "xx\x01\xff$GPHDT,274.07,T*03\nnoise\r\n$GPHDT,274.07,T*03\n", 7);
  ASSERT_EQ(lines.size(), 2U);
  EXPECT_EQ(lines[0].kind, FramedLineKind::kComplete);
  // Terminators outside a line (the '\n' of a CR LF pair) are not garbage.
  EXPECT_EQ(framer.garbage_bytes(), 4U + 5U);
}

TEST(NmeaFramerTest, AcceptsLinesEndedByLineFeedOrCarriageReturnAlone) {
  NmeaFramer framer;
  const auto lines = feed_in_chunks(framer, "$A*00\n$B*00\r$C*00\r\n", 3);
  ASSERT_EQ(lines.size(), 3U);
  EXPECT_EQ(lines[0].text, "$A*00");
  EXPECT_EQ(lines[1].text, "$B*00");
  EXPECT_EQ(lines[2].text, "$C*00");
}

TEST(NmeaFramerTest, ReportsALineCutShortByTheNextStart) {
  NmeaFramer framer;
  const auto lines = feed_in_chunks(framer, "$GPGGA,1234$GPHDT,274.07,T*03\r\n", 5);
  ASSERT_EQ(lines.size(), 2U);
  EXPECT_EQ(lines[0].kind, FramedLineKind::kInterrupted);
  EXPECT_EQ(lines[0].text, "$GPGGA,1234");
  EXPECT_EQ(lines[1].kind, FramedLineKind::kComplete);
}

TEST(NmeaFramerTest, DropsAnOverlongLineOnceAndRecovers) {
  NmeaFramer framer;
  std::string stream(1, '$');
  stream.append(1000, 'A').append("\r\n$GPHDT,274.07,T*03\r\n");
  const auto lines = feed_in_chunks(framer, stream, 64);
  ASSERT_EQ(lines.size(), 2U);
  EXPECT_EQ(lines[0].kind, FramedLineKind::kOverlong);
  EXPECT_EQ(lines[1].text, "$GPHDT,274.07,T*03");
}

TEST(NmeaFramerTest, AbandonReportsAPartialLine) {
  NmeaFramer framer;
  EXPECT_TRUE(feed_in_chunks(framer, "$GPHDT,27", 4).empty());
  EXPECT_TRUE(framer.abandon_partial_line());
  EXPECT_FALSE(framer.abandon_partial_line());
  const auto lines = feed_in_chunks(framer, "4.07,T*03\r\n", 4);
  EXPECT_TRUE(lines.empty());  // the tail of the abandoned line is garbage, not a sentence
}

TEST(NmeaFramerTest, KeepsADoubledStartDelimiterInTheLineAndFramesEncapsulatedSentences) {
  for (std::size_t chunk = 1; chunk <= 8; ++chunk) {
    NmeaFramer framer;
    const auto lines = feed_in_chunks(framer, "$$GPHDT,274.07,T*03\r\n!AIVDM,1,1,,A,15RT,0*00\n$GPHDT,2$GPHDT,274.07,T*03\n", chunk);
    ASSERT_EQ(lines.size(), 4U) << "chunk " << chunk;
    EXPECT_EQ(lines[0].text, "$$GPHDT,274.07,T*03");
    EXPECT_EQ(lines[1].text, "!AIVDM,1,1,,A,15RT,0*00");
    EXPECT_EQ(lines[2].kind, FramedLineKind::kInterrupted);  // a '$' later in a line still cuts it
    EXPECT_EQ(lines[2].text, "$GPHDT,2");
    EXPECT_EQ(lines[3].text, "$GPHDT,274.07,T*03");
    EXPECT_EQ(framer.garbage_bytes(), 0U);
  }
}

}  // namespace
}  // namespace hitch::gps
