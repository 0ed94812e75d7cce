// Field layouts from NMEA 0183 v4.11; minimum field counts are those of v2.1 receivers, the
// maximum that of v4.11 (RMC, VTG and GSA grew trailing fields over the versions). Where
// receivers are known to leave optional trailing fields out (GGA's DGPS age and station, GLL's
// time and status on old Garmins, RMC before its date), fewer are accepted, read as empty, and
// reported as a warning; the minimum is always enough fields for the sentence's position.
#include "components/gps/nmea_decoders.hpp"

#include <cmath>

#include "components/gps/nmea_fields.hpp"

namespace hitch::gps::detail {
namespace {

// A whole number within [lo, hi]. The range is checked before the value is compared with its
// integer part, so a field such as 3.8e31 is refused instead of overflowing a conversion.
bool whole_in(double value, double lo, double hi) noexcept {
  return value >= lo && value <= hi && value == std::trunc(value);
}

constexpr double kMetresPerSecondPerKnot = 1852.0 / 3600.0;
constexpr double kMetresPerSecondPerKmh = 1.0 / 3.6;

NmeaParseResult malformed(std::size_t field) noexcept {
  return {NmeaStatus::kMalformedField, static_cast<std::uint8_t>(field)};
}

NmeaParseResult check_field_count(const FieldList& f, std::size_t min_fields, std::size_t max_fields) noexcept {
  if (f.data_fields() < min_fields) return {NmeaStatus::kTruncated, static_cast<std::uint8_t>(f.data_fields() + 1)};
  if (f.data_fields() > max_fields) return malformed(max_fields + 1);
  return {};
}

// min_fields <= count < full_fields: accepted, the missing trailing fields read as empty.
NmeaParseResult check_field_count(const FieldList& f, std::size_t min_fields, std::size_t full_fields,
                                  std::size_t max_fields, NmeaWarnings& warnings) noexcept {
  if (const auto count = check_field_count(f, min_fields, max_fields); !count.ok()) return count;
  if (f.data_fields() < full_fields) warnings.add(NmeaWarning::kMissingTrailingFields);
  return {};
}

// A unit letter after a value: required when the value is present, optional when it is empty.
bool unit_matches(std::string_view unit, char expected, bool value_present) noexcept {
  if (unit.empty()) return !value_present;
  return unit.size() == 1 && unit[0] == expected;
}

// As unit_matches, but an empty unit after a value is accepted with a warning: the sentence
// defines one unit only (metres), so the value means the same. Another letter is refused.
bool unit_matches(std::string_view unit, char expected, bool value_present, NmeaWarnings& warnings) noexcept {
  if (unit.empty() && value_present) {
    warnings.add(NmeaWarning::kMissingUnit);
    return true;
  }
  return unit_matches(unit, expected, value_present);
}

bool optional_angle_deg(std::string_view field, double max_deg, std::optional<double>& out) noexcept {
  return fields::optional_unsigned_decimal(field, out) && (!out || *out <= max_deg);
}

bool optional_mode(std::string_view field, std::optional<ModeIndicator>& out) noexcept {
  std::optional<char> letter;
  if (!fields::optional_letter(field, "ADEFMNPRS", letter)) return false;
  out.reset();
  if (letter) out = static_cast<ModeIndicator>(*letter);
  return true;
}

bool position(const FieldList& f, std::size_t lat_field, std::optional<double>& lat_deg,
              std::optional<double>& lon_deg, std::size_t& bad_field) noexcept {
  if (!fields::optional_coordinate(f[lat_field], f[lat_field + 1], true, lat_deg)) {
    bad_field = lat_field;
    return false;
  }
  if (!fields::optional_coordinate(f[lat_field + 2], f[lat_field + 3], false, lon_deg)) {
    bad_field = lat_field + 2;
    return false;
  }
  if (lat_deg.has_value() != lon_deg.has_value()) {
    bad_field = lat_deg ? lat_field + 2 : lat_field;
    return false;
  }
  return true;
}

}  // namespace

NmeaParseResult decode_gga(const FieldList& f, GgaData& out, NmeaWarnings& warnings) noexcept {
  if (const auto count = check_field_count(f, 12, 14, 14, warnings); !count.ok()) return count;
  if (!fields::optional_time(f[1], out.time)) return malformed(1);
  std::size_t bad_field = 0;
  if (!position(f, 2, out.lat_deg, out.lon_deg, bad_field)) return malformed(bad_field);
  std::optional<std::uint32_t> quality;
  if (!fields::optional_unsigned(f[6], 8, quality)) return malformed(6);
  if (!quality) warnings.add(NmeaWarning::kMissingFixQuality);
  out.fix_quality = static_cast<FixQuality>(quality.value_or(0));
  std::optional<std::uint32_t> satellites;
  if (!fields::optional_unsigned(f[7], 99, satellites)) return malformed(7);
  if (satellites) out.satellites_used = static_cast<std::uint8_t>(*satellites);
  if (!fields::optional_unsigned_decimal(f[8], out.hdop)) return malformed(8);
  if (!fields::optional_decimal(f[9], out.alt_msl_m)) return malformed(9);
  if (!unit_matches(f[10], 'M', out.alt_msl_m.has_value(), warnings)) return malformed(10);
  if (!fields::optional_decimal(f[11], out.geoid_separation_m)) return malformed(11);
  if (!unit_matches(f[12], 'M', out.geoid_separation_m.has_value(), warnings)) return malformed(12);
  if (!fields::optional_unsigned_decimal(f[13], out.dgps_age_s)) return malformed(13);
  // RTCM 3 reference station ids are 12 bits.
  std::optional<std::uint32_t> station;
  if (!fields::optional_unsigned(f[14], 4095, station)) return malformed(14);
  if (station) out.dgps_station_id = static_cast<std::uint16_t>(*station);
  return {};
}

NmeaParseResult decode_rmc(const FieldList& f, RmcData& out, NmeaWarnings& warnings) noexcept {
  if (const auto count = check_field_count(f, 9, 11, 13, warnings); !count.ok()) return count;
  if (!fields::optional_time(f[1], out.time)) return malformed(1);
  std::optional<char> status;
  if (!fields::optional_letter(f[2], "AV", status) || !status) return malformed(2);
  out.valid = *status == 'A';
  std::size_t bad_field = 0;
  if (!position(f, 3, out.lat_deg, out.lon_deg, bad_field)) return malformed(bad_field);
  std::optional<double> speed_knots;
  if (!fields::optional_unsigned_decimal(f[7], speed_knots)) return malformed(7);
  if (speed_knots) out.speed_mps = *speed_knots * kMetresPerSecondPerKnot;
  if (!optional_angle_deg(f[8], 360.0, out.track_deg)) return malformed(8);
  // A garbled date says nothing about the position beside it (gpsd keeps the position too).
  if (!fields::optional_date(f[9], out.date)) warnings.add(NmeaWarning::kBadDate);
  std::optional<double> variation_deg;
  if (!optional_angle_deg(f[10], 180.0, variation_deg)) return malformed(10);
  std::optional<char> variation_side;
  if (!fields::optional_letter(f[11], "EW", variation_side) || variation_deg.has_value() != variation_side.has_value()) {
    return malformed(11);
  }
  if (variation_deg) out.magnetic_variation_deg = *variation_side == 'W' ? -*variation_deg : *variation_deg;
  if (!optional_mode(f[12], out.mode)) return malformed(12);
  if (!fields::optional_letter(f[13], "SCUV", out.navigational_status)) return malformed(13);
  return {};
}

NmeaParseResult decode_vtg(const FieldList& f, VtgData& out) noexcept {
  if (const auto count = check_field_count(f, 8, 9); !count.ok()) return count;
  if (!optional_angle_deg(f[1], 360.0, out.track_deg)) return malformed(1);
  if (!unit_matches(f[2], 'T', out.track_deg.has_value())) return malformed(2);
  if (!optional_angle_deg(f[3], 360.0, out.magnetic_track_deg)) return malformed(3);
  if (!unit_matches(f[4], 'M', out.magnetic_track_deg.has_value())) return malformed(4);
  std::optional<double> speed_knots;
  if (!fields::optional_unsigned_decimal(f[5], speed_knots)) return malformed(5);
  if (!unit_matches(f[6], 'N', speed_knots.has_value())) return malformed(6);
  std::optional<double> speed_kmh;
  if (!fields::optional_unsigned_decimal(f[7], speed_kmh)) return malformed(7);
  if (!unit_matches(f[8], 'K', speed_kmh.has_value())) return malformed(8);
  if (speed_knots) {
    out.speed_mps = *speed_knots * kMetresPerSecondPerKnot;
  } else if (speed_kmh) {
    out.speed_mps = *speed_kmh * kMetresPerSecondPerKmh;
  }
  if (!optional_mode(f[9], out.mode)) return malformed(9);
  return {};
}

NmeaParseResult decode_gst(const FieldList& f, GstData& out) noexcept {
  if (const auto count = check_field_count(f, 8, 8); !count.ok()) return count;
  if (!fields::optional_time(f[1], out.time)) return malformed(1);
  if (!fields::optional_unsigned_decimal(f[2], out.rms_m)) return malformed(2);
  if (!fields::optional_unsigned_decimal(f[3], out.semi_major_sigma_m)) return malformed(3);
  if (!fields::optional_unsigned_decimal(f[4], out.semi_minor_sigma_m)) return malformed(4);
  if (!optional_angle_deg(f[5], 360.0, out.semi_major_orientation_deg)) return malformed(5);
  if (!fields::optional_unsigned_decimal(f[6], out.lat_sigma_m)) return malformed(6);
  if (!fields::optional_unsigned_decimal(f[7], out.lon_sigma_m)) return malformed(7);
  if (!fields::optional_unsigned_decimal(f[8], out.alt_sigma_m)) return malformed(8);
  return {};
}

NmeaParseResult decode_gsa(const FieldList& f, GsaData& out) noexcept {
  if (const auto count = check_field_count(f, 17, 18); !count.ok()) return count;
  std::optional<char> selection;
  if (!fields::optional_letter(f[1], "AM", selection) || !selection) return malformed(1);
  out.selection_mode = *selection;
  std::optional<char> fix_type;
  if (!fields::optional_letter(f[2], "123", fix_type) || !fix_type) return malformed(2);
  out.fix_type = static_cast<std::uint8_t>(*fix_type - '0');
  out.satellite_count = 0;
  for (std::size_t slot = 0; slot < kGsaSatelliteSlots; ++slot) {
    std::optional<std::uint32_t> id;
    if (!fields::optional_unsigned(f[3 + slot], 999, id)) return malformed(3 + slot);
    if (id) out.satellite_ids[out.satellite_count++] = static_cast<std::uint16_t>(*id);
  }
  if (!fields::optional_unsigned_decimal(f[15], out.pdop)) return malformed(15);
  if (!fields::optional_unsigned_decimal(f[16], out.hdop)) return malformed(16);
  if (!fields::optional_unsigned_decimal(f[17], out.vdop)) return malformed(17);
  std::optional<std::uint32_t> system;
  if (!fields::optional_unsigned(f[18], 15, system)) return malformed(18);
  if (system) out.system_id = static_cast<std::uint8_t>(*system);
  return {};
}

NmeaParseResult decode_hdt(const FieldList& f, HdtData& out) noexcept {
  if (const auto count = check_field_count(f, 2, 2); !count.ok()) return count;
  if (!fields::optional_unsigned_decimal(f[1], out.heading_deg) || (out.heading_deg && *out.heading_deg >= 360.0)) {
    return malformed(1);
  }
  if (!unit_matches(f[2], 'T', out.heading_deg.has_value())) return malformed(2);
  return {};
}

NmeaParseResult decode_gns(const FieldList& f, GnsData& out, NmeaWarnings& warnings) noexcept {
  // 13 fields in NMEA 4.1 (navigational status), 12 before.
  if (const auto count = check_field_count(f, 12, 12, 13, warnings); !count.ok()) return count;
  if (!fields::optional_time(f[1], out.time)) return malformed(1);
  std::size_t bad_field = 0;
  if (!position(f, 2, out.lat_deg, out.lon_deg, bad_field)) return malformed(bad_field);
  const std::string_view modes = f[6];
  if (modes.size() > kGnsModeSlots) return malformed(6);
  out.mode_count = 0;
  for (const char letter : modes) {
    std::optional<ModeIndicator> mode;
    if (!optional_mode(std::string_view(&letter, 1), mode)) return malformed(6);
    out.modes[out.mode_count++] = *mode;
  }
  std::optional<std::uint32_t> satellites;
  if (!fields::optional_unsigned(f[7], 99, satellites)) return malformed(7);
  if (satellites) out.satellites_used = static_cast<std::uint8_t>(*satellites);
  if (!fields::optional_unsigned_decimal(f[8], out.hdop)) return malformed(8);
  if (!fields::optional_decimal(f[9], out.alt_msl_m)) return malformed(9);
  if (!fields::optional_decimal(f[10], out.geoid_separation_m)) return malformed(10);
  if (!fields::optional_unsigned_decimal(f[11], out.dgps_age_s)) return malformed(11);
  std::optional<std::uint32_t> station;
  if (!fields::optional_unsigned(f[12], 4095, station)) return malformed(12);
  if (station) out.dgps_station_id = static_cast<std::uint16_t>(*station);
  if (!fields::optional_letter(f[13], "SCUV", out.navigational_status)) return malformed(13);
  return {};
}

NmeaParseResult decode_gll(const FieldList& f, GllData& out, NmeaWarnings& warnings) noexcept {
  // 7 fields since NMEA 2.3 (mode), 6 before; some old receivers send the position only.
  if (const auto count = check_field_count(f, 4, 6, 7, warnings); !count.ok()) return count;
  std::size_t bad_field = 0;
  if (!position(f, 1, out.lat_deg, out.lon_deg, bad_field)) return malformed(bad_field);
  if (!fields::optional_time(f[5], out.time)) return malformed(5);
  std::optional<char> status;
  if (!fields::optional_letter(f[6], "AV", status)) return malformed(6);
  out.valid = status == 'A';
  if (!optional_mode(f[7], out.mode)) return malformed(7);
  return {};
}

NmeaParseResult decode_zda(const FieldList& f, ZdaData& out, NmeaWarnings& warnings) noexcept {
  // The local zone fields are often left out (SiRF, MTK).
  if (const auto count = check_field_count(f, 4, 6, 6, warnings); !count.ok()) return count;
  if (!fields::optional_time(f[1], out.time)) return malformed(1);
  out.date.reset();
  if (!f[2].empty() || !f[3].empty() || !f[4].empty()) {
    std::optional<std::uint32_t> day;
    std::optional<std::uint32_t> month;
    std::optional<std::uint32_t> year;
    const bool parsed = fields::optional_unsigned(f[2], 31, day) && fields::optional_unsigned(f[3], 12, month) &&
                        f[4].size() == 4 && fields::optional_unsigned(f[4], 9999, year) && day && month && year;
    if (parsed && fields::is_calendar_date(*year, *month, *day)) {
      out.date = UtcDate{static_cast<std::uint16_t>(*year), static_cast<std::uint8_t>(*month), static_cast<std::uint8_t>(*day)};
    } else {
      warnings.add(NmeaWarning::kBadDate);
    }
  }
  std::optional<double> zone_hours;
  if (!fields::optional_decimal(f[5], zone_hours) || (zone_hours && !whole_in(*zone_hours, -13.0, 13.0))) {
    return malformed(5);
  }
  if (zone_hours) out.local_zone_hours = static_cast<std::int8_t>(*zone_hours);
  std::optional<std::uint32_t> zone_minutes;
  if (!fields::optional_unsigned(f[6], 59, zone_minutes)) return malformed(6);
  if (zone_minutes) out.local_zone_minutes = static_cast<std::uint8_t>(*zone_minutes);
  return {};
}

NmeaParseResult decode_gsv(const FieldList& f, GsvData& out) noexcept {
  // Three header fields, up to four satellites of four fields, and the NMEA 4.10 signal id.
  const std::size_t count = f.data_fields();
  if (count < 3) return {NmeaStatus::kTruncated, static_cast<std::uint8_t>(count + 1)};
  const std::size_t satellite_fields = count - 3;
  const bool has_signal_id = satellite_fields % 4 == 1;
  if (satellite_fields % 4 > 1) return {NmeaStatus::kTruncated, static_cast<std::uint8_t>(count + 1)};
  if (satellite_fields / 4 > kGsvSatelliteSlots) return malformed(3 + 4 * kGsvSatelliteSlots + 1);
  std::optional<std::uint32_t> value;
  if (!fields::optional_unsigned(f[1], 99, value) || !value || *value == 0) return malformed(1);
  out.message_count = static_cast<std::uint8_t>(*value);
  if (!fields::optional_unsigned(f[2], out.message_count, value) || !value || *value == 0) return malformed(2);
  out.message_number = static_cast<std::uint8_t>(*value);
  if (!fields::optional_unsigned(f[3], 255, value) || !value) return malformed(3);
  out.satellites_in_view = static_cast<std::uint8_t>(*value);
  out.satellite_count = 0;
  for (std::size_t group = 0; group < satellite_fields / 4; ++group) {
    const std::size_t first = 4 + 4 * group;
    // An all-empty group pads the last message of a set.
    if (f[first].empty() && f[first + 1].empty() && f[first + 2].empty() && f[first + 3].empty()) continue;
    SatelliteInView& satellite = out.satellites[out.satellite_count];
    if (!fields::optional_unsigned(f[first], 999, value) || !value) return malformed(first);
    satellite.id = static_cast<std::uint16_t>(*value);
    std::optional<double> elevation;
    if (!fields::optional_decimal(f[first + 1], elevation) || (elevation && !whole_in(*elevation, -90.0, 90.0))) {
      return malformed(first + 1);
    }
    satellite.elevation_deg.reset();
    if (elevation) satellite.elevation_deg = static_cast<std::int8_t>(*elevation);
    if (!fields::optional_unsigned(f[first + 2], 360, value)) return malformed(first + 2);
    satellite.azimuth_deg.reset();
    if (value) satellite.azimuth_deg = static_cast<std::uint16_t>(*value);
    if (!fields::optional_unsigned(f[first + 3], 99, value)) return malformed(first + 3);
    satellite.snr_dbhz.reset();
    if (value) satellite.snr_dbhz = static_cast<std::uint8_t>(*value);
    ++out.satellite_count;
  }
  out.signal_id.reset();
  if (has_signal_id) {
    const std::string_view id = f[count];
    const bool hex_digit = id.size() == 1 && ((id[0] >= '0' && id[0] <= '9') || (id[0] >= 'A' && id[0] <= 'F'));
    if (!hex_digit) return malformed(count);
    out.signal_id = static_cast<std::uint8_t>(id[0] <= '9' ? id[0] - '0' : id[0] - 'A' + 10);
  }
  return {};
}

}  // namespace hitch::gps::detail
