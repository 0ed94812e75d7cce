#include "components/control_stack/sensor_window.hpp"

#include "components/nmhe/measurement_screen.hpp"

namespace hitch::control_stack {
namespace {

std::optional<double> mean(int count, double sum) noexcept {
  if (count == 0) return std::nullopt;
  return sum / count;
}

}  // namespace

SensorChannels SensorWindow::add(const SensorChannels& sample) noexcept {
  nmhe::MeasurementFrame frame;
  frame.tractor_steering_rad = sample.delta_t_rad;
  frame.trailer_steering_rad = sample.delta_i_rad;
  frame.hitch_angle_rad = sample.hitch_angle_rad;
  frame.speed_mps = sample.speed_mps;
  nmhe::RejectionCounts counts;
  const nmhe::MeasurementFrame screened = nmhe::screen_measurements(frame, screen_, counts);
  health_.rejected.non_finite += counts.non_finite;
  health_.rejected.out_of_range += counts.out_of_range;

  const std::array<const std::optional<double>*, kSensorChannels> given{
      &frame.tractor_steering_rad, &frame.trailer_steering_rad, &frame.hitch_angle_rad, &frame.speed_mps};
  const std::array<const std::optional<double>*, kSensorChannels> kept{
      &screened.tractor_steering_rad, &screened.trailer_steering_rad, &screened.hitch_angle_rad, &screened.speed_mps};
  for (std::size_t c = 0; c < kSensorChannels; ++c) {
    if (!given[c]->has_value()) {
      ++health_.missing_by_channel[c];
    } else if (!kept[c]->has_value()) {
      ++health_.rejected_by_channel[c];
    } else {
      sums_[c].value += **kept[c];
      ++sums_[c].count;
    }
  }
  SensorChannels out = sample;
  out.delta_t_rad = screened.tractor_steering_rad;
  out.delta_i_rad = screened.trailer_steering_rad;
  out.hitch_angle_rad = screened.hitch_angle_rad;
  out.speed_mps = screened.speed_mps;
  return out;
}

void SensorWindow::drain_into(nmhe::MeasurementFrame& frame) noexcept {
  const auto at = [&](SensorChannel c) { return sums_[static_cast<std::size_t>(c)]; };
  frame.tractor_steering_rad = mean(at(SensorChannel::kTractorSteering).count, at(SensorChannel::kTractorSteering).value);
  frame.trailer_steering_rad = mean(at(SensorChannel::kTrailerSteering).count, at(SensorChannel::kTrailerSteering).value);
  frame.hitch_angle_rad = mean(at(SensorChannel::kHitchAngle).count, at(SensorChannel::kHitchAngle).value);
  frame.speed_mps = mean(at(SensorChannel::kSpeed).count, at(SensorChannel::kSpeed).value);
  clear();
}

void SensorWindow::clear() noexcept { sums_.fill(Sum{}); }

}  // namespace hitch::control_stack
