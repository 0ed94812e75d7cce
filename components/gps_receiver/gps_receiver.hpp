#pragma once
// One RTK receiver on its serial line, as a runtime component: the NMEA driver
// (components/gps) polled every tick, the newest valid GGA or GNS position converted into the local
// east-north frame of the datum, published on `fix` every tick (its `fixes` count says when a
// new one came). One instance per antenna; parameter `antenna: tractor | trailer` picks the
// line. No allocation after configure.
#include <array>
#include <chrono>
#include <cstdint>

#include "components/gps/enu.hpp"
#include "components/gps/serial_gps_driver.hpp"
#include "components/vehicle_ports/vehicle_ports.hpp"
#include "framework/runtime/component.hpp"

namespace hitch::gps_receiver {

// In lockstep the emulator says how many lines it has written to a line so far; the receiver
// reads until it has framed as many, so a run never depends on when the kernel delivers them.
class LineCounter {
 public:
  virtual ~LineCounter() = default;
  virtual std::uint64_t lines_written() const noexcept = 0;
};

// The lines and the datum, from the deployment's io section (vehicle_io::VehicleIoSettings).
struct GpsReceiverDevices {
  std::array<gps::SerialGpsConfig, 2> serial{};               // tractor, trailer
  gps::Geodetic datum{50.8640, 4.6790, 60.0};
  std::array<const LineCounter*, 2> lockstep_lines{nullptr, nullptr};  // null: real time
};

class GpsReceiver final : public rt::Component {
 public:
  explicit GpsReceiver(const GpsReceiverDevices& devices) : devices_(devices) {}
  rt::OutputPort<vehicle_ports::GpsFixSample> fix{*this, "fix"};

  const gps::SerialGpsDriver& driver() const noexcept { return driver_; }
  // Lockstep: ticks that ended their bounded wait with lines written and not read on a line
  // that is up (a run whose timing then depends on the kernel's delivery).
  std::uint64_t lockstep_shortfalls() const noexcept { return lockstep_shortfalls_; }

 protected:
  rt::ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t seed) override;
  rt::ReturnCode step(const rt::StepContext& context) noexcept override;

 private:
  struct Sink final : gps::NmeaSentenceSink {
    void on_sentence(const gps::Sentence& sentence, std::chrono::nanoseconds received_at) noexcept override;
    vehicle_ports::GpsFixSample sample;
    const gps::LocalEnuFrame* frame = nullptr;
    gps::FixEpochFilter epochs;
  };
  std::uint64_t lines_read() const noexcept;
  void note_open(std::uint64_t lines_written) noexcept;
  bool lockstep_lines_missing(std::uint64_t lines_written) const noexcept;

  const GpsReceiverDevices& devices_;
  gps::SerialGpsDriver driver_;
  gps::LocalEnuFrame frame_{gps::Geodetic{}};
  Sink sink_;
  const LineCounter* lockstep_lines_ = nullptr;
  // Opening the line flushes what is queued on it (a stale fix is worth nothing): the lines the
  // emulator wrote before the driver's latest open can never be read and are not waited for.
  std::uint64_t connects_seen_ = 0;
  std::uint64_t lines_flushed_ = 0;
  std::uint64_t lockstep_shortfalls_ = 0;
};

}  // namespace hitch::gps_receiver
