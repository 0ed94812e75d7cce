#pragma once
// A fault-campaign spec (docs/hil-interface.md, Campaigns), loaded from YAML and checked against
// schemas/campaign.schema.json (framework/config's validator), then against what the schema
// cannot say: runs or grid but not both, a range is exactly [low, high] with low <= high, a
// choice lists names only, per_run.min <= per_run.max, grid axes name fault keys that the fixed
// fault does not also set. Every error names file, line and key.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hitch::hil::campaign {

// One field of a fault to draw: a fixed value, a uniform range, or a uniform choice of names.
struct FieldDraw {
  enum class Kind : std::uint8_t { kFixed, kRange, kChoice };
  std::string key;
  Kind kind = Kind::kFixed;
  std::string fixed;  // the value as the spec wrote it (a number or a name)
  double low = 0.0;
  double high = 0.0;
  std::vector<std::string> choices;
};

struct FaultDraw {
  std::string kind;
  int line = 0;                   // where the spec lists it, for errors in drawn scenarios
  std::vector<FieldDraw> fields;  // in the spec's order, without `kind`
};

struct GridAxis {
  std::string key;
  std::vector<std::string> values;  // as the spec wrote them
};

struct CampaignSpec {
  std::string name;
  std::string file;       // where the spec was loaded from
  std::string base_file;  // the base scenario, resolved against the spec's folder
  std::uint64_t seed = 1;
  // Passed to every run as `hitch hil run --keep-logs`: failed (default) keeps trace.csv,
  // can.log, the .nmea files and path.csv only for unsafe or incomplete runs; all; none.
  std::string keep_logs = "failed";
  bool is_grid = false;
  // Random draws.
  int runs = 0;
  int faults_min = 0;
  int faults_max = 0;
  std::vector<FaultDraw> kinds;
  // Grid: one run per combination of axis values (first axis slowest), times repeat.
  std::vector<std::pair<std::string, std::string>> grid_fixed;  // kind first
  // Axes name fault keys, scenario keys (`scenario.plant.model`: set in the run's scenario) or
  // `base` (the run's base scenario, resolved against the spec's folder). Without grid.fault
  // (only scenario axes) the runs have no fault of the grid's.
  std::vector<GridAxis> axes;
  int repeat = 1;
  bool common_seeds = false;  // the seed depends on the repeat only: every combination sees the same noise

  int run_count() const noexcept;
};

struct SpecError {
  std::string file;
  int line = 0;
  std::string key;
  std::string message;
  std::string to_string() const;  // "file:line: key: message"
};

struct SpecLoad {
  std::optional<CampaignSpec> spec;
  std::vector<SpecError> errors;
  bool ok() const noexcept { return spec.has_value(); }
};

SpecLoad load_campaign_file(const std::string& path);
// base_folder resolves a relative `base`.
SpecLoad load_campaign_text(const std::string& text, const std::string& file_name, const std::string& base_folder);

}  // namespace hitch::hil::campaign
