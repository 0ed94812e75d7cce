#pragma once
// The low-level samples (100 Hz) between two estimator ticks (20 Hz), reduced to the
// measurement frame of one NMHE node: each channel's mean over its accepted samples, or
// missing when none was accepted.
//
// Mean rather than latest: the angle sensors are quantized to 1 degree and the wheel speed is
// noisy, and five samples averaged cut both (quantization dithered by the sensor noise) by
// about sqrt(5); the window is short (50 ms, 5 cm at 1 m/s), so the lag of half a window that
// averaging adds is small against the NMHE's own zero-order hold of each node's signals.
//
// Every sample is screened exactly as the NMHE screens a frame (components/nmhe
// measurement_screen): a non-finite or out-of-range value is rejected and counted here, and
// never reaches the mean. A channel absent from a sample is counted as missing.
#include <array>
#include <cstdint>

#include "components/control_stack/stack_types.hpp"
#include "components/nmhe/nmhe_settings.hpp"

namespace hitch::control_stack {

enum class SensorChannel : std::uint8_t { kTractorSteering = 0, kTrailerSteering, kHitchAngle, kSpeed };
inline constexpr int kSensorChannels = 4;

struct SensorHealth {
  nmhe::RejectionCounts rejected;                       // by reason, over all channels
  std::array<std::uint64_t, kSensorChannels> rejected_by_channel{};
  std::array<std::uint64_t, kSensorChannels> missing_by_channel{};
};

class SensorWindow {
 public:
  explicit SensorWindow(const nmhe::NmheSettings& screen) noexcept : screen_(screen) {}

  // Screens one sample; the accepted channels join the window and become the latest values.
  // Returns the sample with every rejected channel removed.
  SensorChannels add(const SensorChannels& sample) noexcept;
  // The window's means into the frame's low-level channels (the GPS fields are untouched),
  // then an empty window.
  void drain_into(nmhe::MeasurementFrame& frame) noexcept;
  void clear() noexcept;

  const SensorHealth& health() const noexcept { return health_; }

 private:
  struct Sum {
    double value = 0.0;
    int count = 0;
  };

  nmhe::NmheSettings screen_;
  std::array<Sum, kSensorChannels> sums_{};
  SensorHealth health_;
};

}  // namespace hitch::control_stack
