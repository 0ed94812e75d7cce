#pragma once
// Which of a run's files stay after it (docs/campaigns.md, "Disk"): summary.json and
// events.jsonl always; the bulky logs (trace.csv, can.log, the two .nmea files, path.csv, run.mcap;
// about 2.4 MB a full-length run) by policy: all, none, or only for a run that went wrong
// (unsafe, which includes not completed; a run that failed writes no summary and removes nothing).
// Also the names a real-time run leaves in OUT for other processes (can.sock, the gps-* links),
// which are removed when the run ends.
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace hitch::hil {

enum class KeepLogs : unsigned char { kAll, kFailed, kNone };

const char* to_string(KeepLogs policy) noexcept;
std::optional<KeepLogs> keep_logs_from_string(std::string_view name) noexcept;

// The bulky files, relative to the run's folder.
std::span<const char* const> bulky_logs() noexcept;

// Whether a run's bulky logs stay: all keeps them, none removes them, failed keeps them only
// for an unsafe run.
bool keeps_bulky_logs(KeepLogs policy, bool run_unsafe) noexcept;

// Removes the bulky logs from out_dir (a missing one is not an error).
bool remove_bulky_logs(const std::string& out_dir, std::string& error);

// Removes the given names from `dir` when it goes out of scope, on every path out of a run:
// the CAN broker's socket and the serial-line symlinks that only mean something while the HIL
// runs (afterwards the links point at pty slaves that no longer exist).
class RunEndCleanup {
 public:
  explicit RunEndCleanup(std::string dir) : dir_(std::move(dir)) {}
  RunEndCleanup(const RunEndCleanup&) = delete;
  RunEndCleanup& operator=(const RunEndCleanup&) = delete;
  ~RunEndCleanup();
  void add(const char* name);

 private:
  static constexpr int kMaxNames = 4;
  std::string dir_;
  const char* names_[kMaxNames] = {};
  int count_ = 0;
};

}  // namespace hitch::hil
