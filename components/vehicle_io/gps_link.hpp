#pragma once
// The vehicle's two RTK receivers (tractor rear-axle centre, trailer centre) as the controller
// sees them: two SerialGpsDrivers on serial lines (real ports on the vehicle, pseudo-terminals
// against the HIL), each antenna's latest fix converted into the local east-north-up frame of
// the datum, its quality, its GST sigma and its age. Time is passed in. No allocation after
// configure().
#include <array>
#include <chrono>
#include <cstdint>
#include <limits>
#include <string>

#include "components/gps/enu.hpp"
#include "components/gps/serial_gps_driver.hpp"

namespace hitch::vehicle_io {

enum class Antenna : std::uint8_t { kTractor = 0, kTrailer = 1 };

struct AntennaFix {
  bool has_fix = false;  // a valid GGA or GNS position has arrived at least once
  double east_m = 0.0;   // x of the local frame
  double north_m = 0.0;  // y
  double up_m = 0.0;
  gps::FixQuality quality = gps::FixQuality::kInvalid;  // of the latest GGA or GNS
  std::uint8_t satellites = 0;
  double hdop = std::numeric_limits<double>::quiet_NaN();
  double sigma_m = std::numeric_limits<double>::quiet_NaN();  // latest GST, max of lat/lon sigma
  std::int64_t received_at_ns = 0;  // on the caller's clock, when the latest valid fix arrived
  std::uint64_t fixes = 0;          // valid fixes so far: a new one arrived when this changes

  // Seconds since the latest valid fix; +inf before the first.
  double fix_age_s(std::int64_t now_ns) const noexcept {
    return has_fix ? static_cast<double>(now_ns - received_at_ns) * 1e-9 : std::numeric_limits<double>::infinity();
  }
};

struct GpsLinkConfig {
  gps::SerialGpsConfig tractor;
  gps::SerialGpsConfig trailer;
  gps::Geodetic datum{50.8640, 4.6790, 60.0};  // origin of the local frame (the HIL's datum)
};

struct GpsLockstepCounts {
  std::uint64_t polls = 0;
  std::uint64_t extra_polls = 0;   // polls beyond the first that a tick needed
  std::uint64_t shortfalls = 0;    // ticks that ended before every written line was read
};

class GpsLink {
 public:
  // Empty on success, else which receiver's configuration is wrong and why.
  std::string configure(const GpsLinkConfig& config);

  // Reads whatever each line has now (real time: once per tick).
  void poll(std::int64_t now_ns) noexcept;

  // Lockstep: polls until each driver has framed as many lines as the HIL says it wrote
  // (accepted plus rejected), at most max_polls times, yielding between polls. True if every
  // line was read; a shortfall is counted and the rest is read next tick.
  bool poll_lockstep(std::int64_t now_ns, std::uint64_t tractor_lines_written, std::uint64_t trailer_lines_written,
                     int max_polls = 1000) noexcept;

  const AntennaFix& fix(Antenna antenna) const noexcept { return antennas_[index(antenna)].fix; }
  const gps::SerialGpsDriver& driver(Antenna antenna) const noexcept { return antennas_[index(antenna)].driver; }
  std::uint64_t lines_read(Antenna antenna) const noexcept;
  const GpsLockstepCounts& lockstep_counts() const noexcept { return lockstep_; }

 private:
  struct AntennaChannel final : gps::NmeaSentenceSink {
    void on_sentence(const gps::Sentence& sentence, std::chrono::nanoseconds received_at) noexcept override;
    gps::SerialGpsDriver driver;
    AntennaFix fix;
    const gps::LocalEnuFrame* frame = nullptr;
    gps::FixEpochFilter epochs;
  };

  static std::size_t index(Antenna antenna) noexcept { return static_cast<std::size_t>(antenna); }

  gps::LocalEnuFrame frame_{gps::Geodetic{}};
  std::array<AntennaChannel, 2> antennas_{};
  GpsLockstepCounts lockstep_{};
};

}  // namespace hitch::vehicle_io
