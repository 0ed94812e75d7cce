#include "hil/campaign/campaign_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "framework/config/schema_validator.hpp"
#include "hil/campaign/campaign_schema.hpp"

namespace hitch::hil::campaign {
namespace {

int line_of(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark mark = node.Mark();
  return mark.line < 0 ? 0 : mark.line + 1;
}

const config::SchemaValidator& validator() {
  static const config::SchemaValidator instance(YAML::Load(kCampaignSchemaJson));
  return instance;
}

bool is_number(const YAML::Node& node) {
  if (!node.IsScalar() || node.Tag() != "?") return false;
  std::istringstream in(node.Scalar());
  double value = 0.0;
  in >> value;
  return !in.fail() && in.eof();
}

// The fault keys of docs/hil-interface.md, as schemas/scenario.schema.json names them.
const std::set<std::string>& fault_keys() {
  static const std::set<std::string> keys = {"at_s",      "duration_s", "antenna", "fix",    "sigma_m",
                                             "offset_m",  "component",  "extra_ms", "message", "rate",
                                             "sensor",    "sigma",      "signal",  "actuator"};
  return keys;
}

class SpecReader {
 public:
  SpecReader(const YAML::Node& root, std::string file, std::string base_folder)
      : root_(root), file_(std::move(file)), base_folder_(std::move(base_folder)) {}

  SpecLoad read() {
    CampaignSpec spec;
    spec.file = file_;
    spec.name = root_["name"].as<std::string>();
    spec.seed = static_cast<std::uint64_t>(root_["seed"].as<long long>());
    spec.keep_logs = root_["keep_logs"].as<std::string>();
    const YAML::Node grid = root_["grid"];
    // A grid over base scenarios names its first one as the campaign's base.
    const YAML::Node base_axis = grid.IsDefined() ? grid["axes"]["base"] : YAML::Node();
    const YAML::Node base_node = root_["base"].IsDefined() || !base_axis.IsDefined() || base_axis.size() == 0
                                     ? root_["base"]
                                     : base_axis[0];
    if (!base_node.IsDefined()) {
      fail(root_, "base", "needs the base scenario (or a grid axis base)");
    } else {
      const std::filesystem::path base = base_node.as<std::string>();
      spec.base_file = (base.is_absolute() ? base : std::filesystem::path(base_folder_) / base).lexically_normal().string();
      if (!std::filesystem::is_regular_file(spec.base_file)) {
        fail(base_node, "base", "scenario file " + spec.base_file + " not found");
      }
    }
    if (grid.IsDefined()) {
      read_grid(spec, grid);
    } else {
      read_random(spec);
    }
    SpecLoad out;
    out.errors = std::move(errors_);
    if (out.errors.empty()) out.spec = std::move(spec);
    return out;
  }

 private:
  void fail(const YAML::Node& node, std::string key, std::string message) {
    errors_.push_back({file_, line_of(node), std::move(key), std::move(message)});
  }

  void read_random(CampaignSpec& spec) {
    if (!root_["runs"].IsDefined()) {
      fail(root_, "runs", "a campaign needs runs (random draws) or grid (a sweep)");
      return;
    }
    if (root_["repeat"].IsDefined()) fail(root_["repeat"], "repeat", "only a grid repeats; give runs instead");
    spec.runs = root_["runs"].as<int>();
    const YAML::Node faults = root_["faults"];
    if (!faults.IsDefined()) return;
    spec.faults_min = 1;
    spec.faults_max = 1;
    if (const YAML::Node per_run = faults["per_run"]; per_run.IsDefined()) {
      spec.faults_min = per_run["min"].as<int>();
      spec.faults_max = per_run["max"].as<int>();
      if (spec.faults_min > spec.faults_max) fail(per_run, "faults.per_run", "min must not exceed max");
    }
    const YAML::Node kinds = faults["kinds"];
    for (std::size_t i = 0; i < kinds.size(); ++i) {
      const YAML::Node entry = kinds[i];
      const std::string key = "faults.kinds[" + std::to_string(i) + "]";
      FaultDraw draw;
      draw.line = line_of(entry);
      for (const auto& field : entry) {
        const std::string name = field.first.Scalar();
        if (name == "kind") {
          draw.kind = field.second.Scalar();
        } else {
          draw.fields.push_back(read_field(name, field.second, key + "." + name));
        }
      }
      spec.kinds.push_back(std::move(draw));
    }
  }

  FieldDraw read_field(const std::string& name, const YAML::Node& value, const std::string& key) {
    FieldDraw field;
    field.key = name;
    if (!value.IsSequence()) {
      field.fixed = value.Scalar();
      return field;
    }
    bool all_numbers = true;
    bool any_number = false;
    for (const auto& item : value) {
      all_numbers = all_numbers && is_number(item);
      any_number = any_number || is_number(item);
    }
    if (all_numbers) {
      if (value.size() != 2) {
        fail(value, key, "a list of numbers is a range and needs exactly two: [low, high]");
        return field;
      }
      field.kind = FieldDraw::Kind::kRange;
      field.low = value[0].as<double>();
      field.high = value[1].as<double>();
      if (field.low > field.high) fail(value, key, "range low must not exceed high");
      return field;
    }
    if (any_number) {
      fail(value, key, "a list is either a range [low, high] of numbers or a choice of names, not both");
      return field;
    }
    field.kind = FieldDraw::Kind::kChoice;
    for (const auto& item : value) field.choices.push_back(item.Scalar());
    return field;
  }

  void read_grid(CampaignSpec& spec, const YAML::Node& grid) {
    spec.is_grid = true;
    if (root_["runs"].IsDefined()) fail(root_["runs"], "runs", "a grid has one run per combination; remove runs");
    if (root_["faults"].IsDefined()) fail(root_["faults"], "faults", "give either faults (random draws) or grid");
    spec.repeat = root_["repeat"].IsDefined() ? root_["repeat"].as<int>() : 1;
    spec.common_seeds = grid["common_seeds"].IsDefined() && grid["common_seeds"].as<bool>();
    bool fault_axis = false;
    const YAML::Node fixed = grid["fault"].IsDefined() ? grid["fault"] : YAML::Node(YAML::NodeType::Map);
    for (const auto& field : fixed) {
      const std::string name = field.first.Scalar();
      if (name == "kind") {
        spec.grid_fixed.insert(spec.grid_fixed.begin(), {name, field.second.Scalar()});
      } else {
        spec.grid_fixed.emplace_back(name, field.second.Scalar());
      }
    }
    const YAML::Node axes = grid["axes"];
    if (axes.size() == 0) fail(axes, "grid.axes", "needs at least one axis");
    for (const auto& axis : axes) {
      const std::string name = axis.first.Scalar();
      const std::string key = "grid.axes." + name;
      if (name == "base" || name.rfind("scenario.", 0) == 0) {
        GridAxis out;
        out.key = name;
        for (const auto& value : axis.second) {
          out.values.push_back(name == "base" ? resolve_base(value, key) : value.Scalar());
        }
        spec.axes.push_back(std::move(out));
        continue;
      }
      fault_axis = true;
      if (fault_keys().count(name) == 0) {
        fail(axis.first, key, "is not a fault key (at_s, duration_s, extra_ms, ...), scenario.KEY or base");
        continue;
      }
      if (grid["fault"].IsDefined() && grid["fault"][name].IsDefined()) {
        fail(axis.first, key, "is also fixed in grid.fault; give it once");
      }
      GridAxis out;
      out.key = name;
      for (const auto& value : axis.second) out.values.push_back(value.Scalar());
      spec.axes.push_back(std::move(out));
    }
    if (!grid["fault"].IsDefined()) {
      if (fault_axis) fail(grid, "grid.fault", "fault axes need the fault they vary");
      return;
    }
    if (!grid["fault"]["at_s"].IsDefined() && !axes["at_s"].IsDefined()) {
      fail(grid["fault"], "grid.fault.at_s", "every fault needs at_s (fixed or as an axis)");
    }
  }

  std::string resolve_base(const YAML::Node& value, const std::string& key) {
    const std::filesystem::path file = value.Scalar();
    const std::string resolved =
        (file.is_absolute() ? file : std::filesystem::path(base_folder_) / file).lexically_normal().string();
    if (!std::filesystem::is_regular_file(resolved)) fail(value, key, "scenario file " + resolved + " not found");
    return resolved;
  }

  YAML::Node root_;
  std::string file_;
  std::string base_folder_;
  std::vector<SpecError> errors_;
};

}  // namespace

int CampaignSpec::run_count() const noexcept {
  if (!is_grid) return runs;
  long long combinations = 1;
  for (const auto& axis : axes) combinations *= static_cast<long long>(axis.values.size());
  return static_cast<int>(combinations * repeat);
}

std::string SpecError::to_string() const {
  std::ostringstream out;
  out << file << ':' << line << ": " << (key.empty() ? "(document)" : key) << ": " << message;
  return out.str();
}

SpecLoad load_campaign_text(const std::string& text, const std::string& file_name, const std::string& base_folder) {
  SpecLoad out;
  const auto loaded = config::load_and_validate_string(text, file_name, validator());
  if (!loaded.ok()) {
    for (const auto& e : loaded.errors) out.errors.push_back({e.file, e.line, e.key, e.message});
    return out;
  }
  return SpecReader(loaded.document, file_name, base_folder).read();
}

SpecLoad load_campaign_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    SpecLoad out;
    out.errors.push_back({path, 0, "", "cannot read the campaign spec"});
    return out;
  }
  std::ostringstream text;
  text << in.rdbuf();
  const std::string folder = std::filesystem::path(path).parent_path().string();
  return load_campaign_text(text.str(), path, folder.empty() ? "." : folder);
}

}  // namespace hitch::hil::campaign
