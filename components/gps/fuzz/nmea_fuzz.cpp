// libFuzzer target: arbitrary bytes through the serial framer and the NMEA parser, as they
// would arrive from a receiver. Besides crashes and sanitizer reports, it traps when a decoded
// sentence breaks the parser's contract (coordinates out of range, half a position), or when
// the fix or the satellite view taken from it breaks theirs (a fix without a position, more
// satellites with a signal than in view, an SNR mean above the maximum).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <variant>

#include "components/gps/nmea_framer.hpp"
#include "components/gps/nmea_parser.hpp"
#include "components/gps/receiver_fix.hpp"
#include "components/gps/satellite_view.hpp"

namespace {

using namespace hitch::gps;

SatelliteView g_view;  // reset for each input: the inputs stay independent

void require(bool condition) {
  if (!condition) __builtin_trap();
}

void check_position(const std::optional<double>& lat_deg, const std::optional<double>& lon_deg) {
  require(lat_deg.has_value() == lon_deg.has_value());
  if (lat_deg) {
    require(std::isfinite(*lat_deg) && std::abs(*lat_deg) <= 90.0);
    require(std::isfinite(*lon_deg) && std::abs(*lon_deg) <= 180.0);
  }
}

void check(const Sentence& sentence) {
  if (const auto* gga = std::get_if<GgaData>(&sentence.data)) {
    check_position(gga->lat_deg, gga->lon_deg);
    require(static_cast<int>(gga->fix_quality) <= 8);
  } else if (const auto* rmc = std::get_if<RmcData>(&sentence.data)) {
    check_position(rmc->lat_deg, rmc->lon_deg);
    require(!rmc->track_deg || (*rmc->track_deg >= 0.0 && *rmc->track_deg <= 360.0));
  } else if (const auto* gsa = std::get_if<GsaData>(&sentence.data)) {
    require(gsa->satellite_count <= kGsaSatelliteSlots);
  } else if (const auto* gns = std::get_if<GnsData>(&sentence.data)) {
    check_position(gns->lat_deg, gns->lon_deg);
    require(gns->mode_count <= kGnsModeSlots);
  } else if (const auto* gll = std::get_if<GllData>(&sentence.data)) {
    check_position(gll->lat_deg, gll->lon_deg);
  } else if (const auto* gsv = std::get_if<GsvData>(&sentence.data)) {
    require(gsv->satellite_count <= kGsvSatelliteSlots && gsv->message_number <= gsv->message_count);
  }
  if (const auto position = reported_position(sentence)) {
    require(std::abs(position->lat_deg) <= 90.0 && std::abs(position->lon_deg) <= 180.0);
  }
  if (const auto fix = fix_sentence(sentence)) require(!fix->has_fix() || (fix->lat_deg && fix->lon_deg));
  // One view across the input's lines, as a receiver's sets arrive.
  g_view.update(sentence);
  for (std::size_t c = 0; c < kConstellationCount; ++c) {
    const ConstellationSky sky = g_view.sky(static_cast<Constellation>(c));
    require(sky.with_signal <= sky.in_view && sky.mean_snr_dbhz <= sky.max_snr_dbhz + 1e-9);
  }
}

void parse_and_check(std::string_view line) {
  Sentence sentence;
  const NmeaParseResult result = parse_nmea_sentence(line, sentence);
  require(static_cast<std::size_t>(result.status) < kNmeaStatusCount);
  if (result.ok()) {
    require(line.size() <= kMaxSentenceChars + 2);
    check(sentence);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  g_view = SatelliteView{};
  parse_and_check(std::string_view(reinterpret_cast<const char*>(data), size));
  NmeaFramer framer;
  // Two chunks, split where the first byte says, to exercise lines that straddle reads.
  const std::size_t split = size == 0 ? 0 : data[0] % (size + 1);
  const auto on_line = [](const FramedLine& line) {
    require(line.text.size() <= kMaxSentenceChars + 1);
    if (line.kind == FramedLineKind::kComplete) parse_and_check(line.text);
  };
  framer.feed(std::span(data, split), on_line);
  framer.feed(std::span(data + split, size - split), on_line);
  return 0;
}
