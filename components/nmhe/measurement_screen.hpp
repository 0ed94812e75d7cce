#pragma once
// The first gate of every measurement: a non-finite or out-of-range value is dropped and
// counted by reason before it can reach the estimate. (The GPS jump gate, which needs the
// prediction, is in the estimator.)
#include "components/nmhe/nmhe_settings.hpp"
#include "components/nmhe/nmhe_types.hpp"

namespace hitch::nmhe {

// The frame with every rejected channel removed; `counts` gets one entry per rejection.
MeasurementFrame screen_measurements(const MeasurementFrame& frame, const NmheSettings& settings,
                                     RejectionCounts& counts) noexcept;

}  // namespace hitch::nmhe
