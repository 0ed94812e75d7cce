#pragma once
// A HIL scenario (specs/hil-interface.md) as the run needs it, loaded from YAML and checked
// against schemas/scenario.schema.json (framework/config's validator) and then against what the
// schema cannot say (an arc tighter than the tractor can turn, a slip patch that ends before it
// starts, a segment that is both a line and an arc). Every error names file, line and key.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "components/reference/path.hpp"
#include "components/reference/tracking_reference.hpp"
#include "hil/scenario/fault_spec.hpp"

namespace hitch::hil {

enum class ControllerKind : std::uint8_t { kCooperative, kCentralized, kDecentralized };

const char* to_string(ControllerKind kind) noexcept;
const char* to_string(reference::ReferenceMode mode) noexcept;

// The slips inside [from_m, to_m) of distance travelled; an absent slip keeps the field's value.
struct SlipPatch {
  double from_m = 0.0;
  double to_m = 0.0;
  std::optional<double> mu;
  std::optional<double> kappa;
  std::optional<double> eta;
};

struct PlantSpec {
  double mu = 0.9;
  double kappa = 0.9;
  double eta = 0.9;
  std::vector<SlipPatch> slip_patches;
  double gps_sigma_m = 0.02;
};

struct Scenario {
  std::string name;
  std::string file;  // where it was loaded from
  std::uint64_t seed = 1;
  double speed_mps = 1.0;
  std::optional<double> duration_s;  // absent: until the path's end is reached, plus 5 s
  double settle_s = 5.0;
  reference::PathStart path_start{};
  std::vector<reference::SegmentSpec> segments;
  ControllerKind controller = ControllerKind::kCooperative;
  reference::ReferenceMode reference = reference::ReferenceMode::kPreview;
  double initial_lateral_offset_m = 0.0;
  double initial_heading_offset_deg = 0.0;
  PlantSpec plant;
  double corridor_m = 1.0;
  std::vector<FaultSpec> faults;  // in the scenario's order
};

struct ScenarioError {
  std::string file;
  int line = 0;
  std::string key;
  std::string message;
  std::string to_string() const;  // "file:line: key: message"
};

struct ScenarioLoad {
  std::optional<Scenario> scenario;
  std::vector<ScenarioError> errors;
  bool ok() const noexcept { return scenario.has_value(); }
};

ScenarioLoad load_scenario_file(const std::string& path);
ScenarioLoad load_scenario_text(const std::string& text, const std::string& file_name);

}  // namespace hitch::hil
