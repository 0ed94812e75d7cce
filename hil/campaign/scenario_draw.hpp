#pragma once
// Expands a campaign spec into its runs: each run's scenario is the base scenario with its own
// name and seed (run_seed.hpp) and the faults drawn for it (random) or its grid point's fault,
// as YAML text that `hitch hil run --scenario` accepts alone. Ranges are drawn uniformly and
// rounded to 3 decimals, so the written file holds exactly the values that ran.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "hil/campaign/campaign_spec.hpp"

namespace hitch::hil::campaign {

struct DrawnRun {
  int index = 0;
  std::uint64_t seed = 0;
  std::string scenario_yaml;
  std::vector<std::pair<std::string, std::string>> grid_point;  // axis key, value (grid only)
  int combination = -1;                                         // grid only: index of the point
};

struct DrawOutcome {
  std::vector<DrawnRun> runs;
  std::string error;  // the base scenario could not be read
};

DrawOutcome draw_runs(const CampaignSpec& spec);

// A drawn range value: low + u (high - low), rounded to 3 decimals, written in its shortest form.
std::string draw_in_range(double low, double high, double u);

}  // namespace hitch::hil::campaign
