#pragma once
// The quality of a GNSS fix: the code a receiver writes in GGA field 6, and the order of
// goodness the supervisor and the HIL's degraded receiver use (the GGA codes are not in that
// order: RTK float is 5, RTK fixed 4).
#include <cstdint>
#include <optional>
#include <string_view>

namespace hitch::contracts {

// GGA field 6.
enum class FixQuality : std::uint8_t {
  kInvalid = 0,
  kGps = 1,
  kDgps = 2,
  kPps = 3,
  kRtkFixed = 4,
  kRtkFloat = 5,
  kEstimated = 6,
  kManual = 7,
  kSimulation = 8,
};

// GGA qualities in order of goodness.
enum class FixRank : std::uint8_t { kNone = 0, kSingle, kDgps, kRtkFloat, kRtkFixed };
inline constexpr FixRank kFixRanks[] = {FixRank::kNone, FixRank::kSingle, FixRank::kDgps, FixRank::kRtkFloat,
                                        FixRank::kRtkFixed};

constexpr FixRank rank_of(FixQuality quality) noexcept {
  switch (quality) {
    case FixQuality::kRtkFixed: return FixRank::kRtkFixed;
    case FixQuality::kRtkFloat: return FixRank::kRtkFloat;
    case FixQuality::kDgps: return FixRank::kDgps;
    case FixQuality::kGps:
    case FixQuality::kPps: return FixRank::kSingle;
    // Estimated (dead reckoning), manual and simulation fixes are not measurements.
    case FixQuality::kInvalid:
    case FixQuality::kEstimated:
    case FixQuality::kManual:
    case FixQuality::kSimulation: return FixRank::kNone;
  }
  return FixRank::kNone;
}

// The GGA code a receiver writes for a fix of this rank (single: autonomous GPS).
constexpr FixQuality gga_quality_of(FixRank rank) noexcept {
  switch (rank) {
    case FixRank::kNone: return FixQuality::kInvalid;
    case FixRank::kSingle: return FixQuality::kGps;
    case FixRank::kDgps: return FixQuality::kDgps;
    case FixRank::kRtkFloat: return FixQuality::kRtkFloat;
    case FixRank::kRtkFixed: return FixQuality::kRtkFixed;
  }
  return FixQuality::kInvalid;
}

constexpr const char* to_string(FixRank rank) noexcept {
  switch (rank) {
    case FixRank::kNone: return "none";
    case FixRank::kSingle: return "single";
    case FixRank::kDgps: return "dgps";
    case FixRank::kRtkFloat: return "rtk_float";
    case FixRank::kRtkFixed: return "rtk_fixed";
  }
  return "unknown";
}

// The rank of a name as to_string writes it; empty for any other name.
constexpr std::optional<FixRank> parse_fix_rank(std::string_view name) noexcept {
  for (const FixRank rank : kFixRanks) {
    if (name == to_string(rank)) return rank;
  }
  return std::nullopt;
}

}  // namespace hitch::contracts
