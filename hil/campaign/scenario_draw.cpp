#include "hil/campaign/scenario_draw.hpp"

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>

#include "hil/campaign/run_seed.hpp"

namespace hitch::hil::campaign {
namespace {

YAML::Node fault_node() {
  YAML::Node node(YAML::NodeType::Map);
  node.SetStyle(YAML::EmitterStyle::Flow);
  return node;
}

// The base scenario with this run's name and seed; its own faults (if any) stay, first.
YAML::Node run_document(const YAML::Node& base, const CampaignSpec& spec, const DrawnRun& run) {
  YAML::Node doc = YAML::Clone(base);
  doc["name"] = fmt::format("{}-{:04d}", spec.name, run.index);
  doc["seed"] = run.seed;
  if (!doc["faults"].IsDefined() || doc["faults"].IsNull()) doc["faults"] = YAML::Node(YAML::NodeType::Sequence);
  return doc;
}

std::string emit(const YAML::Node& doc, const CampaignSpec& spec, const DrawnRun& run) {
  YAML::Emitter out;
  out << doc;
  return fmt::format("# Run {} of campaign {} ({}), campaign seed {}: hitch hil run --scenario THIS --out DIR\n{}\n",
                     run.index, spec.name, spec.file, spec.seed, out.c_str());
}

void draw_random(const YAML::Node& base, const CampaignSpec& spec, DrawOutcome& outcome) {
  for (int k = 0; k < spec.runs; ++k) {
    DrawnRun run;
    run.index = k;
    run.seed = run_seed(spec.seed, static_cast<std::uint64_t>(k));
    SplitMix64 draws(run.seed);
    YAML::Node doc = run_document(base, spec, run);
    if (!spec.kinds.empty()) {
      const auto span = static_cast<std::uint64_t>(spec.faults_max - spec.faults_min + 1);
      const int count = spec.faults_min + static_cast<int>(draws.below(span));
      for (int j = 0; j < count; ++j) {
        const FaultDraw& kind = spec.kinds[draws.below(spec.kinds.size())];
        YAML::Node fault = fault_node();
        fault["kind"] = kind.kind;
        for (const FieldDraw& field : kind.fields) {
          switch (field.kind) {
            case FieldDraw::Kind::kFixed: fault[field.key] = field.fixed; break;
            case FieldDraw::Kind::kRange: fault[field.key] = draw_in_range(field.low, field.high, draws.uniform()); break;
            case FieldDraw::Kind::kChoice: fault[field.key] = field.choices[draws.below(field.choices.size())]; break;
          }
        }
        doc["faults"].push_back(fault);
      }
    }
    run.scenario_yaml = emit(doc, spec, run);
    outcome.runs.push_back(std::move(run));
  }
}

// Sets a dotted scenario key (plant.model) in doc, creating the maps on the way.
void set_scenario_key(YAML::Node doc, const std::string& dotted, const std::string& value) {
  std::size_t from = 0;
  for (std::size_t dot = dotted.find('.'); dot != std::string::npos; dot = dotted.find('.', from)) {
    const std::string part = dotted.substr(from, dot - from);
    if (!doc[part].IsMap()) doc[part] = YAML::Node(YAML::NodeType::Map);
    doc.reset(doc[part]);
    from = dot + 1;
  }
  doc[dotted.substr(from)] = value;
}

void draw_grid(const YAML::Node& base, const CampaignSpec& spec, DrawOutcome& outcome) {
  const int total = spec.run_count();
  bool has_fault = !spec.grid_fixed.empty();
  for (const auto& axis : spec.axes) has_fault = has_fault || (axis.key != "base" && axis.key.rfind("scenario.", 0) != 0);
  std::map<std::string, YAML::Node> bases;
  for (const auto& axis : spec.axes) {
    if (axis.key != "base") continue;
    for (const auto& file : axis.values) {
      try {
        bases[file] = YAML::LoadFile(file);
      } catch (const YAML::Exception& e) {
        outcome.error = file + ": " + e.what();
        return;
      }
    }
  }
  for (int k = 0; k < total; ++k) {
    DrawnRun run;
    run.index = k;
    const int repeat_index = spec.repeat > 0 ? k % spec.repeat : 0;
    run.seed = run_seed(spec.seed, static_cast<std::uint64_t>(spec.common_seeds ? repeat_index : k));
    run.combination = k / spec.repeat;
    // Row-major over the axes: the first axis varies slowest.
    int rest = run.combination;
    run.grid_point.resize(spec.axes.size());
    for (std::size_t a = spec.axes.size(); a-- > 0;) {
      const auto& values = spec.axes[a].values;
      const int n = static_cast<int>(values.size());
      run.grid_point[a] = {spec.axes[a].key, values[static_cast<std::size_t>(rest % n)]};
      rest /= n;
    }
    const YAML::Node* run_base = &base;
    for (const auto& [key, value] : run.grid_point) {
      if (key == "base") run_base = &bases[value];
    }
    YAML::Node doc = run_document(*run_base, spec, run);
    YAML::Node fault = fault_node();
    for (const auto& [key, value] : spec.grid_fixed) fault[key] = value;
    for (const auto& [key, value] : run.grid_point) {
      if (key == "base") continue;
      if (key.rfind("scenario.", 0) == 0) {
        set_scenario_key(doc, key.substr(9), value);
      } else {
        fault[key] = value;
      }
    }
    if (has_fault) doc["faults"].push_back(fault);
    run.scenario_yaml = emit(doc, spec, run);
    outcome.runs.push_back(std::move(run));
  }
}

}  // namespace

std::string draw_in_range(double low, double high, double u) {
  const double value = std::round((low + u * (high - low)) * 1000.0) / 1000.0;
  return fmt::format("{}", std::clamp(value, low, high));
}

DrawOutcome draw_runs(const CampaignSpec& spec) {
  DrawOutcome outcome;
  YAML::Node base;
  try {
    base = YAML::LoadFile(spec.base_file);
  } catch (const YAML::Exception& e) {
    outcome.error = spec.base_file + ": " + e.what();
    return outcome;
  }
  if (!base.IsMap()) {
    outcome.error = spec.base_file + ": a scenario must be a YAML mapping";
    return outcome;
  }
  outcome.runs.reserve(static_cast<std::size_t>(spec.run_count()));
  if (spec.is_grid) {
    draw_grid(base, spec, outcome);
  } else {
    draw_random(base, spec, outcome);
  }
  return outcome;
}

}  // namespace hitch::hil::campaign
