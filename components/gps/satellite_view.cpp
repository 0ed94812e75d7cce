#include "components/gps/satellite_view.hpp"

#include <algorithm>

namespace hitch::gps {
namespace {

constexpr std::int16_t kNotInView = -2;

bool in(std::uint16_t id, std::uint16_t low, std::uint16_t high) noexcept { return id >= low && id <= high; }

std::optional<Constellation> by_legacy_range(std::uint16_t id) noexcept {
  if (in(id, 1, 32)) return Constellation::kGps;
  if (in(id, 33, 64)) return Constellation::kSbas;
  if (in(id, 65, 96)) return Constellation::kGlonass;
  if (in(id, 193, 202)) return Constellation::kQzss;
  return std::nullopt;
}

}  // namespace

std::string_view to_string(Constellation constellation) noexcept {
  constexpr std::array<std::string_view, kConstellationCount> kNames{"GPS", "SBAS", "GLONASS", "Galileo",
                                                                      "BeiDou", "QZSS", "NavIC"};
  return kNames[static_cast<std::size_t>(constellation)];
}

std::optional<Constellation> constellation_of(Talker talker, std::uint16_t nmea_id) noexcept {
  switch (talker) {
    case Talker::kGps:
    case Talker::kMultiGnss:
    case Talker::kOther: return by_legacy_range(nmea_id);
    case Talker::kGlonass: return in(nmea_id, 65, 96) ? std::optional(Constellation::kGlonass) : std::nullopt;
    case Talker::kGalileo: return in(nmea_id, 1, 36) ? std::optional(Constellation::kGalileo) : std::nullopt;
    case Talker::kBeidou:
    case Talker::kBeidouLegacy: return in(nmea_id, 1, 63) ? std::optional(Constellation::kBeidou) : std::nullopt;
    case Talker::kQzss: return in(nmea_id, 1, 10) || in(nmea_id, 193, 202) ? std::optional(Constellation::kQzss) : std::nullopt;
    case Talker::kNavic: return in(nmea_id, 1, 14) ? std::optional(Constellation::kNavic) : std::nullopt;
  }
  return std::nullopt;
}

void SatelliteView::update(const Sentence& sentence) noexcept {
  const auto* gsv = std::get_if<GsvData>(&sentence.data);
  if (gsv == nullptr) return;
  const std::size_t signal = gsv->signal_id ? std::min<std::size_t>(*gsv->signal_id, kSignals - 2) : kSignals - 1;
  Stream& stream = streams_[static_cast<std::size_t>(sentence.talker) * kSignals + signal];
  // Message 1 starts a set; a message out of order drops the set being assembled.
  if (gsv->message_number == 1) {
    stream.pending.count = 0;
    stream.next_message = 1;
  }
  if (gsv->message_number != stream.next_message) {
    stream.next_message = 0;  // waits for the next message 1
    return;
  }
  for (std::size_t i = 0; i < gsv->satellite_count && stream.pending.count < kSlots; ++i) {
    const SatelliteInView& s = gsv->satellites[i];
    stream.pending.satellites[stream.pending.count++] = {s.id, s.snr_dbhz ? static_cast<std::int16_t>(*s.snr_dbhz)
                                                                          : static_cast<std::int16_t>(-1)};
  }
  ++stream.next_message;
  if (gsv->message_number == gsv->message_count) {
    stream.complete = stream.pending;
    stream.has_complete = true;
    stream.next_message = 0;
    ++complete_sets_;
  }
}

void SatelliteView::table(Table& out) const noexcept {
  for (auto& row : out) row.fill(kNotInView);
  for (std::size_t s = 0; s < streams_.size(); ++s) {
    const Stream& stream = streams_[s];
    if (!stream.has_complete) continue;
    const auto talker = static_cast<Talker>(s / kSignals);
    for (std::size_t i = 0; i < stream.complete.count; ++i) {
      const Satellite& sat = stream.complete.satellites[i];
      const auto constellation = constellation_of(talker, sat.id);
      if (!constellation || sat.id > 255) continue;
      std::int16_t& best = out[static_cast<std::size_t>(*constellation)][sat.id];
      best = std::max(best, sat.snr_dbhz);
    }
  }
}

ConstellationSky SatelliteView::sky(Constellation constellation) const noexcept {
  Table all;
  table(all);
  ConstellationSky sky;
  double sum = 0.0;
  for (const std::int16_t snr : all[static_cast<std::size_t>(constellation)]) {
    if (snr == kNotInView) continue;
    ++sky.in_view;
    if (snr < 0) continue;
    ++sky.with_signal;
    sum += snr;
    sky.max_snr_dbhz = std::max<std::uint8_t>(sky.max_snr_dbhz, static_cast<std::uint8_t>(snr));
  }
  sky.mean_snr_dbhz = sky.with_signal > 0 ? sum / sky.with_signal : 0.0;
  return sky;
}

std::optional<std::uint8_t> SatelliteView::snr_dbhz(Constellation constellation, std::uint16_t nmea_id) const noexcept {
  if (nmea_id > 255) return std::nullopt;
  Table all;
  table(all);
  const std::int16_t snr = all[static_cast<std::size_t>(constellation)][nmea_id];
  if (snr < 0) return std::nullopt;
  return static_cast<std::uint8_t>(snr);
}

}  // namespace hitch::gps
