#include "app/vehicle_graph/telemetry_components.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "app/vehicle_graph/telemetry.hpp"

namespace hitch::vehicle_graph {
namespace {

namespace vp = vehicle_ports;
using rt::ReturnCode;
using rt::StepContext;

std::uint32_t to_us(double s) {
  return static_cast<std::uint32_t>(std::clamp(std::llround(s * 1e6), 0LL, static_cast<long long>(UINT32_MAX)));
}

class VehicleTelemetry final : public rt::Component {
 public:
  VehicleTelemetry(const vp::VehicleSetup& setup, TelemetryContext& context) : setup_(setup), context_(context) {}
  rt::InputPort<vp::EstimateSample> estimate{*this, "estimate"};
  rt::InputPort<vp::GpsFixSample> tractor_fix{*this, "tractor_fix"};
  rt::InputPort<vp::GpsFixSample> trailer_fix{*this, "trailer_fix"};
  rt::InputPort<vp::SensorSample> sensors{*this, "sensors"};
  rt::InputPort<vp::LowlevelSample> lowlevel{*this, "lowlevel"};
  rt::InputPort<vp::ActuatorCommandSample> sent{*this, "sent"};
  rt::InputPort<supervisor::SupervisorOutput> supervisor_status{*this, "supervisor_status"};
  rt::InputPort<vp::ReferencesSample> cooperative_tractor{*this, "cooperative_tractor"};
  rt::InputPort<vp::ReferencesSample> cooperative_trailer{*this, "cooperative_trailer"};
  rt::InputPort<vp::ReferencesSample> centralized{*this, "centralized"};
  rt::InputPort<vp::ReferencesSample> decentralized{*this, "decentralized"};
  rt::OutputPort<hitch_msg_ControlCommand> command{*this, "command"};
  rt::OutputPort<hitch_msg_VehicleState> state{*this, "state"};
  rt::OutputPort<hitch_msg_SupervisorStatus> status{*this, "status"};

 protected:
  ReturnCode step(const StepContext& ctx) noexcept override {
    const vp::EstimateSample& e = estimate.value();
    std::array<double, 2> tracking_error_m{0.0, 0.0};
    if (e.started && setup_.path != nullptr) {
      tracking_error_m[0] = setup_.path->closest(e.state[0], e.state[1]).distance_m;
      tracking_error_m[1] = setup_.path->closest(e.state[3], e.state[4]).distance_m;
    }
    // The active controllers' newest solves, by the body each controls; the control sample is
    // the newest one any of them stepped.
    SolveTimes solves;
    std::uint64_t samples = 0;
    for (const auto* port : {&cooperative_tractor, &cooperative_trailer, &centralized, &decentralized}) {
      const vp::ReferencesSample& r = port->value();
      if (!r.active) continue;
      samples = std::max(samples, r.samples);
      for (int body = 0; body < 2; ++body) {
        if ((r.bodies & (body == 0 ? vp::kControlsTractor : vp::kControlsTrailer)) == 0) continue;
        solves.us[static_cast<std::size_t>(body)] = to_us(r.solve_time_s);
        solves.status[static_cast<std::size_t>(body)] = static_cast<std::uint8_t>(r.status);
      }
    }
    command.write(control_command_sample(sent.value(), tracking_error_m, solves, ctx.now_ns,
                                         static_cast<std::uint32_t>(samples)));
    if (estimate.updated() && e.started) {
      const double speed_mps = lowlevel.value().has_speed ? lowlevel.value().filtered_speed_mps : std::nan("");
      const double hitch_rad = sensors.value().latest[static_cast<std::size_t>(vp::Signal::kHitchAngle)];
      state.write(vehicle_state_sample(e, tractor_fix.value(), trailer_fix.value(), speed_mps, hitch_rad, ctx.now_ns,
                                       static_cast<std::uint32_t>(e.updates)));
    }
    if (supervisor_status.has_value()) status.write(supervisor_status_sample(supervisor_status.value(), ctx.now_ns));
    context_.control_samples.store(samples, std::memory_order_relaxed);
    context_.estimator_started.store(e.started, std::memory_order_relaxed);
    context_.mode.store(supervisor_status.value().mode, std::memory_order_relaxed);
    return ReturnCode::ok;
  }

 private:
  const vp::VehicleSetup& setup_;
  TelemetryContext& context_;
};

class PlanTelemetry final : public rt::Component {
 public:
  rt::InputPort<vp::PlanSample> plan{*this, "plan"};
  rt::InputPort<vp::ReferencesSample> references{*this, "references"};
  rt::OutputPort<hitch_msg_Plan> out{*this, "out"};

 protected:
  ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t) override {
    const std::string body = parameters["body"] ? parameters["body"].as<std::string>() : "";
    if (body != "tractor" && body != "trailer") return ReturnCode::error;
    source_ = body == "tractor" ? hitch_msg_PLAN_TRACTOR : hitch_msg_PLAN_TRAILER;
    if (!parameters["step_ms"]) return ReturnCode::error;
    step_s_ = parameters["step_ms"].as<double>() * 1e-3;
    return step_s_ > 0.0 ? ReturnCode::ok : ReturnCode::error;
  }
  ReturnCode step(const StepContext& ctx) noexcept override {
    const vp::ReferencesSample& r = references.value();
    // Every tick, so a solve that completes after its release tick is sent when it lands.
    if (!plan.value().valid || r.solves == solves_) return ReturnCode::ok;
    solves_ = r.solves;
    out.write(plan_sample(plan.value(), source_, static_cast<std::uint8_t>(r.status), ctx.now_ns,
                          static_cast<std::uint32_t>(r.samples), step_s_));
    return ReturnCode::ok;
  }

 private:
  hitch_msg_PlanSource source_ = hitch_msg_PLAN_TRACTOR;
  double step_s_ = 0.2;  // the plan's interval: the control period
  std::uint64_t solves_ = 0;
};

class HealthReport final : public rt::Component {
 public:
  rt::InputPort<rt::ComponentHealth> in{*this, "in"};
  rt::OutputPort<hitch_msg_HealthReport> out{*this, "out"};

 protected:
  ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t) override {
    if (!parameters["component"] || !parameters["period_ms"]) return ReturnCode::error;
    component_ = parameters["component"].as<std::string>();
    period_ns_ = static_cast<std::int64_t>(parameters["period_ms"].as<double>() * 1e6);
    return ReturnCode::ok;
  }
  ReturnCode step(const StepContext& ctx) noexcept override {
    if (in.has_value()) out.write(health_report_sample(component_.c_str(), in.value(), period_ns_, ctx.now_ns));
    return ReturnCode::ok;
  }

 private:
  std::string component_;
  std::int64_t period_ns_ = 0;
};

class GraphEvents final : public rt::Component {
 public:
  explicit GraphEvents(TelemetryContext& context) : context_(context) {}
  rt::InputPort<vp::SupervisorEventsSample> supervisor_events{*this, "supervisor_events"};

 protected:
  ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t) override {
    if (context_.bridge == nullptr || context_.dds == nullptr || !parameters["port"]) return ReturnCode::error;
    const dds::PortBinding* binding = context_.dds->find_publish(parameters["port"].as<std::string>());
    if (binding == nullptr) return ReturnCode::error;
    std::string error;
    publisher_ = context_.bridge->add_publisher<hitch_msg_Event>(binding->topic, context_.dds->profile(*binding), 256, error);
    return publisher_ != nullptr ? ReturnCode::ok : ReturnCode::error;
  }
  ReturnCode step(const StepContext& ctx) noexcept override {
    for (const rt::Event& e : ctx.events) publisher_->publish(runtime_event_sample(e, context_.component_name(e.component)));
    if (supervisor_events.updated()) {
      const vp::SupervisorEventsSample& s = supervisor_events.value();
      context_.supervisor_events_dropped.store(s.dropped, std::memory_order_relaxed);
      for (int i = 0; i < std::min(s.count, vp::kEventsPerStep); ++i) {
        publisher_->publish(supervisor_event_sample(s.events[static_cast<std::size_t>(i)], ctx.now_ns));
      }
    }
    return ReturnCode::ok;
  }

 private:
  TelemetryContext& context_;
  dds::BridgePublisher<hitch_msg_Event>* publisher_ = nullptr;
};

}  // namespace

void register_telemetry_components(rt::ComponentRegistry& registry, const vp::VehicleSetup& setup,
                                   TelemetryContext& context) {
  registry.add("vehicle_telemetry", [&setup, &context] { return std::make_unique<VehicleTelemetry>(setup, context); });
  registry.add<PlanTelemetry>("plan_telemetry");
  registry.add<HealthReport>("health_report");
  registry.add("graph_events", [&context] { return std::make_unique<GraphEvents>(context); });
}

}  // namespace hitch::vehicle_graph
