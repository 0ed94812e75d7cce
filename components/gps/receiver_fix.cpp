#include "components/gps/receiver_fix.hpp"

namespace hitch::gps {

FixQuality gns_fix_quality(const GnsData& gns) noexcept {
  if (gns.mode_count == 0 || gns.navigational_status == 'U' || gns.navigational_status == 'V') {
    return FixQuality::kInvalid;
  }
  switch (gns.modes[0]) {
    case ModeIndicator::kAutonomous: return FixQuality::kGps;
    case ModeIndicator::kDifferential: return FixQuality::kDgps;
    case ModeIndicator::kPrecise: return FixQuality::kPps;
    case ModeIndicator::kRtkFixed: return FixQuality::kRtkFixed;
    case ModeIndicator::kRtkFloat: return FixQuality::kRtkFloat;
    case ModeIndicator::kEstimated: return FixQuality::kEstimated;
    case ModeIndicator::kManual: return FixQuality::kManual;
    case ModeIndicator::kSimulator: return FixQuality::kSimulation;
    case ModeIndicator::kNotValid: return FixQuality::kInvalid;
  }
  return FixQuality::kInvalid;
}

std::optional<FixSentence> fix_sentence(const Sentence& sentence) noexcept {
  FixSentence fix;
  fix.type = sentence.type;
  if (const auto* gga = std::get_if<GgaData>(&sentence.data)) {
    fix.time = gga->time;
    fix.lat_deg = gga->lat_deg;
    fix.lon_deg = gga->lon_deg;
    fix.quality = gga->fix_quality;
    fix.satellites_used = gga->satellites_used;
    fix.hdop = gga->hdop;
    fix.alt_msl_m = gga->alt_msl_m;
    fix.geoid_separation_m = gga->geoid_separation_m;
  } else if (const auto* gns = std::get_if<GnsData>(&sentence.data)) {
    fix.time = gns->time;
    fix.lat_deg = gns->lat_deg;
    fix.lon_deg = gns->lon_deg;
    fix.quality = gns_fix_quality(*gns);
    fix.satellites_used = gns->satellites_used;
    fix.hdop = gns->hdop;
    fix.alt_msl_m = gns->alt_msl_m;
    fix.geoid_separation_m = gns->geoid_separation_m;
  } else {
    return std::nullopt;
  }
  if (!fix.lat_deg || !fix.lon_deg) fix.quality = FixQuality::kInvalid;
  return fix;
}

bool FixEpochFilter::repeats_epoch(const FixSentence& fix) noexcept {
  const bool repeat = fix.time && last_time_ && *fix.time == *last_time_ && fix.type != last_type_;
  if (!repeat) {
    last_time_ = fix.time;
    last_type_ = fix.type;
  }
  return repeat;
}

void ReceiverFixTracker::update(const Sentence& sentence, std::chrono::nanoseconds now) noexcept {
  const auto fix = fix_sentence(sentence);
  if (!fix || epochs_.repeats_epoch(*fix)) return;
  current_quality_ = fix->quality;
  if (!fix->has_fix()) return;
  last_fix_ = GpsFix{*fix->lat_deg, *fix->lon_deg, fix->alt_msl_m, fix->geoid_separation_m, fix->quality,
                     fix->satellites_used, fix->hdop, fix->time, fix->type, now};
}

std::optional<double> ReceiverFixTracker::fix_age_s(std::chrono::nanoseconds now) const noexcept {
  if (!last_fix_) return std::nullopt;
  return std::chrono::duration<double>(now - last_fix_->received_at).count();
}

}  // namespace hitch::gps
