#pragma once
// Builds sentences with a correct checksum, so each test names only the fields it is about.
#include <cstdio>
#include <string>
#include <string_view>

#include "components/gps/nmea_parser.hpp"

namespace hitch::gps::test {

inline std::string with_checksum(std::string_view body) {
  char suffix[4];
  std::snprintf(suffix, sizeof suffix, "*%02X", nmea_checksum(body));
  std::string sentence(1, '$');  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "$" + string
  sentence.append(body);
  sentence.append(suffix);
  return sentence;
}

}  // namespace hitch::gps::test
