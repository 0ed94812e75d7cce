#pragma once
// Per receiver: the last valid fix, when it arrived and its quality, so consumers can judge
// its age (a stale fix is a fault for the supervisor). GGA is the fix sentence: it is the one
// that carries the fix quality (RTK fixed 4 / float 5); RMC's mode letter does not say RTK on
// every receiver (the Trimble log in the corpus sends 'D' while GGA reports 4).
#include <chrono>
#include <optional>

#include "components/gps/nmea_types.hpp"

namespace hitch::gps {

struct GpsFix {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  std::optional<double> alt_msl_m;
  std::optional<double> geoid_separation_m;
  FixQuality quality = FixQuality::kInvalid;
  std::optional<UtcTime> utc_time;
  std::chrono::nanoseconds received_at{0};  // on the clock passed to update()
};

class ReceiverFixTracker {
 public:
  // Takes a GGA with a position and a quality other than invalid as the new fix; a GGA that
  // reports no fix sets the current quality to invalid and keeps the last fix (its age grows).
  void update(const Sentence& sentence, std::chrono::nanoseconds now) noexcept;

  const std::optional<GpsFix>& last_fix() const noexcept { return last_fix_; }
  // Quality of the most recent GGA (invalid before the first).
  FixQuality current_quality() const noexcept { return current_quality_; }
  // Seconds since the last valid fix arrived; nullopt before the first.
  std::optional<double> fix_age_s(std::chrono::nanoseconds now) const noexcept;

 private:
  std::optional<GpsFix> last_fix_;
  FixQuality current_quality_ = FixQuality::kInvalid;
};

}  // namespace hitch::gps
