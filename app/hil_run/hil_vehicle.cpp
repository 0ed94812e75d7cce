#include "app/hil_run/hil_vehicle.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "app/hil_run/hil_deployments.hpp"
#include "app/vehicle_components/vehicle_components.hpp"
#include "components/nmpc/horizon_schedule.hpp"
#include "components/vehicle_io/io_settings.hpp"
#include "components/vehicle_ports/vehicle_ports.hpp"
#include "app/hil_run/controller_coupling.hpp"
#include "framework/can/recovering_can_transport.hpp"
#include "framework/runtime/runtime.hpp"
#include "supervisor/supervisor_config_loader.hpp"

namespace hitch::app {
namespace {

using hil::GraphComponent;
using hil::kGraphComponents;
namespace vp = vehicle_ports;

// The HIL's lines-written counter of one pseudo-terminal, for the lockstep receivers.
class PtyLines final : public gps_receiver::LineCounter {
 public:
  PtyLines(const hil::pxi::PxiHil& hil, hil::pxi::GpsAntenna antenna) : hil_(hil), antenna_(antenna) {}
  std::uint64_t lines_written() const noexcept override { return hil_.gps_lines_written(antenna_); }

 private:
  const hil::pxi::PxiHil& hil_;
  hil::pxi::GpsAntenna antenna_;
};

template <typename T>
const rt::OutputPort<T>* output_of(rt::Runtime& runtime, std::optional<std::size_t> index, const char* port) {
  if (!index) return nullptr;
  const rt::OutputPortBase* base = runtime.component(*index).find_output(port);
  if (base == nullptr || base->type_key() != rt::port_type_key<T>()) return nullptr;
  return static_cast<const rt::OutputPort<T>*>(base);
}

// The scenario's component names and the graph's components they stand for. The tractor's
// and the trailer's solvers are the cooperative pair's components, unless the mission runs the
// decentralized controller, which solves both: a fault of the nominal pair must not reach the
// fallback that covers it (a long tractor overrun would leave DECENTRALIZED on stale plans).
struct FaultTarget {
  GraphComponent component;
  const char* names[2];
};
constexpr FaultTarget kFaultTargets[] = {
    {GraphComponent::kEstimator, {"estimator", nullptr}},
    {GraphComponent::kReference, {"reference", nullptr}},
    {GraphComponent::kTractor, {"cooperative_tractor", nullptr}},
    {GraphComponent::kTrailer, {"cooperative_trailer", nullptr}},
    {GraphComponent::kCentralized, {"centralized", nullptr}},
    {GraphComponent::kLowlevel, {"lowlevel", nullptr}},
};
constexpr FaultTarget kDecentralizedFaultTargets[] = {
    {GraphComponent::kTractor, {"decentralized", nullptr}},
    {GraphComponent::kTrailer, {"decentralized", nullptr}},
};

// The controllers whose solves the run records, under the solver names of summary.json.
struct SolverSource {
  const char* component;
  const char* solvers[2];
};
constexpr SolverSource kSolverSources[] = {
    {"cooperative_tractor", {"tractor", nullptr}},
    {"cooperative_trailer", {"trailer", nullptr}},
    {"centralized", {"centralized", nullptr}},
    {"decentralized", {"tractor", "trailer"}},
};

class HilVehicle final : public hil::VehicleUnderTest {
 public:
  static std::unique_ptr<HilVehicle> create(const hil::VehicleContext& context, std::string& error);
  ~HilVehicle() override {
    if (runtime_) runtime_->deactivate();
  }

  void step(std::int64_t now_ns) noexcept override;
  const hil::VehicleObservation& observation() const noexcept override { return observation_; }
  void set_faults(const std::array<double, kGraphComponents>& extra_ms,
                  const std::array<bool, kGraphComponents>& crashed) noexcept override;
  std::int64_t base_period_ns() const noexcept override { return runtime_->base_period_ns(); }
  int control_every_ticks() const noexcept override { return control_every_ticks_; }
  double solver_deadline_ms() const noexcept override { return solver_deadline_ms_; }
  double estimator_deadline_ms() const noexcept override { return estimator_deadline_ms_; }

 private:
  HilVehicle() = default;
  bool resolve(std::string& error);
  void observe() noexcept;
  std::uint64_t misses(std::size_t index) const noexcept {
    const auto& h = runtime_->health(index);
    return h.overruns + h.cycle_slips;
  }

  vp::VehicleSetup setup_;
  std::unique_ptr<can::RecoveringCanTransport> driver_;
  VehicleDevices devices_;
  std::unique_ptr<PtyLines> tractor_lines_;
  std::unique_ptr<PtyLines> trailer_lines_;
  rt::ComponentRegistry registry_;
  std::unique_ptr<rt::Runtime> runtime_;
  int control_every_ticks_ = 20;
  double solver_deadline_ms_ = 0.0;
  double estimator_deadline_ms_ = 0.0;

  // Fault targets by GraphComponent: runtime indices (up to two each) and their state.
  std::array<std::array<std::optional<std::size_t>, 2>, kGraphComponents> targets_{};
  std::array<std::array<std::uint64_t, 2>, kGraphComponents> misses_seen_{};
  // Per runtime component, sized at create: this tick's faults and what is applied.
  std::vector<std::int64_t> extra_ns_;
  std::vector<bool> crash_;
  std::vector<bool> armed_;
  std::vector<bool> stopped_;

  // The published outputs the HIL reads.
  const rt::OutputPort<vp::EstimateSample>* estimate_ = nullptr;
  const rt::OutputPort<vp::SensorSample>* sensors_ = nullptr;
  const rt::OutputPort<vp::LowlevelSample>* lowlevel_ = nullptr;
  const rt::OutputPort<vp::ActuatorCommandSample>* command_ = nullptr;
  const rt::OutputPort<vp::ActuatorCommandSample>* sent_ = nullptr;
  const rt::OutputPort<supervisor::SupervisorOutput>* status_ = nullptr;
  const rt::OutputPort<vp::SupervisorEventsSample>* events_ = nullptr;
  RuntimeLifecycle lifecycle_;  // controller_restarter's: the supervisor's restarts
  struct Controller {
    const rt::OutputPort<vp::ReferencesSample>* references = nullptr;
    const SolverSource* source = nullptr;
    std::size_t index = 0;
    std::uint64_t solves_seen = 0;
    std::uint64_t misses_seen = 0;
  };
  std::vector<Controller> controllers_;
  std::optional<std::size_t> estimator_index_;
  std::size_t supervisor_index_ = 0;
  std::size_t actuators_index_ = 0;
  std::uint64_t estimator_misses_seen_ = 0;
  std::uint64_t estimate_updates_seen_ = 0;
  std::uint64_t events_seen_ = 0;
  vp::SupervisorEventsSample events_sample_{};
  double clock_offset_s_ = 0.0;  // the graph's clock minus the HIL's (real time)
  bool clock_offset_known_ = false;
  hil::VehicleObservation observation_{};
};

bool HilVehicle::resolve(std::string& error) {
  rt::Runtime& r = *runtime_;
  const auto target = [&](const FaultTarget& t) {
    auto& slots = targets_[static_cast<std::size_t>(t.component)];
    for (std::size_t k = 0; k < 2; ++k) slots[k] = t.names[k] != nullptr ? r.index_of(t.names[k]) : std::nullopt;
  };
  for (const FaultTarget& t : kFaultTargets) target(t);
  if (setup_.stack.controller == control_stack::ControllerSetKind::kDecentralized) {
    for (const FaultTarget& t : kDecentralizedFaultTargets) target(t);
  }
  estimator_index_ = r.index_of("estimator");
  estimate_ = output_of<vp::EstimateSample>(r, estimator_index_, "estimate");
  sensors_ = output_of<vp::SensorSample>(r, r.index_of("can_input"), "sensors");
  lowlevel_ = output_of<vp::LowlevelSample>(r, r.index_of("lowlevel"), "state");
  command_ = output_of<vp::ActuatorCommandSample>(r, r.index_of("safe_stop"), "command");
  status_ = output_of<supervisor::SupervisorOutput>(r, r.index_of("supervisor"), "status");
  events_ = output_of<vp::SupervisorEventsSample>(r, r.index_of("supervisor"), "events");
  sent_ = output_of<vp::ActuatorCommandSample>(r, r.index_of("actuators"), "sent");
  if (!estimate_ || !sensors_ || !lowlevel_ || !command_ || !status_ || !events_ || !sent_) {
    error = "the HIL reads estimator.estimate, can_input.sensors, lowlevel.state, safe_stop.command, "
            "supervisor.status, supervisor.events and actuators.sent: the deployment lacks one of them";
    return false;
  }
  supervisor_index_ = *r.index_of("supervisor");
  actuators_index_ = *r.index_of("actuators");
  for (const SolverSource& s : kSolverSources) {
    const auto index = r.index_of(s.component);
    if (const auto* port = output_of<vp::ReferencesSample>(r, index, "references")) {
      controllers_.push_back({port, &s, *index, 0, 0});
    }
  }
  return true;
}

// The text of the vehicle's deployment: the file given, or the built-in default.
std::string deployment_text(const hil::VehicleContext& c) {
  if (c.deployment.empty()) return c.realtime ? kHilRealtimeDeployment : kHilLockstepDeployment;
  std::ifstream in(c.deployment);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// What `hitch replay` rebuilds the graph from: the scenario and deployment texts and the
// plant's full-valve speed (the low-level loops' feed-forward).
bool record_metadata(const hil::VehicleContext& c, const std::string& deployment, std::string& out, std::string& error) {
  std::ifstream in(c.scenario->file);
  if (!in) {
    error = "--record: cannot read the scenario file " + c.scenario->file + " back for the record";
    return false;
  }
  std::stringstream scenario;
  scenario << in.rdbuf();
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "source" << YAML::Value << "hil";
  e << YAML::Key << "scenario_file" << YAML::Value << c.scenario->file;
  e << YAML::Key << "speed_at_full_valve_mps" << YAML::Value << c.plant->drive.speed_at_full_valve_mps;
  e << YAML::Key << "scenario" << YAML::Value << YAML::Literal << scenario.str();
  e << YAML::Key << "deployment" << YAML::Value << YAML::Literal << deployment;
  e << YAML::EndMap;
  out = e.c_str();
  return true;
}

std::unique_ptr<HilVehicle> HilVehicle::create(const hil::VehicleContext& c, std::string& error) {
  std::unique_ptr<HilVehicle> v(new HilVehicle());
  const hil::Scenario& scenario = *c.scenario;
  if (!vehicle_setup_for(scenario, *c.path, c.plant->drive.speed_at_full_valve_mps, v->setup_, error)) return nullptr;

  auto& d = v->devices_;
  for (std::size_t b = 0; b < 2; ++b) {
    const auto antenna = b == 0 ? hil::pxi::GpsAntenna::kTractor : hil::pxi::GpsAntenna::kTrailer;
    d.gps.serial[b].device_path = c.hil->serial_path(antenna);
  }
  d.gps.datum = c.pxi->tractor_gps.datum;
  if (!c.realtime) {
    v->tractor_lines_ = std::make_unique<PtyLines>(*c.hil, hil::pxi::GpsAntenna::kTractor);
    v->trailer_lines_ = std::make_unique<PtyLines>(*c.hil, hil::pxi::GpsAntenna::kTrailer);
    d.gps.lockstep_lines = {v->tractor_lines_.get(), v->trailer_lines_.get()};
  }
  d.can.database = c.database;
  // The vehicle's CAN driver, as on the vehicle: bus-off recovery over the HIL's bus.
  v->driver_ = std::make_unique<can::RecoveringCanTransport>(c.hil->vehicle_transport(),
                                                             vehicle_io::CanBackendSettings::default_bus_off_recovery());
  d.can.transport = v->driver_.get();
  d.lifecycle = &v->lifecycle_;

  rt::DeploymentResult loaded =
      !c.deployment.empty()
          ? rt::load_deployment(c.deployment)
          : rt::parse_deployment(c.realtime ? kHilRealtimeDeployment : kHilLockstepDeployment,
                                 c.realtime ? "deployments/hil-realtime-inprocess.yaml" : "deployments/hil-lockstep.yaml");
  if (!loaded.deployment) {
    error = loaded.errors.empty() ? "deployment: unreadable" : config::join_errors(loaded.errors);
    return nullptr;
  }
  const rt::Deployment& deployment = *loaded.deployment;
  if ((deployment.clock == rt::ClockKind::simulated) == c.realtime) {
    error = deployment.file + ": clock: a " + std::string(c.realtime ? "real-time" : "lockstep") +
            " HIL run needs clock: " + (c.realtime ? "monotonic" : "simulated");
    return nullptr;
  }
  if (const auto* controller = deployment.find_component("cooperative_tractor")) {
    v->solver_deadline_ms_ = static_cast<double>(controller->budget_ns) * 1e-6;
    v->control_every_ticks_ = static_cast<int>(deployment.find_group(controller->rate_group)->divisor);
  } else if (const auto* other = deployment.find_component("centralized")) {
    v->solver_deadline_ms_ = static_cast<double>(other->budget_ns) * 1e-6;
    v->control_every_ticks_ = static_cast<int>(deployment.find_group(other->rate_group)->divisor);
  }
  if (const auto* estimator = deployment.find_component("estimator")) {
    v->estimator_deadline_ms_ = static_cast<double>(estimator->budget_ns) * 1e-6;
  }
  register_vehicle_components(v->registry_, v->setup_, v->devices_);
  rt::RuntimeOptions runtime_options;
  if (!c.record_path.empty()) {
    runtime_options.record_path = c.record_path;
    if (!record_metadata(c, deployment_text(c), runtime_options.record_metadata, error)) return nullptr;
  }
  rt::BuildResult built = rt::Runtime::build(deployment, v->registry_, runtime_options);
  if (!built.runtime) {
    error = built.errors.empty() ? deployment.file + ": the runtime refused it" : config::join_errors(built.errors);
    return nullptr;
  }
  v->runtime_ = std::move(built.runtime);
  v->lifecycle_.runtime.store(v->runtime_.get(), std::memory_order_release);
  const std::size_t n = v->runtime_->component_names().size();
  v->extra_ns_.assign(n, 0);
  v->crash_.assign(n, false);
  v->armed_.assign(n, false);
  v->stopped_.assign(n, false);
  if (!v->resolve(error)) return nullptr;
  if (!v->runtime_->activate()) {
    error = "vehicle graph: a component refused to start";
    for (const auto& w : v->runtime_->warnings()) error += "; " + w;
    return nullptr;
  }
  return v;
}

void HilVehicle::set_faults(const std::array<double, kGraphComponents>& extra_ms,
                            const std::array<bool, kGraphComponents>& crashed) noexcept {
  // A graph component may stand for several scenario components (in a decentralized mission
  // it is both the tractor's and the trailer's solver): the largest extra time and any crash
  // count.
  std::fill(extra_ns_.begin(), extra_ns_.end(), 0);
  std::fill(crash_.begin(), crash_.end(), false);
  for (std::size_t c = 0; c < static_cast<std::size_t>(kGraphComponents); ++c) {
    const auto extra_ns = static_cast<std::int64_t>(extra_ms[c] * 1e6);
    for (const auto& index : targets_[c]) {
      if (!index) continue;
      extra_ns_[*index] = std::max(extra_ns_[*index], extra_ns);
      crash_[*index] = crash_[*index] || crashed[c];
    }
  }
  for (std::size_t i = 0; i < extra_ns_.size(); ++i) {
    // Armed for the component's next release while the fault lasts, disarmed after it.
    if (extra_ns_[i] > 0 || armed_[i]) runtime_->inject_extra_execution_time(i, extra_ns_[i], extra_ns_[i] > 0 ? 1 : 0);
    armed_[i] = extra_ns_[i] > 0;
    if (crash_[i] == stopped_[i]) continue;
    if (crash_[i]) {
      runtime_->request_deactivate(i);
    } else if (runtime_->health(i).state != rt::LifecycleState::active) {  // not restarted meanwhile
      runtime_->request_activate(i);
    }
    stopped_[i] = crash_[i];
  }
}

void HilVehicle::step(std::int64_t now_ns) noexcept {
  if (runtime_->lockstep()) {
    runtime_->simulated_clock().set(now_ns);
  } else if (!clock_offset_known_) {
    // Real time: the graph runs on CLOCK_MONOTONIC; the HIL's times start at its run's start.
    clock_offset_s_ = static_cast<double>(runtime_->clock().now_ns() - now_ns) * 1e-9;
    clock_offset_known_ = true;
  }
  const std::int64_t start_ns = runtime_->clock().now_ns();
  runtime_->tick();
  observation_.tick_start_ns = start_ns;
  observation_.tick_duration_ns = runtime_->clock().now_ns() - start_ns;
  observe();
}

void HilVehicle::observe() noexcept {
  auto& o = observation_;
  o.supervisor_steps = runtime_->health(supervisor_index_).steps;
  o.actuator_steps = runtime_->health(actuators_index_).steps;
  vp::EstimateSample e;
  estimate_->read_latest(e);
  o.started = e.started;
  bool finite = e.started && e.status != supervisor::EstimatorStatus::kInitializing;
  for (std::size_t i = 0; i < 6; ++i) finite = finite && std::isfinite(e.state[i]);
  if (finite) {  // the controllers' view: the newest finite estimate
    for (std::size_t i = 0; i < 6; ++i) o.est_pose[i] = e.state[i];
    o.est_mu = e.state[6];
    o.est_kappa = e.state[7];
    o.est_eta = e.state[8];
    o.est_mu_std = e.std_dev[6];
    o.est_kappa_std = e.std_dev[7];
    o.est_eta_std = e.std_dev[8];
    o.est_tractor_drms_m = e.tractor_position_drms_m;
    o.est_trailer_drms_m = e.trailer_position_drms_m;
  }
  o.est_prior_resets = e.prior_resets;
  o.estimator_updated = e.updates != estimate_updates_seen_;
  estimate_updates_seen_ = e.updates;
  o.estimator_solve_us = e.solve_time_s * 1e6;
  o.estimator_rejected_gps = e.gps_outlier_rejected;
  if (estimator_index_) {
    const std::uint64_t m = misses(*estimator_index_);
    o.estimator_missed_deadline = m != estimator_misses_seen_;
    estimator_misses_seen_ = m;
  }
  vp::SensorSample sensors;
  sensors_->read_latest(sensors);
  o.measured = sensors.measured;
  vp::LowlevelSample lowlevel;
  lowlevel_->read_latest(lowlevel);
  o.sensor_rejections = lowlevel.rejected;
  vp::ActuatorCommandSample command;
  command_->read_latest(command);
  o.ref_delta_t_rad = command.reference_tractor_rad;
  o.ref_delta_i_rad = command.reference_trailer_rad;
  o.ref_status = command.status;
  vp::ActuatorCommandSample sent;
  sent_->read_latest(sent);
  o.sent_delta_t_rad = sent.tractor_steer_rad;
  o.sent_delta_i_rad = sent.trailer_steer_rad;
  status_->read_latest(o.output);
  // The supervisor's times on the HIL's clock (NaN stays NaN).
  o.output.mode_since_s -= clock_offset_s_;
  o.output.stop_requested_at_s -= clock_offset_s_;
  o.output.standstill_at_s -= clock_offset_s_;
  const std::uint64_t events_sequence = events_->read_latest(events_sample_);
  o.events = {};
  if (events_sequence != events_seen_) {
    events_seen_ = events_sequence;
    for (int i = 0; i < events_sample_.count; ++i) events_sample_.events[static_cast<std::size_t>(i)].t_s -= clock_offset_s_;
    o.events = std::span<const supervisor::SupervisorEvent>(events_sample_.events.data(),
                                                            static_cast<std::size_t>(events_sample_.count));
  }
  for (std::size_t c = 0; c < static_cast<std::size_t>(kGraphComponents); ++c) {
    bool missed = false;
    for (std::size_t k = 0; k < 2; ++k) {
      if (!targets_[c][k]) continue;
      const std::uint64_t m = misses(*targets_[c][k]);
      missed = missed || m != misses_seen_[c][k];
      misses_seen_[c][k] = m;
    }
    o.missed_deadline[c] = missed;
  }
  o.solve_count = 0;
  for (Controller& ctl : controllers_) {
    vp::ReferencesSample r;
    ctl.references->read_latest(r);
    const bool solved = r.solves != ctl.solves_seen;
    ctl.solves_seen = r.solves;
    const std::uint64_t m = misses(ctl.index);
    const bool missed = m != ctl.misses_seen;
    ctl.misses_seen = m;
    if (!solved && !missed) continue;
    for (const char* solver : ctl.source->solvers) {
      if (solver == nullptr || o.solve_count >= static_cast<int>(o.solves.size())) continue;
      o.solves[static_cast<std::size_t>(o.solve_count++)] = {solver, solved, r.solve_time_s * 1e6, missed};
    }
  }
}

}  // namespace

bool vehicle_setup_for(const hil::Scenario& scenario, const reference::Path& path, double speed_at_full_valve_mps,
                       vehicle_ports::VehicleSetup& setup, std::string& error) {
  setup.path = &path;
  setup.stack.controller = scenario.controller;
  setup.stack.reference_mode = scenario.reference;
  setup.stack.nmpc.cooperative_tractor_model = scenario.cooperative_tractor_coupled
                                                   ? nmpc::CooperativeTractorModel::kCoupled
                                                   : nmpc::CooperativeTractorModel::kKinematic;
  // The coupled tractor predicts with the vehicle's own trailer (a loaded one with its mass).
  setup.stack.nmpc.drawbar = drawbar_coupling_of(hil::rich_plant_config_from(scenario.plant, scenario.seed));
  setup.stack.planned_speed_mps = scenario.speed_mps;
  setup.stack.nmpc.intervals = nmpc::scheduled_intervals(scenario.speed_mps, setup.stack.nmpc.interval_s);
  setup.stack.lowlevel_sample_s = 0.01;
  setup.planned_speed_mps = scenario.speed_mps;
  setup.speed_at_full_valve_mps = speed_at_full_valve_mps;
  return supervisor_config_for(scenario, setup.supervisor, error);
}

std::unique_ptr<hil::VehicleUnderTest> make_hil_vehicle(const hil::VehicleContext& context, std::string& error) {
  return HilVehicle::create(context, error);
}

void install_hil_vehicle() { hil::set_default_vehicle_factory(&make_hil_vehicle); }

bool supervisor_config_for(const hil::Scenario& scenario, supervisor::SupervisorConfig& config, std::string& error) {
  const auto hil =
      default_supervisor_config(contracts::tracking_mode(scenario.controller), scenario.speed_mps, scenario.corridor_m);
  config = hil;
  const YAML::Node node = scenario.supervisor_config;
  if (!node.IsDefined() || node.IsNull()) return true;
  // The loader starts from the library's defaults (and its validator may fill the node's
  // defaults in): what the scenario itself leaves out stays the HIL's.
  const bool has_mode = node["nominal_mode"].IsDefined();
  const bool has_speed = node["nominal_speed_limit_mps"].IsDefined();
  const bool has_tracking = node["tracking"].IsDefined();
  const bool has_health = node["health"].IsDefined();
  const bool has_can = node["can"].IsDefined();
  // The block in the scenario's document, so that an error names its line.
  const YAML::Node in_file =
      scenario.supervisor_config_in_file.IsDefined() ? scenario.supervisor_config_in_file : YAML::Clone(node);
  if (!supervisor::load_supervisor_config_node(in_file, scenario.file, config, error)) return false;
  if (!has_mode) config.nominal_mode = hil.nominal_mode;
  if (!has_speed) config.nominal_speed_limit_mps = hil.nominal_speed_limit_mps;
  if (!has_tracking) config.tracking = hil.tracking;
  if (!has_health) config.health = hil.health;
  if (!has_can) config.can = hil.can;
  if (const std::string invalid = config.validate(); !invalid.empty()) {
    error = scenario.file + ": supervisor.config: " + invalid;
    return false;
  }
  return true;
}

}  // namespace hitch::app
