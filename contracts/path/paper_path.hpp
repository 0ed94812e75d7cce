#pragma once
// The preset `paper` of the HIL interface (docs/hil-interface.md): a field-row pattern from
// (0, 0) heading east: 30 m line, 180-deg left arc of radius 10 m, 30 m line west, 180-deg right
// arc of radius 10 m, 30 m line east; 90 m + 20 pi m, about 152.8 m.
#include <array>

#include "contracts/path/path.hpp"

namespace hitch::reference {

inline constexpr std::array<SegmentSpec, 5> kPaperSegments{
    SegmentSpec::line(30.0), SegmentSpec::arc(10.0, 180.0), SegmentSpec::line(30.0),
    SegmentSpec::arc(10.0, -180.0), SegmentSpec::line(30.0)};

Path paper_path();

}  // namespace hitch::reference
