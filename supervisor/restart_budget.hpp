#pragma once
// How often a crashed component may be restarted (the Erlang/OTP supervisor's intensity and
// period): at most `max_restarts` restarts within any `window_s`; one more is refused, and the
// component stays down, covered by the fallback set or stopped by its watchdog's policy. Plain
// values, no allocation.
#include <array>
#include <cstddef>
#include <limits>

namespace hitch::supervisor {

inline constexpr int kMaxRestartsTracked = 8;
inline constexpr int kMaxRestartSlots = 8;  // components a supervisor restarts

struct RestartConfig {
  int max_restarts = 3;    // within window_s (0: never restart)
  double window_s = 60.0;  // a restart older than this no longer counts
};

class RestartBudget {
 public:
  // Whether a restart at t_s is within the budget; a granted one is counted.
  bool grant(const RestartConfig& config, double t_s) noexcept {
    int recent = 0;
    for (double at : granted_at_s_) recent += t_s - at < config.window_s ? 1 : 0;
    if (recent >= config.max_restarts) return false;
    granted_at_s_[next_] = t_s;
    next_ = (next_ + 1) % granted_at_s_.size();
    ++granted_;
    return true;
  }
  int granted() const noexcept { return granted_; }

 private:
  std::array<double, kMaxRestartsTracked> granted_at_s_{kNever, kNever, kNever, kNever,
                                                        kNever, kNever, kNever, kNever};
  std::size_t next_ = 0;
  int granted_ = 0;
  static constexpr double kNever = -std::numeric_limits<double>::infinity();
};

}  // namespace hitch::supervisor
