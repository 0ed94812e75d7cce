#include "hil/run/vehicle_under_test.hpp"

#include <utility>

namespace hitch::hil {
namespace {

VehicleFactory& installed() {
  static VehicleFactory factory;
  return factory;
}

}  // namespace

void set_default_vehicle_factory(VehicleFactory factory) { installed() = std::move(factory); }

const VehicleFactory& default_vehicle_factory() { return installed(); }

}  // namespace hitch::hil
