#pragma once
// Per receiver: the last valid fix, when it arrived and its quality, so consumers can judge
// its age (a stale fix is a fault for the supervisor). The fix sentences are GGA and GNS (the
// NMEA 4.x multi-constellation fix a receiver may send instead of GGA): both carry the fix
// quality (RTK fixed / float) and the satellites used; RMC's mode letter does not say RTK on
// every receiver (the Trimble log in the corpus sends 'D' while GGA reports 4).
#include <chrono>
#include <cstdint>
#include <optional>

#include "components/gps/nmea_types.hpp"

namespace hitch::gps {

// A GGA or a GNS in GGA's terms, so that every consumer takes either alike.
struct FixSentence {
  SentenceType type = SentenceType::kGga;
  std::optional<UtcTime> time;
  std::optional<double> lat_deg;  // present together with lon_deg
  std::optional<double> lon_deg;
  FixQuality quality = FixQuality::kInvalid;  // invalid without a position
  std::optional<std::uint8_t> satellites_used;
  std::optional<double> hdop;
  std::optional<double> alt_msl_m;
  std::optional<double> geoid_separation_m;
  bool has_fix() const noexcept { return quality != FixQuality::kInvalid; }
};

// nullopt for any sentence but GGA and GNS.
std::optional<FixSentence> fix_sentence(const Sentence& sentence) noexcept;

// GNS's fix as GGA's quality, from the mode letter of the first constellation (the one gpsd
// reads, and reported_position's rule): N invalid, A GPS, D DGPS, P PPS (precise), R RTK
// fixed, F RTK float, E estimated, M manual, S simulation; invalid also when the navigational
// status is U (unsafe) or V (not valid).
FixQuality gns_fix_quality(const GnsData& gns) noexcept;

// A receiver configured to send both GGA and GNS reports each epoch twice. A fix sentence of the
// other type with the UTC time of the one before repeats that epoch: one fix, not two. (The
// same type with the same time is not a repeat: a receiver stuck on one epoch must age out.)
class FixEpochFilter {
 public:
  bool repeats_epoch(const FixSentence& fix) noexcept;

 private:
  std::optional<UtcTime> last_time_;
  SentenceType last_type_ = SentenceType::kGga;
};

struct GpsFix {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  std::optional<double> alt_msl_m;
  std::optional<double> geoid_separation_m;
  FixQuality quality = FixQuality::kInvalid;
  std::optional<std::uint8_t> satellites_used;
  std::optional<double> hdop;
  std::optional<UtcTime> utc_time;
  SentenceType sentence = SentenceType::kGga;  // the fix sentence it came from
  std::chrono::nanoseconds received_at{0};     // on the clock passed to update()
};

class ReceiverFixTracker {
 public:
  // Takes a GGA or GNS with a position and a quality other than invalid as the new fix; one
  // that reports no fix sets the current quality to invalid and keeps the last fix (its age
  // grows). The second fix sentence of an epoch (FixEpochFilter) changes nothing.
  void update(const Sentence& sentence, std::chrono::nanoseconds now) noexcept;

  const std::optional<GpsFix>& last_fix() const noexcept { return last_fix_; }
  // Quality of the most recent GGA or GNS (invalid before the first).
  FixQuality current_quality() const noexcept { return current_quality_; }
  // Seconds since the last valid fix arrived; nullopt before the first.
  std::optional<double> fix_age_s(std::chrono::nanoseconds now) const noexcept;

 private:
  std::optional<GpsFix> last_fix_;
  FixQuality current_quality_ = FixQuality::kInvalid;
  FixEpochFilter epochs_;
};

}  // namespace hitch::gps
