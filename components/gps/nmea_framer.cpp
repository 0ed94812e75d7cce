#include "components/gps/nmea_framer.hpp"

namespace hitch::gps {

bool NmeaFramer::abandon_partial_line() noexcept {
  const bool had_line = in_line_;
  in_line_ = false;
  length_ = 0;
  overlong_ = false;
  return had_line;
}

}  // namespace hitch::gps
