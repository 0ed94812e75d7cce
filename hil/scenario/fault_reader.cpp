#include "hil/scenario/fault_reader.hpp"

namespace hitch::hil {
namespace {

constexpr const char* kCommonFields[] = {"kind", "at_s", "duration_s"};
constexpr const char* kKindFields[] = {"antenna", "fix",    "sigma_m", "offset_m", "component", "extra_ms",
                                       "message", "rate",   "sensor",  "sigma",    "signal",    "actuator"};


bool is_common(const std::string& field) {
  for (const char* c : kCommonFields) {
    if (field == c) return true;
  }
  return false;
}

// Whether the scenario's controller set runs this solver component.
bool controller_has(ControllerKind controller, GraphComponent component) {
  switch (component) {
    case GraphComponent::kTractor:
    case GraphComponent::kTrailer: return controller != ControllerKind::kCentralized;
    case GraphComponent::kCentralized: return controller == ControllerKind::kCentralized;
    case GraphComponent::kEstimator:
    case GraphComponent::kReference:
    case GraphComponent::kLowlevel: return true;
  }
  return false;
}

class FaultReader {
 public:
  FaultReader(const YAML::Node& node, std::string key, const std::string& file, std::vector<ScenarioError>& errors)
      : node_(node), key_(std::move(key)), file_(file), errors_(errors) {}

  std::optional<FaultSpec> read(ControllerKind controller) {
    const auto kind = fault_kind_from_string(node_["kind"].as<std::string>());
    if (!kind) return std::nullopt;  // the schema's enum has reported it
    FaultSpec f;
    f.kind = *kind;
    f.line = line_of(node_);
    f.at_s = node_["at_s"].as<double>();
    if (const YAML::Node d = node_["duration_s"]; d.IsDefined() && !d.IsNull()) f.duration_s = d.as<double>();
    const std::size_t errors_before = errors_.size();
    for (const auto& entry : node_) {
      const std::string field = entry.first.Scalar();
      if (!is_common(field) && !fault_field_allowed(f.kind, field)) {
        fail(entry.first, field, std::string("not a field of ") + to_string(f.kind));
      }
    }
    for (const char* field : kKindFields) {
      if (fault_field_required(f.kind, field) && !node_[field].IsDefined()) {
        fail(node_, field, std::string("required for ") + to_string(f.kind));
      }
    }
    if (errors_.size() != errors_before) return std::nullopt;
    read_fields(f);
    if (f.kind == FaultKind::kSolverOverrun && f.component != GraphComponent::kTractor &&
        f.component != GraphComponent::kTrailer && f.component != GraphComponent::kCentralized &&
        f.component != GraphComponent::kEstimator) {
      fail(node_["component"], "component", "a solver overrun needs a solver: tractor, trailer, centralized or estimator");
    }
    if ((f.kind == FaultKind::kSolverOverrun || f.kind == FaultKind::kComponentCrash) &&
        !controller_has(controller, f.component)) {
      fail(node_["component"], "component",
           std::string("the ") + to_string(controller) + " controller set has no component " + to_string(f.component));
    }
    if (errors_.size() != errors_before) return std::nullopt;
    return f;
  }

 private:
  void fail(const YAML::Node& at, const std::string& field, std::string message) {
    errors_.push_back({file_, line_of(at), key_ + "." + field, std::move(message)});
  }

  std::string text(const char* field) const { return node_[field].as<std::string>(); }
  bool has(const char* field) const { return node_[field].IsDefined() && !node_[field].IsNull(); }

  // The schema has checked each enum; the parsers cannot fail on a validated document.
  void read_fields(FaultSpec& f) const {
    if (has("antenna")) f.antenna = antenna_from_string(text("antenna")).value_or(Antenna::kBoth);
    if (has("fix")) f.fix = fix_quality_from_string(text("fix")).value_or(contracts::FixRank::kRtkFloat);
    if (has("sigma_m")) f.sigma_m = node_["sigma_m"].as<double>();
    if (f.kind == FaultKind::kGpsDegraded && f.sigma_m <= 0.0) f.sigma_m = typical_sigma_m(f.fix);
    if (has("offset_m")) f.offset_m = node_["offset_m"].as<double>();
    if (has("component")) f.component = component_from_string(text("component")).value_or(GraphComponent::kTractor);
    if (has("extra_ms")) f.extra_ms = node_["extra_ms"].as<double>();
    if (has("message")) f.message = text("message");
    if (has("rate")) f.rate = node_["rate"].as<double>();
    if (has("sensor")) f.sensor = sensor_from_string(text("sensor")).value_or(SensorSignal::kHitchAngle);
    if (has("sigma")) f.sigma = node_["sigma"].as<double>();
    if (has("signal")) f.signal = measured_signal_from_string(text("signal")).value_or(MeasuredSignal::kSpeed);
    if (has("actuator")) f.actuator = actuator_from_string(text("actuator")).value_or(ActuatorName::kTractorSteering);
  }

  const YAML::Node& node_;
  std::string key_;
  const std::string& file_;
  std::vector<ScenarioError>& errors_;
};

}  // namespace

int line_of(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark mark = node.Mark();
  return mark.line < 0 ? 0 : mark.line + 1;
}

void read_faults(const YAML::Node& faults, const std::string& file, ControllerKind controller,
                 std::vector<FaultSpec>& out, std::vector<ScenarioError>& errors) {
  if (!faults.IsDefined() || !faults.IsSequence()) return;
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const YAML::Node node = faults[i];
    FaultReader reader(node, "faults[" + std::to_string(i) + "]", file, errors);
    if (auto fault = reader.read(controller)) out.push_back(*fault);
  }
}

}  // namespace hitch::hil
