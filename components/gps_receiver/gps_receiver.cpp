#include "components/gps_receiver/gps_receiver.hpp"

#include <algorithm>
#include <string>
#include <thread>
#include <variant>

namespace hitch::gps_receiver {
namespace {

// Lockstep: how often a tick polls a line for the lines the emulator wrote before giving up
// (the rest is read in a later tick, and the tick counts as a lockstep shortfall).
constexpr int kMaxLockstepPolls = 1000;

}  // namespace

rt::ReturnCode GpsReceiver::on_configure(const YAML::Node& parameters, std::uint64_t) {
  const std::string antenna = parameters && parameters["antenna"] ? parameters["antenna"].as<std::string>() : "";
  if (antenna != "tractor" && antenna != "trailer") return rt::ReturnCode::error;
  const std::size_t index = antenna == "tractor" ? 0 : 1;
  if (driver_.configure(devices_.serial[index]) != gps::SerialGpsConfigError::kNone) return rt::ReturnCode::error;
  frame_ = gps::LocalEnuFrame(devices_.datum);
  sink_.sample = {};
  sink_.frame = &frame_;
  sink_.epochs = gps::FixEpochFilter{};
  lockstep_lines_ = devices_.lockstep_lines[index];
  connects_seen_ = 0;
  lines_flushed_ = 0;
  lockstep_shortfalls_ = 0;
  return rt::ReturnCode::ok;
}

void GpsReceiver::Sink::on_sentence(const gps::Sentence& sentence, std::chrono::nanoseconds received_at) noexcept {
  if (const auto gga = gps::fix_sentence(sentence)) {  // GGA or GNS
    if (epochs.repeats_epoch(*gga)) return;
    sample.quality = gga->quality;
    sample.satellites = gga->satellites_used.value_or(0);
    if (gga->hdop) sample.hdop = *gga->hdop;
    if (sample.quality == gps::FixQuality::kInvalid) return;
    // Ellipsoidal height from the altitude above the geoid and the geoid separation.
    const double height = gga->alt_msl_m.value_or(0.0) + gga->geoid_separation_m.value_or(0.0);
    const gps::Enu enu = frame->to_enu(gps::Geodetic{*gga->lat_deg, *gga->lon_deg, height});
    sample.east_m = enu.east_m;
    sample.north_m = enu.north_m;
    sample.up_m = enu.up_m;
    sample.received_at_ns = received_at.count();
    sample.has_fix = true;
    ++sample.fixes;
  } else if (const auto* gst = std::get_if<gps::GstData>(&sentence.data)) {
    if (gst->lat_sigma_m && gst->lon_sigma_m) sample.sigma_m = std::max(*gst->lat_sigma_m, *gst->lon_sigma_m);
  }
}

std::uint64_t GpsReceiver::lines_read() const noexcept {
  const auto& c = driver_.counters();
  return c.accepted + c.rejected_total();
}

void GpsReceiver::note_open(std::uint64_t lines_written) noexcept {
  const std::uint64_t connects = driver_.counters().connects;
  if (connects == connects_seen_) return;
  connects_seen_ = connects;
  // In lockstep the emulator writes only between steps, so every line written so far and not
  // read is in the buffer that this open flushed.
  const std::uint64_t read = lines_read();
  lines_flushed_ = lines_written > read ? lines_written - read : 0;
}

bool GpsReceiver::lockstep_lines_missing(std::uint64_t lines_written) const noexcept {
  return lines_read() + lines_flushed_ < lines_written;
}

rt::ReturnCode GpsReceiver::step(const rt::StepContext& context) noexcept {
  const std::chrono::nanoseconds now(context.now_ns);
  driver_.poll(now, &sink_);
  if (lockstep_lines_ != nullptr) {
    const std::uint64_t written = lockstep_lines_->lines_written();
    note_open(written);
    // A line that is down (reconnect backoff) delivers nothing this tick: do not spin on it.
    for (int i = 1; i < kMaxLockstepPolls && lockstep_lines_missing(written) && driver_.connected(); ++i) {
      std::this_thread::yield();
      driver_.poll(now, &sink_);
      note_open(written);
    }
    if (lockstep_lines_missing(written) && driver_.connected()) ++lockstep_shortfalls_;
  }
  sink_.sample.lines = lines_read();
  fix.write(sink_.sample);
  return rt::ReturnCode::ok;
}

}  // namespace hitch::gps_receiver
