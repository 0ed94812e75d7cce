#pragma once
// One serial RTK receiver as the HIL emulates it: at its rate (20 Hz) it takes
// the antenna's true position in the local frame, adds RTK noise (Gauss-Markov per axis, white
// when the correlation time is 0), converts it to WGS-84 at the datum, and after its latency
// writes GGA, RMC and (optionally) GST to its sink (a pseudo-terminal master) and the same bytes
// to its log (the run's .nmea file). Faults: stop (silent line), degrade (fix quality, sigma,
// satellites, HDOP), offset (a position jump). Same seed, same bytes. No allocation per tick.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "contracts/fix_quality.hpp"
#include "hil/plant/normal_sampler.hpp"
#include "hil/pxi/byte_sink.hpp"
#include "hil/pxi/nmea_sentence_writer.hpp"
#include "hil/scenario/utc_time.hpp"
#include "hil/pxi/wgs84_frame.hpp"

namespace hitch::hil::pxi {

struct GpsReceiverConfig {
  GeodeticPoint datum{50.8640, 4.6790, 60.0};  // the local frame's origin (ENU), ellipsoidal height
  double geoid_separation_m = 47.0;             // GGA altitude = ellipsoidal height - this
  double antenna_height_m = 2.0;                // above the ground plane of the local frame
  double rate_hz = 20.0;
  double latency_s = 0.03;
  double sigma_m = 0.02;           // RTK noise per horizontal axis; vertical twice that
  double correlation_s = 0.0;      // 0: white noise
  contracts::FixQuality quality = contracts::FixQuality::kRtkFixed;
  std::uint8_t satellites = 16;
  double hdop = 0.7;
  double correction_age_s = 1.0;
  bool send_gst = true;
  std::uint64_t unix_time_at_zero_s = kDefaultStartUtcUnixS;  // UTC at simulated time zero
  std::uint64_t seed = 1;
};

// A degraded fix: what the receiver reports instead (rtk_float, dgps, single), with its noise.
struct GpsDegradation {
  contracts::FixQuality quality = contracts::FixQuality::kRtkFloat;
  double sigma_m = 0.3;
  std::uint8_t satellites = 9;
  double hdop = 1.6;
};

struct GpsReceiverCounts {
  std::uint64_t epochs = 0;            // measurements taken
  std::uint64_t sentences_written = 0; // complete lines handed to the sink
  std::uint64_t bytes_written = 0;
  std::uint64_t bytes_lost = 0;        // the sink took fewer bytes than offered
  std::uint64_t log_bytes_lost = 0;
  std::uint64_t epochs_dropped = 0;    // the latency queue was full (latency beyond its capacity)
};

class GpsReceiverEmulator {
 public:
  // sink may not be null; log may be.
  GpsReceiverEmulator(const GpsReceiverConfig& config, ByteSink* sink, ByteSink* log) noexcept;

  // Call every HIL tick, in time order, with the antenna's true position in the local frame
  // (east = x, north = y of the plant). The tick should divide the epoch period (10 ms for
  // 20 Hz) so that epochs are sampled exactly at their times.
  void tick(std::int64_t now_ns, double east_m, double north_m) noexcept;

  void set_stopped(bool stopped) noexcept { stopped_ = stopped; }
  void set_degradation(const std::optional<GpsDegradation>& degradation) noexcept { degradation_ = degradation; }
  void set_offset(double east_m, double north_m) noexcept {
    offset_east_m_ = east_m;
    offset_north_m_ = north_m;
  }

  const GpsReceiverCounts& counts() const noexcept { return counts_; }
  std::int64_t epoch_period_ns() const noexcept { return period_ns_; }

 private:
  struct Pending {
    std::int64_t due_ns = 0;
    ReceiverEpoch epoch{};
  };

  void measure(std::int64_t epoch_ns, double east_m, double north_m) noexcept;
  void emit(const ReceiverEpoch& epoch) noexcept;
  void put(std::span<const char> bytes) noexcept;

  GpsReceiverConfig config_;
  ByteSink* sink_;
  ByteSink* log_;
  Wgs84Frame frame_;
  NormalSampler noise_;
  std::int64_t period_ns_;
  std::int64_t latency_ns_;
  std::int64_t next_epoch_ns_ = 0;
  std::array<Pending, 32> queue_{};
  std::size_t queue_head_ = 0;
  std::size_t queue_size_ = 0;
  std::array<double, 3> noise_state_{};
  bool has_previous_ = false;
  double previous_east_m_ = 0.0;
  double previous_north_m_ = 0.0;
  bool stopped_ = false;
  std::optional<GpsDegradation> degradation_;
  double offset_east_m_ = 0.0;
  double offset_north_m_ = 0.0;
  GpsReceiverCounts counts_{};
  std::array<char, 160> line_{};
};

}  // namespace hitch::hil::pxi
