#pragma once
// A discrete PID with output saturation, an output rate limit and anti-windup by conditional
// integration: on a sample where the output would be clamped (by saturation or by the rate
// limit) on the side the error pushes towards, the integral advances only as far as that clamp
// leaves room, never backwards, so it cannot wind up beyond the clamp. Conditional
// integration rather than back-calculation: it has no extra gain to tune and, with the rate
// limit, it cannot wind up through a clamp the back-calculation term does not see.
//
//   e_k = r_k - y_k
//   I_k = I_{k-1} + ki dt e_k                       (unless frozen, see above)
//   D_k = a D_{k-1} - kd (1 - a) (y_k - y_{k-1}) / dt,  a = tf / (tf + dt)   (on the measurement,
//         so a setpoint step gives no derivative kick; first step: no derivative)
//   u_k = clamp(clamp(kp e_k + I_k + D_k, min, max), u_{k-1} -+ rate dt)
//
// Sample time is a parameter; the step is deterministic, allocation-free and noexcept.
#include <limits>
#include <memory>
#include <string>

#include "components/lowlevel/loop_status.hpp"

namespace hitch::lowlevel {

struct PidConfig {
  double kp = 0.0;
  double ki_per_s = 0.0;
  double kd_s = 0.0;
  double derivative_filter_s = 0.0;  // tf, low-pass time constant of the derivative term
  double output_min = -std::numeric_limits<double>::infinity();
  double output_max = std::numeric_limits<double>::infinity();
  double output_rate_per_s = std::numeric_limits<double>::infinity();
  double sample_time_s = 0.01;
};

struct LoopOutput {
  double value = 0.0;
  LoopStatus status = LoopStatus::kOk;
};

// Why `config` cannot run, naming the setting (empty when it can): sample time <= 0, negative
// or non-finite gains, min > max, rate <= 0.
std::string validate(const PidConfig& config);

class Pid {
 public:
  // nullptr and `error` (validate's message) on a configuration that cannot run. The output
  // starts at 0 (clamped into the limits); reset() sets another.
  static std::unique_ptr<Pid> create(const PidConfig& config, std::string& error);

  // `blocked_direction` > 0 forbids integrating a positive error on this sample, < 0 a negative
  // one: a cascade passes its inner loop's saturation here so that the outer loop does not
  // wind up against a clamp it does not see.
  LoopOutput step(double setpoint, double measurement, int blocked_direction = 0) noexcept;

  // Bumpless restart: the integral is set so that a zero error reproduces `output`.
  void reset(double output) noexcept;

  double output() const noexcept { return output_; }
  double integral() const noexcept { return integral_; }
  const PidConfig& config() const noexcept { return config_; }

 private:
  explicit Pid(const PidConfig& config);

  PidConfig config_;
  double integral_ = 0.0;
  double derivative_ = 0.0;
  double last_measurement_ = 0.0;
  bool have_measurement_ = false;
  double output_ = 0.0;
};

}  // namespace hitch::lowlevel
