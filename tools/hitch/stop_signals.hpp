#pragma once
// SIGINT and SIGTERM for the long-running commands. The first signal asks the command to stop:
// the handler stores the signal's number in a lock-free atomic, all it does (async-signal
// safe), and the command's loops poll stop_requested(). Later signals are recorded nowhere and
// change nothing, so a second Ctrl-C while the command flushes its files and removes its sockets
// cannot cut that short or corrupt what it writes. The command then exits 128 + the number of
// the first signal (130 for SIGINT, 143 for SIGTERM), as shells expect.
#include <signal.h>

#include <atomic>

namespace hitch::cli {

namespace detail {
inline std::atomic<int> g_stop_signal{0};
inline std::atomic<bool> g_stop_requested{false};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free);

extern "C" inline void on_stop_signal(int signal_number) {
  int none = 0;
  if (detail::g_stop_signal.compare_exchange_strong(none, signal_number)) detail::g_stop_requested.store(true);
}
}  // namespace detail

// Installs the handler for SIGINT and SIGTERM (no SA_RESTART: a blocking call returns EINTR and
// its loop sees the request at once).
inline void install_stop_signals() noexcept {
  struct sigaction action {};
  action.sa_handler = detail::on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// The flag the command's loops poll (and pass to the components that take a stop flag).
inline std::atomic<bool>& stop_requested() noexcept { return detail::g_stop_requested; }

// The first signal received, 0 when none.
inline int stop_signal() noexcept { return detail::g_stop_signal.load(); }

// 128 + the first signal after one arrived, else the command's own exit code.
inline int exit_code_after_signals(int normal_exit_code) noexcept {
  const int signal_number = stop_signal();
  return signal_number != 0 ? 128 + signal_number : normal_exit_code;
}

}  // namespace hitch::cli
