#include "components/gps/nmea_log_decoder.hpp"

#include <fmt/core.h>

#include <istream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <type_traits>

#include "components/gps/nmea_parser.hpp"

namespace hitch::gps {
namespace {

using Json = nlohmann::ordered_json;

std::string format_time(const UtcTime& time) {
  // Milliseconds when that is all the receiver sent (the common case), else nanoseconds.
  if (time.nanosecond % 1'000'000 == 0) {
    return fmt::format("{:02}:{:02}:{:02}.{:03}", time.hour, time.minute, time.second, time.nanosecond / 1'000'000);
  }
  return fmt::format("{:02}:{:02}:{:02}.{:09}", time.hour, time.minute, time.second, time.nanosecond);
}

template <typename T>
void put(Json& json, const char* key, const std::optional<T>& value) {
  if (value) json[key] = *value;
}

void put_time(Json& json, const std::optional<UtcTime>& time) {
  if (time) json["time"] = format_time(*time);
}

void put_mode(Json& json, const std::optional<ModeIndicator>& mode) {
  if (mode) json["mode"] = std::string(1, static_cast<char>(*mode));
}

void add_fields(Json& json, const GgaData& gga, bool missing_quality) {
  put_time(json, gga.time);
  put(json, "lat", gga.lat_deg);
  put(json, "lon", gga.lon_deg);
  put(json, "alt_m", gga.alt_msl_m);
  if (!missing_quality) json["fix_quality"] = static_cast<int>(gga.fix_quality);
  if (gga.satellites_used) json["sats"] = static_cast<int>(*gga.satellites_used);
  put(json, "hdop", gga.hdop);
  put(json, "geoid_sep_m", gga.geoid_separation_m);
  put(json, "dgps_age_s", gga.dgps_age_s);
  put(json, "dgps_station", gga.dgps_station_id);
}

void add_fields(Json& json, const RmcData& rmc) {
  put_time(json, rmc.time);
  if (rmc.date) json["date"] = fmt::format("{:04}-{:02}-{:02}", rmc.date->year, rmc.date->month, rmc.date->day);
  json["valid"] = rmc.valid;
  put(json, "lat", rmc.lat_deg);
  put(json, "lon", rmc.lon_deg);
  put(json, "speed_mps", rmc.speed_mps);
  put(json, "track_deg", rmc.track_deg);
  put(json, "magvar_deg", rmc.magnetic_variation_deg);
  put_mode(json, rmc.mode);
  if (rmc.navigational_status) json["nav_status"] = std::string(1, *rmc.navigational_status);
}

void add_fields(Json& json, const VtgData& vtg) {
  put(json, "speed_mps", vtg.speed_mps);
  put(json, "track_deg", vtg.track_deg);
  put(json, "magnetic_track_deg", vtg.magnetic_track_deg);
  put_mode(json, vtg.mode);
}

void add_fields(Json& json, const GstData& gst) {
  put_time(json, gst.time);
  put(json, "rms_m", gst.rms_m);
  put(json, "semi_major_sigma_m", gst.semi_major_sigma_m);
  put(json, "semi_minor_sigma_m", gst.semi_minor_sigma_m);
  put(json, "semi_major_orientation_deg", gst.semi_major_orientation_deg);
  put(json, "lat_sigma_m", gst.lat_sigma_m);
  put(json, "lon_sigma_m", gst.lon_sigma_m);
  put(json, "alt_sigma_m", gst.alt_sigma_m);
}

void add_fields(Json& json, const GsaData& gsa) {
  json["selection_mode"] = std::string(1, gsa.selection_mode);
  json["fix_type"] = gsa.fix_type;
  Json ids = Json::array();
  for (std::size_t i = 0; i < gsa.satellite_count; ++i) ids.push_back(gsa.satellite_ids[i]);
  json["satellites"] = ids;
  put(json, "pdop", gsa.pdop);
  put(json, "hdop", gsa.hdop);
  put(json, "vdop", gsa.vdop);
  put(json, "system_id", gsa.system_id);
}

void add_fields(Json& json, const HdtData& hdt) { put(json, "heading_deg", hdt.heading_deg); }

void add_fields(Json& json, const GnsData& gns) {
  put_time(json, gns.time);
  put(json, "lat", gns.lat_deg);
  put(json, "lon", gns.lon_deg);
  put(json, "alt_m", gns.alt_msl_m);
  std::string modes;
  for (std::size_t i = 0; i < gns.mode_count; ++i) modes += static_cast<char>(gns.modes[i]);
  json["mode"] = modes;
  if (gns.satellites_used) json["sats"] = static_cast<int>(*gns.satellites_used);
  put(json, "hdop", gns.hdop);
  put(json, "geoid_sep_m", gns.geoid_separation_m);
  put(json, "dgps_age_s", gns.dgps_age_s);
  put(json, "dgps_station", gns.dgps_station_id);
  if (gns.navigational_status) json["nav_status"] = std::string(1, *gns.navigational_status);
}

void add_fields(Json& json, const GllData& gll) {
  put_time(json, gll.time);
  json["valid"] = gll.valid;
  put(json, "lat", gll.lat_deg);
  put(json, "lon", gll.lon_deg);
  put_mode(json, gll.mode);
}

void add_fields(Json& json, const ZdaData& zda) {
  put_time(json, zda.time);
  if (zda.date) json["date"] = fmt::format("{:04}-{:02}-{:02}", zda.date->year, zda.date->month, zda.date->day);
  if (zda.local_zone_hours) json["zone_hours"] = static_cast<int>(*zda.local_zone_hours);
  if (zda.local_zone_minutes) json["zone_minutes"] = static_cast<int>(*zda.local_zone_minutes);
}

void add_fields(Json& json, const GsvData& gsv) {
  json["message"] = gsv.message_number;
  json["messages"] = gsv.message_count;
  json["in_view"] = gsv.satellites_in_view;
  Json satellites = Json::array();
  for (std::size_t i = 0; i < gsv.satellite_count; ++i) {
    const SatelliteInView& sat = gsv.satellites[i];
    Json entry;
    entry["id"] = sat.id;
    if (sat.elevation_deg) entry["elevation_deg"] = static_cast<int>(*sat.elevation_deg);
    put(entry, "azimuth_deg", sat.azimuth_deg);
    if (sat.snr_dbhz) entry["snr_dbhz"] = static_cast<int>(*sat.snr_dbhz);
    satellites.push_back(entry);
  }
  json["satellites"] = satellites;
  if (gsv.signal_id) json["signal_id"] = static_cast<int>(*gsv.signal_id);
}

}  // namespace

std::uint64_t NmeaLogSummary::rejected_total() const noexcept {
  std::uint64_t total = 0;
  for (const std::uint64_t count : rejected) total += count;
  return total;
}

std::string sentence_to_json(const Sentence& sentence) {
  Json json;
  json["type"] = std::string(sentence_code(sentence.type));
  json["talker"] = std::string(sentence.talker_letters());
  if (const auto* gga = std::get_if<GgaData>(&sentence.data)) {
    add_fields(json, *gga, sentence.warnings.has(NmeaWarning::kMissingFixQuality));
  } else {
    std::visit([&json](const auto& data) {
      if constexpr (!std::is_same_v<std::decay_t<decltype(data)>, GgaData>) add_fields(json, data);
    }, sentence.data);
  }
  if (!sentence.warnings.empty()) {
    Json warnings = Json::array();
    for (std::size_t i = 0; i < kNmeaWarningCount; ++i) {
      const auto warning = static_cast<NmeaWarning>(i);
      if (sentence.warnings.has(warning)) warnings.push_back(std::string(describe(warning)));
    }
    json["warnings"] = warnings;
  }
  return json.dump();
}

NmeaLogSummary decode_nmea_log(std::istream& in, std::ostream& json_out) {
  NmeaLogSummary summary;
  Sentence sentence;
  std::string line;
  while (std::getline(in, line)) {
    ++summary.lines;
    const std::string_view text(line);
    if (text.empty() || text == "\r" || text.front() == '#') {
      ++summary.comment_or_blank;
      continue;
    }
    const NmeaParseResult result = parse_nmea_sentence(text, sentence);
    if (result.status == NmeaStatus::kEncapsulated) {
      ++summary.encapsulated;
      continue;
    }
    if (!result.ok()) {
      ++summary.rejected[static_cast<std::size_t>(result.status)];
      continue;
    }
    ++summary.accepted;
    for (std::size_t i = 0; i < kNmeaWarningCount; ++i) {
      if (sentence.warnings.has(static_cast<NmeaWarning>(i))) ++summary.warnings[i];
    }
    json_out << sentence_to_json(sentence) << '\n';
  }
  return summary;
}

void print_summary(const NmeaLogSummary& summary, std::ostream& out) {
  out << fmt::format("{} lines: {} accepted, {} rejected, {} comment or blank\n", summary.lines, summary.accepted,
                     summary.rejected_total(), summary.comment_or_blank);
  for (std::size_t i = 1; i < kNmeaStatusCount; ++i) {
    if (!is_rejection(static_cast<NmeaStatus>(i))) continue;
    out << fmt::format("  {}: {}\n", describe(static_cast<NmeaStatus>(i)), summary.rejected[i]);
  }
  out << fmt::format("  valid, not decoded (!): {}\n", summary.encapsulated);
  for (std::size_t i = 0; i < kNmeaWarningCount; ++i) {
    out << fmt::format("  warning {}: {}\n", describe(static_cast<NmeaWarning>(i)), summary.warnings[i]);
  }
}

}  // namespace hitch::gps
