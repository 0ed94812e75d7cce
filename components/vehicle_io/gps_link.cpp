#include "components/vehicle_io/gps_link.hpp"

#include <algorithm>
#include <thread>
#include <variant>

namespace hitch::vehicle_io {

std::string GpsLink::configure(const GpsLinkConfig& config) {
  frame_ = gps::LocalEnuFrame(config.datum);
  const gps::SerialGpsConfig* configs[2] = {&config.tractor, &config.trailer};
  const char* names[2] = {"tractor", "trailer"};
  for (std::size_t i = 0; i < antennas_.size(); ++i) {
    const auto error = antennas_[i].driver.configure(*configs[i]);
    if (error != gps::SerialGpsConfigError::kNone) return std::string(names[i]) + " receiver: " + std::string(gps::describe(error));
    antennas_[i].driver.start_reader();  // only with stamp_at_arrival
    antennas_[i].fix = AntennaFix{};
    antennas_[i].epochs = gps::FixEpochFilter{};
    antennas_[i].frame = &frame_;
  }
  lockstep_ = GpsLockstepCounts{};
  return {};
}

void GpsLink::AntennaChannel::on_sentence(const gps::Sentence& sentence, std::chrono::nanoseconds received_at) noexcept {
  if (const auto gga = gps::fix_sentence(sentence)) {  // GGA or GNS
    if (epochs.repeats_epoch(*gga)) return;
    fix.quality = gga->quality;
    fix.satellites = gga->satellites_used.value_or(0);
    if (gga->hdop) fix.hdop = *gga->hdop;
    if (fix.quality == gps::FixQuality::kInvalid) return;
    // Ellipsoidal height from the altitude above the geoid and the geoid separation.
    const double height = gga->alt_msl_m.value_or(0.0) + gga->geoid_separation_m.value_or(0.0);
    const gps::Enu enu = frame->to_enu(gps::Geodetic{*gga->lat_deg, *gga->lon_deg, height});
    fix.east_m = enu.east_m;
    fix.north_m = enu.north_m;
    fix.up_m = enu.up_m;
    fix.received_at_ns = received_at.count();
    fix.has_fix = true;
    ++fix.fixes;
  } else if (const auto* gst = std::get_if<gps::GstData>(&sentence.data)) {
    if (gst->lat_sigma_m && gst->lon_sigma_m) fix.sigma_m = std::max(*gst->lat_sigma_m, *gst->lon_sigma_m);
  }
}

void GpsLink::poll(std::int64_t now_ns) noexcept {
  for (auto& a : antennas_) a.driver.poll(std::chrono::nanoseconds(now_ns), &a);
}

std::uint64_t GpsLink::lines_read(Antenna antenna) const noexcept {
  const auto& c = antennas_[index(antenna)].driver.counters();
  return c.accepted + c.rejected_total();
}

bool GpsLink::poll_lockstep(std::int64_t now_ns, std::uint64_t tractor_lines_written,
                            std::uint64_t trailer_lines_written, int max_polls) noexcept {
  for (int i = 0; i < max_polls; ++i) {
    if (i > 0) {
      ++lockstep_.extra_polls;
      std::this_thread::yield();
    }
    poll(now_ns);
    ++lockstep_.polls;
    if (lines_read(Antenna::kTractor) >= tractor_lines_written && lines_read(Antenna::kTrailer) >= trailer_lines_written) {
      return true;
    }
    // A line that is down (reconnect backoff) will not deliver this tick: do not spin on it.
    if (!antennas_[0].driver.connected() || !antennas_[1].driver.connected()) break;
  }
  ++lockstep_.shortfalls;
  return false;
}

}  // namespace hitch::vehicle_io
