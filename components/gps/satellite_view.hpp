#pragma once
// The sky a receiver reports in its GSV sentences, per constellation: satellites in view, those
// with a signal (an SNR), and their SNR (mean and max, dB-Hz). A receiver sends one GSV set per
// talker and, in NMEA 4.10 and later, per signal (u-blox: GPS L1 C/A and L2 as two sets); each
// set is taken when its last message arrives, and the view is the union of the newest complete
// set of each, a satellite counted once with its best SNR over its signals. The constellation of
// a satellite is its NMEA id's (NMEA 0183 4.11): under GP 1-32 GPS, 33-64 SBAS, 193-202 QZSS;
// GL 65-96 GLONASS; GA Galileo; GB/BD BeiDou; GQ/QZ QZSS; GI NavIC; under GN, GPS, SBAS and
// GLONASS by the same ranges. Fixed storage: no allocation.
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "components/gps/nmea_types.hpp"

namespace hitch::gps {

enum class Constellation : std::uint8_t { kGps, kSbas, kGlonass, kGalileo, kBeidou, kQzss, kNavic };
inline constexpr std::size_t kConstellationCount = 7;
std::string_view to_string(Constellation constellation) noexcept;  // "GPS", "SBAS", ...

// nullopt for an id outside its talker's ranges.
std::optional<Constellation> constellation_of(Talker talker, std::uint16_t nmea_id) noexcept;

struct ConstellationSky {
  std::uint8_t in_view = 0;
  std::uint8_t with_signal = 0;  // an SNR reported
  double mean_snr_dbhz = 0.0;    // over those with a signal (0 without any)
  std::uint8_t max_snr_dbhz = 0;
};

class SatelliteView {
 public:
  // Takes GSV sentences; every other sentence is ignored.
  void update(const Sentence& sentence) noexcept;
  ConstellationSky sky(Constellation constellation) const noexcept;
  // A satellite's best SNR over its signals; nullopt when not in view or without a signal.
  std::optional<std::uint8_t> snr_dbhz(Constellation constellation, std::uint16_t nmea_id) const noexcept;
  std::uint64_t complete_sets() const noexcept { return complete_sets_; }

 private:
  static constexpr std::size_t kTalkers = 9;   // Talker's values
  static constexpr std::size_t kSignals = 17;  // signal id 0..15, and none
  static constexpr std::size_t kSlots = 64;    // satellites in one set (GSV's field is two digits)
  struct Satellite {
    std::uint16_t id = 0;
    std::int16_t snr_dbhz = -1;  // -1: no signal
  };
  struct Set {
    std::array<Satellite, kSlots> satellites{};
    std::uint8_t count = 0;
  };
  struct Stream {
    Set pending;
    Set complete;
    std::uint8_t next_message = 1;  // the message number the pending set expects
    bool has_complete = false;
  };
  // For each constellation and NMEA id (0..255): the best SNR, -1 in view without a signal,
  // -2 not in view.
  using Table = std::array<std::array<std::int16_t, 256>, kConstellationCount>;
  void table(Table& out) const noexcept;

  std::array<Stream, kTalkers * kSignals> streams_{};
  std::uint64_t complete_sets_ = 0;
};

}  // namespace hitch::gps
