#pragma once
// The decoded content of the NMEA 0183 sentences hitch reads from its RTK receivers. Every
// field a sentence may leave empty is a std::optional; nothing here allocates.
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <variant>

#include "contracts/fix_quality.hpp"
#include "contracts/utc_date.hpp"

namespace hitch::gps {

// Why a line was refused; kOk means it was decoded. Order is stable: counters index by it.
enum class NmeaStatus : std::uint8_t {
  kOk,
  kBadChecksum,       // '*' present but not two hex digits matching the XOR of the body
  kMissingChecksum,   // no '*' at all
  kUnknownSentence,   // a talker or sentence formatter hitch does not decode (GSV, TXT, $P...)
  kMalformedField,    // a field that does not parse, is out of range, or too many fields
  kTooLong,           // longer than kMaxSentenceChars
  kNonAscii,          // a byte outside printable ASCII
  kTruncated,         // cut short: fewer fields than the sentence defines, or ends inside '*hh'
  kNoStartDelimiter,  // begins with neither '$' nor '!'
  // Not a refusal: a well-formed '!' sentence (AIS !AIVDM, !AIVDO, ...), checksum verified,
  // which carries no GNSS data. Counted as valid but unused, never as rejected.
  kEncapsulated,
};
inline constexpr std::size_t kNmeaStatusCount = 10;
static_assert(static_cast<std::size_t>(NmeaStatus::kEncapsulated) + 1 == kNmeaStatusCount);
// True for the statuses that refuse a line (everything but kOk and kEncapsulated).
constexpr bool is_rejection(NmeaStatus status) noexcept {
  return status != NmeaStatus::kOk && status != NmeaStatus::kEncapsulated;
}

// What a sentence was accepted in spite of: each is a departure from NMEA 0183 whose meaning
// is unambiguous, so the sentence is decoded (as gpsd decodes it) and the departure reported.
// Order is stable: counters index by it.
enum class NmeaWarning : std::uint8_t {
  kDoubledStartDelimiter,  // "$$GNRMC,...": one '$' dropped, checksum over the rest
  kNonGnssTalker,          // a talker id that is no GNSS constellation (IN: an integrated INS, ...)
  kBadDate,                // a date field that does not parse: date reported missing, rest kept
  kMissingFixQuality,      // GGA quality empty: position kept, quality reported as invalid
  kMissingTrailingFields,  // optional fields at the end left out (older NMEA versions, SiRF)
  kMissingUnit,            // a value whose unit letter is empty (the unit is the only one defined)
};
inline constexpr std::size_t kNmeaWarningCount = 6;
static_assert(static_cast<std::size_t>(NmeaWarning::kMissingUnit) + 1 == kNmeaWarningCount);

std::string_view describe(NmeaWarning warning) noexcept;  // "doubled start delimiter", ...

// A set of NmeaWarning, one bit each.
struct NmeaWarnings {
  std::uint8_t bits = 0;
  void add(NmeaWarning warning) noexcept { bits = static_cast<std::uint8_t>(bits | (1U << static_cast<unsigned>(warning))); }
  bool has(NmeaWarning warning) const noexcept { return ((bits >> static_cast<unsigned>(warning)) & 1U) != 0; }
  bool empty() const noexcept { return bits == 0; }
  friend bool operator==(const NmeaWarnings&, const NmeaWarnings&) = default;
};
static_assert(kNmeaWarningCount <= 8);

// NMEA 0183 caps a sentence at 82 characters, but receivers' high-precision modes (Trimble's
// 8-decimal GGA, u-blox HPNMEA) exceed it; 128 bounds the framer's buffer and still refuses
// runaway lines.
inline constexpr std::size_t kMaxSentenceChars = 128;

std::string_view describe(NmeaStatus status) noexcept;  // "bad checksum", ...

// The constellation a talker id names. Any two upper-case letters are accepted as a talker
// (NMEA 0183 defines dozens: IN integrated navigation, EC ECDIS, ...); those that are no GNSS
// are kOther, and Sentence::talker_id keeps the letters the receiver sent.
enum class Talker : std::uint8_t {
  kGps,           // GP
  kGlonass,       // GL
  kGalileo,       // GA
  kBeidou,        // GB
  kBeidouLegacy,  // BD
  kQzss,          // GQ (NMEA 4.11), QZ (older receivers)
  kMultiGnss,     // GN
  kNavic,         // GI
  kOther,         // any other two letters
};
std::string_view talker_code(Talker talker) noexcept;  // "GP", ...; "??" for kOther

enum class SentenceType : std::uint8_t { kGga, kRmc, kVtg, kGst, kGsa, kHdt, kGns, kGll, kZda, kGsv };
std::string_view sentence_code(SentenceType type) noexcept;  // "GGA", ...

// GGA field 6 (contracts/fix_quality.hpp).
using contracts::FixQuality;

// RMC field 12 / VTG field 9 (NMEA 2.3 and later), kept as the letter the receiver sent.
enum class ModeIndicator : char {
  kAutonomous = 'A',
  kDifferential = 'D',
  kEstimated = 'E',
  kRtkFloat = 'F',
  kManual = 'M',
  kNotValid = 'N',
  kPrecise = 'P',
  kRtkFixed = 'R',
  kSimulator = 'S',
};

struct UtcTime {
  std::uint8_t hour = 0;
  std::uint8_t minute = 0;
  std::uint8_t second = 0;  // up to 60 for a leap second
  std::uint32_t nanosecond = 0;
  friend bool operator==(const UtcTime&, const UtcTime&) = default;
};

using contracts::UtcDate;  // contracts/utc_date.hpp

struct GgaData {
  std::optional<UtcTime> time;
  std::optional<double> lat_deg;  // north positive; present together with lon_deg
  std::optional<double> lon_deg;  // east positive
  FixQuality fix_quality = FixQuality::kInvalid;
  std::optional<std::uint8_t> satellites_used;
  std::optional<double> hdop;
  std::optional<double> alt_msl_m;           // antenna altitude above mean sea level
  std::optional<double> geoid_separation_m;  // ellipsoid height = alt_msl_m + this
  std::optional<double> dgps_age_s;
  std::optional<std::uint16_t> dgps_station_id;
};

struct RmcData {
  std::optional<UtcTime> time;
  bool valid = false;  // status 'A' (true) or 'V'
  std::optional<double> lat_deg;
  std::optional<double> lon_deg;
  std::optional<double> speed_mps;  // from knots
  std::optional<double> track_deg;  // true course over ground
  std::optional<UtcDate> date;
  std::optional<double> magnetic_variation_deg;  // east positive
  std::optional<ModeIndicator> mode;
  std::optional<char> navigational_status;  // NMEA 4.1: S safe, C caution, U unsafe, V invalid
};

struct VtgData {
  std::optional<double> track_deg;           // true
  std::optional<double> magnetic_track_deg;  // magnetic
  std::optional<double> speed_mps;           // from the knots field, else the km/h field
  std::optional<ModeIndicator> mode;
};

struct GstData {
  std::optional<UtcTime> time;
  std::optional<double> rms_m;  // RMS of the pseudorange residuals
  std::optional<double> semi_major_sigma_m;
  std::optional<double> semi_minor_sigma_m;
  std::optional<double> semi_major_orientation_deg;  // from true north
  std::optional<double> lat_sigma_m;
  std::optional<double> lon_sigma_m;
  std::optional<double> alt_sigma_m;
};

inline constexpr std::size_t kGsaSatelliteSlots = 12;

struct GsaData {
  char selection_mode = 'A';  // 'A' automatic, 'M' manual 2D/3D
  std::uint8_t fix_type = 1;  // 1 none, 2 2D, 3 3D
  std::array<std::uint16_t, kGsaSatelliteSlots> satellite_ids{};  // the first satellite_count used
  std::uint8_t satellite_count = 0;
  std::optional<double> pdop;
  std::optional<double> hdop;
  std::optional<double> vdop;
  std::optional<std::uint8_t> system_id;  // NMEA 4.11: 1 GPS, 2 GLONASS, 3 Galileo, 4 BeiDou, 5 QZSS
};

struct HdtData {
  std::optional<double> heading_deg;  // true heading (dual-antenna receivers)
};

// GNS (NMEA 4.x): the multi-constellation fix some receivers send instead of GGA.
inline constexpr std::size_t kGnsModeSlots = 6;  // GPS, GLONASS, Galileo, BeiDou, QZSS, NavIC

struct GnsData {
  std::optional<UtcTime> time;
  std::optional<double> lat_deg;
  std::optional<double> lon_deg;
  std::array<ModeIndicator, kGnsModeSlots> modes{};  // one per constellation, the first mode_count
  std::uint8_t mode_count = 0;
  std::optional<std::uint8_t> satellites_used;
  std::optional<double> hdop;
  std::optional<double> alt_msl_m;
  std::optional<double> geoid_separation_m;
  std::optional<double> dgps_age_s;
  std::optional<std::uint16_t> dgps_station_id;
  std::optional<char> navigational_status;  // NMEA 4.1: S safe, C caution, U unsafe, V invalid
};

struct GllData {
  std::optional<double> lat_deg;
  std::optional<double> lon_deg;
  std::optional<UtcTime> time;
  bool valid = false;  // status 'A' (true); 'V' or empty
  std::optional<ModeIndicator> mode;
};

struct ZdaData {
  std::optional<UtcTime> time;
  std::optional<UtcDate> date;  // from the 4-digit year field
  std::optional<std::int8_t> local_zone_hours;  // -13 ... 13
  std::optional<std::uint8_t> local_zone_minutes;
};

inline constexpr std::size_t kGsvSatelliteSlots = 4;

struct SatelliteInView {
  std::uint16_t id = 0;  // PRN or NMEA satellite id
  std::optional<std::int8_t> elevation_deg;
  std::optional<std::uint16_t> azimuth_deg;
  std::optional<std::uint8_t> snr_dbhz;  // empty when not tracked
};

struct GsvData {
  std::uint8_t message_count = 1;
  std::uint8_t message_number = 1;
  std::uint8_t satellites_in_view = 0;  // in the whole set of messages
  std::array<SatelliteInView, kGsvSatelliteSlots> satellites{};  // the first satellite_count
  std::uint8_t satellite_count = 0;
  std::optional<std::uint8_t> signal_id;  // NMEA 4.10: a hex digit, the signal tracked
};

using SentenceData =
    std::variant<GgaData, RmcData, VtgData, GstData, GsaData, HdtData, GnsData, GllData, ZdaData, GsvData>;

struct Sentence {
  Talker talker = Talker::kGps;
  std::array<char, 2> talker_id{'G', 'P'};  // the letters sent, for kOther as for the rest
  SentenceType type = SentenceType::kGga;
  NmeaWarnings warnings;
  SentenceData data;
  std::string_view talker_letters() const noexcept { return {talker_id.data(), talker_id.size()}; }
};

// The position gpsd would report from this sentence alone, or nullopt: a GGA with a quality
// other than 0, a valid RMC or GLL (mode not N), a GNS whose first mode is not N and whose
// navigational status is not unsafe or invalid.
struct LatLon {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};
std::optional<LatLon> reported_position(const Sentence& sentence) noexcept;

}  // namespace hitch::gps
