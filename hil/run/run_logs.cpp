#include "hil/run/run_logs.hpp"

#include <array>
#include <filesystem>

namespace hitch::hil {
namespace {

constexpr std::array<const char*, 6> kBulkyLogs = {"trace.csv", "can.log", "gps_tractor.nmea", "gps_trailer.nmea",
                                                   "path.csv", "run.mcap"};

}  // namespace

const char* to_string(KeepLogs policy) noexcept {
  switch (policy) {
    case KeepLogs::kAll:
      return "all";
    case KeepLogs::kFailed:
      return "failed";
    case KeepLogs::kNone:
      return "none";
  }
  return "all";
}

std::optional<KeepLogs> keep_logs_from_string(std::string_view name) noexcept {
  for (const KeepLogs p : {KeepLogs::kAll, KeepLogs::kFailed, KeepLogs::kNone}) {
    if (name == to_string(p)) return p;
  }
  return std::nullopt;
}

std::span<const char* const> bulky_logs() noexcept { return kBulkyLogs; }

bool keeps_bulky_logs(KeepLogs policy, bool run_unsafe) noexcept {
  switch (policy) {
    case KeepLogs::kAll:
      return true;
    case KeepLogs::kFailed:
      return run_unsafe;
    case KeepLogs::kNone:
      return false;
  }
  return true;
}

bool remove_bulky_logs(const std::string& out_dir, std::string& error) {
  for (const char* name : kBulkyLogs) {
    const auto file = std::filesystem::path(out_dir) / name;
    std::error_code ec;
    std::filesystem::remove(file, ec);
    if (ec) {
      error = "cannot remove " + file.string() + ": " + ec.message();
      return false;
    }
  }
  return true;
}

void RunEndCleanup::add(const char* name) {
  if (count_ < kMaxNames) names_[count_++] = name;
}

RunEndCleanup::~RunEndCleanup() {
  for (int i = 0; i < count_; ++i) {
    std::error_code ec;  // best effort: a name already gone is fine
    std::filesystem::remove(std::filesystem::path(dir_) / names_[i], ec);
  }
}

}  // namespace hitch::hil
