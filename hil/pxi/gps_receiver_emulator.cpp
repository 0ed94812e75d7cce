#include "hil/pxi/gps_receiver_emulator.hpp"

#include <cmath>
#include <numbers>

namespace hitch::hil::pxi {

GpsReceiverEmulator::GpsReceiverEmulator(const GpsReceiverConfig& config, ByteSink* sink, ByteSink* log) noexcept
    : config_(config),
      sink_(sink),
      log_(log),
      frame_(config.datum),
      noise_(config.seed),
      period_ns_(std::llround(1e9 / config.rate_hz)),
      latency_ns_(std::llround(config.latency_s * 1e9)) {}

void GpsReceiverEmulator::tick(std::int64_t now_ns, double east_m, double north_m) noexcept {
  if (now_ns >= next_epoch_ns_) {
    // A silent receiver still keeps its epoch grid: it resumes on the grid after the fault.
    if (!stopped_) measure(next_epoch_ns_, east_m, north_m);
    while (next_epoch_ns_ <= now_ns) next_epoch_ns_ += period_ns_;
  }
  while (queue_size_ > 0 && queue_[queue_head_].due_ns <= now_ns) {
    const ReceiverEpoch& epoch = queue_[queue_head_].epoch;
    if (!stopped_) emit(epoch);
    queue_head_ = (queue_head_ + 1) % queue_.size();
    --queue_size_;
  }
}

void GpsReceiverEmulator::measure(std::int64_t epoch_ns, double east_m, double north_m) noexcept {
  ++counts_.epochs;
  const double sigma = degradation_ ? degradation_->sigma_m : config_.sigma_m;
  // Gauss-Markov noise, stationary standard deviation sigma (vertical 2 sigma).
  const double dt = static_cast<double>(period_ns_) * 1e-9;
  const double a = config_.correlation_s > 0.0 ? std::exp(-dt / config_.correlation_s) : 0.0;
  const double b = std::sqrt(1.0 - a * a);
  noise_state_[0] = a * noise_state_[0] + b * noise_.normal(sigma);
  noise_state_[1] = a * noise_state_[1] + b * noise_.normal(sigma);
  noise_state_[2] = a * noise_state_[2] + b * noise_.normal(2.0 * sigma);

  ReceiverEpoch e;
  // Date and time of day from one integer clock: a run across midnight changes the date.
  const UtcInstant utc = utc_instant_of(config_.unix_time_at_zero_s, epoch_ns);
  e.utc_seconds_of_day = utc.seconds_of_day;
  e.date = utc.date;
  const GeodeticPoint g = frame_.to_geodetic(east_m + offset_east_m_ + noise_state_[0],
                                             north_m + offset_north_m_ + noise_state_[1],
                                             config_.antenna_height_m + noise_state_[2]);
  e.lat_deg = g.lat_deg;
  e.lon_deg = g.lon_deg;
  e.alt_msl_m = g.height_m - config_.geoid_separation_m;
  e.geoid_separation_m = config_.geoid_separation_m;
  e.quality = degradation_ ? degradation_->quality : config_.quality;
  e.has_position = e.quality != contracts::FixQuality::kInvalid;
  e.satellites = degradation_ ? degradation_->satellites : config_.satellites;
  e.hdop = degradation_ ? degradation_->hdop : config_.hdop;
  e.correction_age_s = config_.correction_age_s;
  e.sigma_m = sigma;
  if (has_previous_) {
    const double de = east_m - previous_east_m_;
    const double dn = north_m - previous_north_m_;
    e.speed_mps = std::hypot(de, dn) / dt;
    double track = std::atan2(de, dn) * 180.0 / std::numbers::pi;
    if (track < 0.0) track += 360.0;
    e.track_deg = e.speed_mps > 0.05 ? track : 0.0;
  }
  has_previous_ = true;
  previous_east_m_ = east_m;
  previous_north_m_ = north_m;

  if (queue_size_ == queue_.size()) {
    ++counts_.epochs_dropped;
    return;
  }
  queue_[(queue_head_ + queue_size_) % queue_.size()] = Pending{epoch_ns + latency_ns_, e};
  ++queue_size_;
}

void GpsReceiverEmulator::emit(const ReceiverEpoch& epoch) noexcept {
  const std::span<char> line(line_);
  if (const std::size_t n = write_gga(epoch, line); n > 0) put(line.first(n));
  if (const std::size_t n = write_rmc(epoch, line); n > 0) put(line.first(n));
  if (config_.send_gst && epoch.has_position) {
    if (const std::size_t n = write_gst(epoch, line); n > 0) put(line.first(n));
  }
}

void GpsReceiverEmulator::put(std::span<const char> bytes) noexcept {
  const std::size_t taken = sink_->write(bytes);
  counts_.bytes_written += taken;
  counts_.bytes_lost += bytes.size() - taken;
  if (taken == bytes.size()) ++counts_.sentences_written;
  if (log_ != nullptr) counts_.log_bytes_lost += bytes.size() - log_->write(bytes);
}

}  // namespace hitch::hil::pxi
