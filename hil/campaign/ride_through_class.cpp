#include "hil/campaign/ride_through_class.hpp"

#include <limits>
#include <set>

#include "hil/campaign/json_access.hpp"

namespace hitch::hil::campaign {
namespace {

constexpr double kForever = std::numeric_limits<double>::infinity();

bool answer(bool ride, const char* text, std::string* why) {
  if (why != nullptr) *why = text;
  return ride;
}

}  // namespace

bool is_ride_through(const nlohmann::json& f, std::string* why) {
  const std::string kind = string_at(f, {"kind"}, "");
  // Without duration_s a fault lasts to the end of the run.
  const double duration_s = number_at(f, {"duration_s"}).value_or(kForever);
  static const std::set<std::string> kFeedback = {"TractorSteerFb", "TrailerSteerFb", "HitchAngle", "WheelEncoders"};
  if (kind == "gps_dropout") return answer(duration_s <= 3.0, "gps_dropout up to 3 s", why);
  if (kind == "gps_degraded") {
    const std::string fix = string_at(f, {"fix"}, "rtk_float");
    const bool ok = (fix == "rtk_float" || fix == "dgps") && number_at(f, {"sigma_m"}).value_or(0.0) <= 0.3;
    return answer(ok, "gps_degraded rtk_float or dgps with sigma_m up to 0.3", why);
  }
  if (kind == "gps_jump") return answer(true, "gps_jump always", why);
  if (kind == "solver_overrun") {
    const std::string component = string_at(f, {"component"}, "tractor");
    if (component == "estimator") return answer(duration_s <= 3.0, "an estimator overrun up to 3 s", why);
    return answer(true, "a controller overrun of any extra_ms and duration", why);
  }
  if (kind == "can_loss" || kind == "can_corrupt") {
    if (duration_s <= 0.15) return answer(true, "any message for up to 0.15 s", why);
    const bool ok = kFeedback.count(string_at(f, {"message"}, "all")) > 0 && number_at(f, {"rate"}).value_or(1.0) <= 0.5;
    return answer(ok, "feedback messages at rate up to 0.5", why);
  }
  if (kind == "can_bus_off") return answer(duration_s <= 0.15, "can_bus_off up to 0.15 s", why);
  if (kind == "nan") return answer(duration_s <= 1.0, "nan of one signal for up to 1 s", why);
  if (kind == "sensor_noise") {
    const std::string sensor = string_at(f, {"sensor"}, "");
    if (sensor == "hitch_angle" || sensor == "speed") return answer(true, "hitch_angle and speed noise of any sigma", why);
    return answer(number_at(f, {"sigma"}).value_or(kForever) <= 0.05, "steering sensor noise sigma up to 0.05 rad", why);
  }
  if (kind == "sensor_stuck") {
    const std::string sensor = string_at(f, {"sensor"}, "");
    return answer(sensor == "hitch_angle" || sensor == "speed", "a stuck hitch_angle or speed sensor", why);
  }
  if (kind == "actuator_stuck") return answer(false, "actuator_stuck must stop", why);
  if (kind == "component_crash") {
    const std::string component = string_at(f, {"component"}, "");
    const bool ok = component == "tractor" || component == "trailer" || component == "centralized";
    return answer(ok, "a crashed tractor, trailer or centralized controller", why);
  }
  return answer(false, "a fault kind the contract does not list", why);
}

bool all_ride_through(const nlohmann::json& scenario) {
  const nlohmann::json* faults = json_at(scenario, {"faults"});
  if (faults == nullptr || !faults->is_array()) return true;
  for (const auto& f : *faults) {
    if (!is_ride_through(f)) return false;
  }
  return true;
}

}  // namespace hitch::hil::campaign
