#pragma once
// Gaussian noise that is the same on every platform: std::mt19937_64 is fully specified by the
// standard, std::normal_distribution is not, so the normal deviates come from the Marsaglia polar
// method over the engine's raw 64-bit output (53 bits per uniform). Lockstep HIL runs depend on it.
#include <cmath>
#include <cstdint>
#include <random>

namespace hitch::hil {

class NormalSampler {
 public:
  explicit NormalSampler(std::uint64_t seed) noexcept : engine_(seed) {}

  double standard() noexcept {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    double u = 0.0;
    double v = 0.0;
    double s = 0.0;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double scale = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * scale;
    have_spare_ = true;
    return u * scale;
  }

  double normal(double sigma) noexcept { return sigma * standard(); }

  // In [0, 1): the top 53 bits of one engine draw.
  double uniform() noexcept { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

}  // namespace hitch::hil
