#include "app/vehicle_graph/loop_components.hpp"

#include <array>
#include <vector>

#include "app/vehicle_graph/telemetry.hpp"
#include "framework/runtime/spsc_queue.hpp"

namespace hitch::vehicle_graph {
namespace {

using rt::ReturnCode;
using rt::StepContext;

class LoopPhase : public rt::Component {
 public:
  explicit LoopPhase(GraphContext& context) : context_(context) {}

 protected:
  // Runs the phase if the loop is free; a held loop (the controller is solving) defers it.
  template <typename F>
  void with_loop(F&& phase) noexcept {
    if (!context_.try_acquire()) {
      context_.count_deferred();
      return;
    }
    phase(context_.loop());
    context_.release();
  }
  GraphContext& context_;
};

class VehicleInputs final : public LoopPhase {
 public:
  using LoopPhase::LoopPhase;

 protected:
  ReturnCode step(const StepContext& ctx) noexcept override {
    with_loop([&](vehicle::VehicleLoop& loop) { loop.poll_inputs(ctx.now_ns); });
    return ReturnCode::ok;
  }
};

class VehicleEstimator final : public LoopPhase {
 public:
  using LoopPhase::LoopPhase;
  rt::OutputPort<hitch_msg_VehicleState> state{*this, "state"};

 protected:
  ReturnCode step(const StepContext& ctx) noexcept override {
    with_loop([&](vehicle::VehicleLoop& loop) {
      loop.estimator_step(ctx.now_ns);
      if (loop.report().estimator_updated) state.write(vehicle_state_sample(loop, ctx.now_ns, ++updates_));
    });
    return ReturnCode::ok;
  }

 private:
  std::uint32_t updates_ = 0;
};

class VehicleSupervisor final : public LoopPhase {
 public:
  using LoopPhase::LoopPhase;
  rt::OutputPort<hitch_msg_ControlCommand> command{*this, "command"};
  rt::OutputPort<hitch_msg_SupervisorStatus> status{*this, "status"};
  rt::InputPort<supervisor::OperatorInput> operator_request{*this, "operator_request"};

 protected:
  ReturnCode step(const StepContext& ctx) noexcept override {
    // A request is kept until a phase runs: a tick deferred by the solving controller keeps it.
    if (operator_request.updated()) {
      vehicle::merge_request(pending_, operator_request.value());
      has_pending_ = true;
    }
    with_loop([&](vehicle::VehicleLoop& loop) {
      if (has_pending_) loop.request(pending_);
      pending_ = {};
      has_pending_ = false;
      loop.supervise_and_actuate(ctx.now_ns);
      command.write(control_command_sample(loop, ctx.now_ns, context_.control_sample()));
      status.write(supervisor_status_sample(loop.output(), ctx.now_ns));
      supervisor::SupervisorEvent event;
      while (loop.supervisor().pop_event(event)) context_.push_supervisor_event(event, ctx.now_ns);
    });
    return ReturnCode::ok;
  }

 private:
  supervisor::OperatorInput pending_{};
  bool has_pending_ = false;
};

class VehicleController final : public LoopPhase {
 public:
  using LoopPhase::LoopPhase;
  rt::OutputPort<hitch_msg_Plan> tractor_plan{*this, "tractor_plan"};
  rt::OutputPort<hitch_msg_Plan> trailer_plan{*this, "trailer_plan"};

 protected:
  ReturnCode on_configure(const YAML::Node&, std::uint64_t) override {
    tractor_plan.set_fallback(&shift_plan);
    trailer_plan.set_fallback(&shift_plan);
    return ReturnCode::ok;
  }
  ReturnCode step(const StepContext& ctx) noexcept override {
    with_loop([&](vehicle::VehicleLoop& loop) {
      loop.control_step(ctx.now_ns);
      if (!loop.report().solved) return;
      context_.next_control_sample();
      const double step_s = static_cast<double>(ctx.period_ns) * 1e-9;
      tractor_plan.write(plan_sample(loop, hitch_msg_PLAN_TRACTOR, ctx.now_ns, context_.control_sample(), step_s));
      trailer_plan.write(plan_sample(loop, hitch_msg_PLAN_TRAILER, ctx.now_ns, context_.control_sample(), step_s));
    });
    return ReturnCode::ok;
  }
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
  explicit GraphEvents(GraphContext& context) : context_(context) {}

 protected:
  ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t) override {
    dds::DdsBridge* bridge = context_.bridge();
    const auto& settings = context_.deployment().dds;
    const dds::PortBinding* binding =
        parameters["port"] ? settings.find_publish(parameters["port"].as<std::string>()) : nullptr;
    if (bridge == nullptr || binding == nullptr) return ReturnCode::error;
    std::string error;
    publisher_ = bridge->add_publisher<hitch_msg_Event>(binding->topic, settings.profile(*binding), 256, error);
    return publisher_ != nullptr ? ReturnCode::ok : ReturnCode::error;
  }
  ReturnCode step(const StepContext& ctx) noexcept override {
    for (const rt::Event& e : ctx.events) publisher_->publish(runtime_event_sample(e, context_.component_name(e.component)));
    GraphContext::StampedEvent s;
    while (context_.pop_supervisor_event(s)) publisher_->publish(supervisor_event_sample(s.event, s.now_ns));
    return ReturnCode::ok;
  }

 private:
  GraphContext& context_;
  dds::BridgePublisher<hitch_msg_Event>* publisher_ = nullptr;
};

}  // namespace

void register_vehicle_graph_components(rt::ComponentRegistry& registry, GraphContext& context) {
  registry.add("vehicle_inputs", [&context] { return std::make_unique<VehicleInputs>(context); });
  registry.add("vehicle_estimator", [&context] { return std::make_unique<VehicleEstimator>(context); });
  registry.add("vehicle_supervisor", [&context] { return std::make_unique<VehicleSupervisor>(context); });
  registry.add("vehicle_controller", [&context] { return std::make_unique<VehicleController>(context); });
  registry.add<HealthReport>("health_report");
  registry.add("graph_events", [&context] { return std::make_unique<GraphEvents>(context); });
}

}  // namespace hitch::vehicle_graph
