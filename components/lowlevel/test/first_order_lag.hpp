#pragma once
// A first-order actuator or plant for the loop tests: y' = (gain u - y) / tau, discretised
// exactly for a zero-order-held input.
#include <cmath>

namespace hitch::lowlevel::test {

struct FirstOrderLag {
  double gain;
  double time_constant_s;
  double sample_time_s;
  double y = 0.0;

  double step(double u) {
    y += (1.0 - std::exp(-sample_time_s / time_constant_s)) * (gain * u - y);
    return y;
  }
};

}  // namespace hitch::lowlevel::test
