#include "components/gps/receiver_fix.hpp"

namespace hitch::gps {

void ReceiverFixTracker::update(const Sentence& sentence, std::chrono::nanoseconds now) noexcept {
  const auto* gga = std::get_if<GgaData>(&sentence.data);
  if (gga == nullptr) return;
  const bool has_position = gga->lat_deg.has_value() && gga->lon_deg.has_value();
  current_quality_ = has_position ? gga->fix_quality : FixQuality::kInvalid;
  if (current_quality_ == FixQuality::kInvalid) return;
  last_fix_ = GpsFix{*gga->lat_deg, *gga->lon_deg, gga->alt_msl_m, gga->geoid_separation_m,
                     gga->fix_quality, gga->time, now};
}

std::optional<double> ReceiverFixTracker::fix_age_s(std::chrono::nanoseconds now) const noexcept {
  if (!last_fix_) return std::nullopt;
  return std::chrono::duration<double>(now - last_fix_->received_at).count();
}

}  // namespace hitch::gps
