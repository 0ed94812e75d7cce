#pragma once
// One fault a HIL scenario injects (docs/hil-interface.md, `faults:`). Every kind of the spec,
// with the fields that kind uses; the loader (fault_reader.hpp) refuses a field another kind
// owns, so a FaultSpec never carries a value that is silently ignored. A fault without
// duration_s lasts to the end of the run.
//
// Units: at_s, duration_s [s]; sigma_m, offset_m [m]; extra_ms [ms]; rate a probability per
// message in [0, 1]; sigma in the sensor's own unit (rad for the angles, m/s for speed).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "contracts/fix_quality.hpp"

namespace hitch::hil {

enum class FaultKind : std::uint8_t {
  kGpsDropout,
  kGpsDegraded,
  kGpsJump,
  kSolverOverrun,
  kCanLoss,
  kCanCorrupt,
  kCanBusOff,
  kSensorStuck,
  kSensorNoise,
  kNan,
  kActuatorStuck,
  kComponentCrash,
};
inline constexpr int kFaultKindCount = 12;

enum class Antenna : std::uint8_t { kTractor, kTrailer, kBoth };

// A degraded receiver reports RTK float, DGPS or single (contracts::FixRank, GGA 5, 2, 1).

// A measured signal of the angle and speed sensors (the sensor_* kinds).
enum class SensorSignal : std::uint8_t { kHitchAngle, kTractorSteering, kTrailerSteering, kSpeed };

// Signals `nan` may poison: the four sensors and each antenna's position.
enum class MeasuredSignal : std::uint8_t {
  kHitchAngle,
  kTractorSteering,
  kTrailerSteering,
  kSpeed,
  kGpsTractor,
  kGpsTrailer,
};

enum class ActuatorName : std::uint8_t { kTractorSteering, kTrailerSteering };

// Components of the controller graph that solver_overrun and component_crash may name.
enum class GraphComponent : std::uint8_t { kEstimator, kReference, kTractor, kTrailer, kCentralized, kLowlevel };
inline constexpr int kGraphComponents = 6;

struct FaultSpec {
  FaultKind kind = FaultKind::kGpsDropout;
  double at_s = 0.0;
  std::optional<double> duration_s;
  int line = 0;  // where the scenario declares it (0 when built in code)

  Antenna antenna = Antenna::kBoth;                    // gps_*
  contracts::FixRank fix = contracts::FixRank::kRtkFloat;              // gps_degraded
  double sigma_m = 0.0;                                // gps_degraded; 0: the fix quality's typical sigma
  double offset_m = 0.0;                               // gps_jump: to the left of the body's heading
  GraphComponent component = GraphComponent::kTractor;  // solver_overrun, component_crash
  double extra_ms = 0.0;                               // solver_overrun
  std::string message = "all";                         // can_loss, can_corrupt: a DBC message or all
  double rate = 1.0;                                   // can_loss, can_corrupt
  SensorSignal sensor = SensorSignal::kHitchAngle;      // sensor_stuck, sensor_noise
  double sigma = 0.0;                                  // sensor_noise
  MeasuredSignal signal = MeasuredSignal::kSpeed;       // nan
  ActuatorName actuator = ActuatorName::kTractorSteering;  // actuator_stuck

  // [at_s, at_s + duration_s), or to the end of the run without duration_s.
  bool active_at(double t_s) const noexcept {
    return t_s >= at_s && (!duration_s || t_s < at_s + *duration_s);
  }
};

// The typical one-axis position sigma of a fix quality when a gps_degraded fault gives none.
double typical_sigma_m(contracts::FixRank fix) noexcept;

const char* to_string(FaultKind kind) noexcept;
const char* to_string(Antenna antenna) noexcept;
const char* to_string(SensorSignal sensor) noexcept;
const char* to_string(MeasuredSignal signal) noexcept;
const char* to_string(ActuatorName actuator) noexcept;
const char* to_string(GraphComponent component) noexcept;

// Parsers of the scenario's names; nullopt for a name the spec does not have.
std::optional<FaultKind> fault_kind_from_string(std::string_view name) noexcept;
std::optional<Antenna> antenna_from_string(std::string_view name) noexcept;
// rtk_float, dgps or single: the ranks a degraded receiver may report.
std::optional<contracts::FixRank> fix_quality_from_string(std::string_view name) noexcept;
std::optional<SensorSignal> sensor_from_string(std::string_view name) noexcept;
std::optional<MeasuredSignal> measured_signal_from_string(std::string_view name) noexcept;
std::optional<ActuatorName> actuator_from_string(std::string_view name) noexcept;
std::optional<GraphComponent> component_from_string(std::string_view name) noexcept;

// The fields (beyond kind, at_s, duration_s) each kind takes, and those it requires; the
// others take the defaults above.
bool fault_field_allowed(FaultKind kind, std::string_view field) noexcept;
bool fault_field_required(FaultKind kind, std::string_view field) noexcept;

// The fault as a one-line YAML flow mapping with only its kind's fields, as a scenario writes
// it: {kind: gps_dropout, at_s: 30, duration_s: 3, antenna: tractor}. Doubles round-trip.
std::string to_yaml_flow(const FaultSpec& fault);

}  // namespace hitch::hil
