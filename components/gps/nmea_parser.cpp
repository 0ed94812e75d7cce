#include "components/gps/nmea_parser.hpp"

#include "components/gps/nmea_decoders.hpp"
#include "components/gps/nmea_field_list.hpp"

namespace hitch::gps {
namespace {

int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool is_upper_letter(char c) noexcept { return c >= 'A' && c <= 'Z'; }

// Any two upper-case letters, except a leading 'P', which NMEA 0183 reserves for proprietary
// sentences ($PUBX, $PGRME, $PSRF...): their fields follow the manufacturer's layout.
bool find_talker(std::string_view code, Talker& out) noexcept {
  if (!is_upper_letter(code[0]) || !is_upper_letter(code[1]) || code[0] == 'P') return false;
  constexpr Talker kTalkers[] = {Talker::kGps,          Talker::kGlonass, Talker::kGalileo,   Talker::kBeidou,
                                 Talker::kBeidouLegacy, Talker::kQzss,    Talker::kMultiGnss, Talker::kNavic};
  for (const Talker talker : kTalkers) {
    if (talker_code(talker) == code) {
      out = talker;
      return true;
    }
  }
  out = code == "QZ" ? Talker::kQzss : Talker::kOther;
  return true;
}

bool find_type(std::string_view code, SentenceType& out) noexcept {
  constexpr SentenceType kTypes[] = {SentenceType::kGga, SentenceType::kRmc, SentenceType::kVtg, SentenceType::kGst,
                                     SentenceType::kGsa, SentenceType::kHdt, SentenceType::kGns, SentenceType::kGll,
                                     SentenceType::kZda, SentenceType::kGsv};
  for (const SentenceType type : kTypes) {
    if (sentence_code(type) == code) {
      out = type;
      return true;
    }
  }
  return false;
}

// Splits the body (between '$' and '*') at commas. Returns false if it has more than
// kMaxFields; the address (field 0) is filled in either case.
bool split_fields(std::string_view body, detail::FieldList& list) noexcept {
  list.count = 0;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= body.size(); ++i) {
    if (i < body.size() && body[i] != ',') continue;
    if (list.count == detail::kMaxFields) return false;
    list.fields[list.count++] = body.substr(start, i - start);
    start = i + 1;
  }
  return true;
}

}  // namespace

std::uint8_t nmea_checksum(std::string_view body) noexcept {
  std::uint8_t checksum = 0;
  for (const char c : body) checksum = static_cast<std::uint8_t>(checksum ^ static_cast<std::uint8_t>(c));
  return checksum;
}

NmeaParseResult parse_nmea_sentence(std::string_view line, Sentence& out) noexcept {
  // One line terminator ("\r\n", "\n" or "\r") is stripped; any further control byte stays
  // in the line and is refused below, so a garbled tail never passes as a good sentence.
  if (!line.empty() && line.back() == '\n') line.remove_suffix(1);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line.size() > kMaxSentenceChars) return {NmeaStatus::kTooLong};

  // Simple loops the compiler vectorises: printable ASCII, then the checksum of the body.
  bool non_ascii = false;
  for (const char c : line) non_ascii |= static_cast<unsigned char>(static_cast<unsigned char>(c) - 0x20U) > 0x5EU;
  if (non_ascii) return {NmeaStatus::kNonAscii};
  if (line.empty() || (line.front() != '$' && line.front() != '!')) return {NmeaStatus::kNoStartDelimiter};
  const bool encapsulated = line.front() == '!';
  out.warnings = {};
  // Some receivers double the start delimiter; the checksum covers what follows the second.
  if (line.size() > 1 && line[1] == line.front()) {
    line.remove_prefix(1);
    out.warnings.add(NmeaWarning::kDoubledStartDelimiter);
  }
  const std::size_t star = line.find('*');
  if (star == std::string_view::npos) return {NmeaStatus::kMissingChecksum};
  const std::string_view body = line.substr(1, star - 1);

  const std::string_view checksum_text = line.substr(star + 1);
  if (checksum_text.size() < 2) return {NmeaStatus::kTruncated};
  const int high = hex_value(checksum_text[0]);
  const int low = hex_value(checksum_text[1]);
  if (checksum_text.size() != 2 || high < 0 || low < 0) return {NmeaStatus::kBadChecksum};
  if (static_cast<std::uint8_t>(high * 16 + low) != nmea_checksum(body)) return {NmeaStatus::kBadChecksum};
  if (encapsulated) return {NmeaStatus::kEncapsulated};

  detail::FieldList fields;
  const bool fields_fit = split_fields(body, fields);
  // The address decides "unknown" first: a proprietary sentence may have more fields than
  // any sentence hitch decodes, and is unknown rather than malformed.
  const std::string_view address = fields[0];
  if (address.size() != 5) return {NmeaStatus::kUnknownSentence};
  if (!find_talker(address.substr(0, 2), out.talker)) return {NmeaStatus::kUnknownSentence};
  if (!find_type(address.substr(2), out.type)) return {NmeaStatus::kUnknownSentence};
  if (!fields_fit) return {NmeaStatus::kMalformedField, static_cast<std::uint8_t>(detail::kMaxFields)};
  out.talker_id = {address[0], address[1]};
  if (out.talker == Talker::kOther) out.warnings.add(NmeaWarning::kNonGnssTalker);

  switch (out.type) {
    case SentenceType::kGga:
      return detail::decode_gga(fields, out.data.emplace<GgaData>(), out.warnings);
    case SentenceType::kRmc:
      return detail::decode_rmc(fields, out.data.emplace<RmcData>(), out.warnings);
    case SentenceType::kVtg:
      return detail::decode_vtg(fields, out.data.emplace<VtgData>());
    case SentenceType::kGst:
      return detail::decode_gst(fields, out.data.emplace<GstData>());
    case SentenceType::kGsa:
      return detail::decode_gsa(fields, out.data.emplace<GsaData>());
    case SentenceType::kHdt:
      return detail::decode_hdt(fields, out.data.emplace<HdtData>());
    case SentenceType::kGns:
      return detail::decode_gns(fields, out.data.emplace<GnsData>(), out.warnings);
    case SentenceType::kGll:
      return detail::decode_gll(fields, out.data.emplace<GllData>(), out.warnings);
    case SentenceType::kZda:
      return detail::decode_zda(fields, out.data.emplace<ZdaData>(), out.warnings);
    case SentenceType::kGsv:
      return detail::decode_gsv(fields, out.data.emplace<GsvData>());
  }
  return {NmeaStatus::kUnknownSentence};
}

std::string_view describe(NmeaStatus status) noexcept {
  switch (status) {
    case NmeaStatus::kOk: return "ok";
    case NmeaStatus::kBadChecksum: return "bad checksum";
    case NmeaStatus::kMissingChecksum: return "missing checksum";
    case NmeaStatus::kUnknownSentence: return "unknown sentence";
    case NmeaStatus::kMalformedField: return "malformed field";
    case NmeaStatus::kTooLong: return "too long";
    case NmeaStatus::kNonAscii: return "non-ASCII";
    case NmeaStatus::kTruncated: return "truncated";
    case NmeaStatus::kNoStartDelimiter: return "no start delimiter";
    case NmeaStatus::kEncapsulated: return "encapsulated, not decoded";
  }
  return "unknown status";
}

std::string_view describe(NmeaWarning warning) noexcept {
  switch (warning) {
    case NmeaWarning::kDoubledStartDelimiter: return "doubled start delimiter";
    case NmeaWarning::kNonGnssTalker: return "non-GNSS talker";
    case NmeaWarning::kBadDate: return "bad date";
    case NmeaWarning::kMissingFixQuality: return "missing fix quality";
    case NmeaWarning::kMissingTrailingFields: return "missing trailing fields";
    case NmeaWarning::kMissingUnit: return "missing unit";
  }
  return "unknown warning";
}

std::string_view talker_code(Talker talker) noexcept {
  switch (talker) {
    case Talker::kGps: return "GP";
    case Talker::kGlonass: return "GL";
    case Talker::kGalileo: return "GA";
    case Talker::kBeidou: return "GB";
    case Talker::kBeidouLegacy: return "BD";
    case Talker::kQzss: return "GQ";
    case Talker::kMultiGnss: return "GN";
    case Talker::kNavic: return "GI";
    case Talker::kOther: return "??";
  }
  return "??";
}

std::string_view sentence_code(SentenceType type) noexcept {
  switch (type) {
    case SentenceType::kGga: return "GGA";
    case SentenceType::kRmc: return "RMC";
    case SentenceType::kVtg: return "VTG";
    case SentenceType::kGst: return "GST";
    case SentenceType::kGsa: return "GSA";
    case SentenceType::kHdt: return "HDT";
    case SentenceType::kGns: return "GNS";
    case SentenceType::kGll: return "GLL";
    case SentenceType::kZda: return "ZDA";
    case SentenceType::kGsv: return "GSV";
  }
  return "???";
}

}  // namespace hitch::gps

namespace hitch::gps {

std::optional<LatLon> reported_position(const Sentence& sentence) noexcept {
  const auto both = [](const std::optional<double>& lat, const std::optional<double>& lon) -> std::optional<LatLon> {
    if (!lat || !lon) return std::nullopt;
    return LatLon{*lat, *lon};
  };
  if (const auto* gga = std::get_if<GgaData>(&sentence.data)) {
    // An empty quality is not "no fix": gpsd reports the position, and so does this.
    const bool fix = gga->fix_quality != FixQuality::kInvalid || sentence.warnings.has(NmeaWarning::kMissingFixQuality);
    return fix ? both(gga->lat_deg, gga->lon_deg) : std::nullopt;
  }
  if (const auto* rmc = std::get_if<RmcData>(&sentence.data)) {
    return rmc->valid && rmc->mode != ModeIndicator::kNotValid ? both(rmc->lat_deg, rmc->lon_deg) : std::nullopt;
  }
  if (const auto* gll = std::get_if<GllData>(&sentence.data)) {
    return gll->valid && gll->mode != ModeIndicator::kNotValid ? both(gll->lat_deg, gll->lon_deg) : std::nullopt;
  }
  if (const auto* gns = std::get_if<GnsData>(&sentence.data)) {
    const bool fix = gns->mode_count > 0 && gns->modes[0] != ModeIndicator::kNotValid &&
                     gns->navigational_status != 'U' && gns->navigational_status != 'V';
    return fix ? both(gns->lat_deg, gns->lon_deg) : std::nullopt;
  }
  return std::nullopt;
}

}  // namespace hitch::gps
