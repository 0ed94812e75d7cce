// The HIL runs of these tests drive the vehicle graph, as `hitch` does.
#include "app/hil_run/hil_vehicle.hpp"

namespace {

const bool kInstalled = (hitch::app::install_hil_vehicle(), true);

}  // namespace
