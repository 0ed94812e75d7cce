#pragma once
// Per-formatter field decoders behind parse_nmea_sentence (internal to the parser).
#include "components/gps/nmea_field_list.hpp"
#include "components/gps/nmea_parser.hpp"
#include "components/gps/nmea_types.hpp"

namespace hitch::gps::detail {

NmeaParseResult decode_gga(const FieldList& f, GgaData& out, NmeaWarnings& warnings) noexcept;
NmeaParseResult decode_rmc(const FieldList& f, RmcData& out, NmeaWarnings& warnings) noexcept;
NmeaParseResult decode_vtg(const FieldList& f, VtgData& out) noexcept;
NmeaParseResult decode_gst(const FieldList& f, GstData& out) noexcept;
NmeaParseResult decode_gsa(const FieldList& f, GsaData& out) noexcept;
NmeaParseResult decode_hdt(const FieldList& f, HdtData& out) noexcept;
NmeaParseResult decode_gns(const FieldList& f, GnsData& out, NmeaWarnings& warnings) noexcept;
NmeaParseResult decode_gll(const FieldList& f, GllData& out, NmeaWarnings& warnings) noexcept;
NmeaParseResult decode_zda(const FieldList& f, ZdaData& out, NmeaWarnings& warnings) noexcept;
NmeaParseResult decode_gsv(const FieldList& f, GsvData& out) noexcept;

}  // namespace hitch::gps::detail
