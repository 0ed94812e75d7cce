#pragma once
// path.csv beside a run's trace: the planned path sampled every 0.1 m (x_m,y_m), so the plots
// can draw it (the trace holds the vehicle, not the path).
#include <string>

#include "contracts/path/path.hpp"

namespace hitch::hil {

// Writes out_dir/path.csv; false with a message when the file cannot be written.
bool write_path_csv(const std::string& out_dir, const reference::Path& path, std::string& error);

}  // namespace hitch::hil
