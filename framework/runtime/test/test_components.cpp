#include "framework/runtime/test/test_components.hpp"

#include <chrono>

namespace hitch::rt::testing {

ReturnCode TickSource::on_configure(const YAML::Node& parameters, std::uint64_t) {
  scale_ = parameters["scale"] ? parameters["scale"].as<double>() : 1.0;
  return ReturnCode::ok;
}

ReturnCode TickSource::step(const StepContext& context) noexcept {
  out.write({context.tick, static_cast<double>(context.tick) * scale_});
  return ReturnCode::ok;
}

ReturnCode Gain::on_configure(const YAML::Node& parameters, std::uint64_t) {
  gain_ = parameters["gain"] ? parameters["gain"].as<double>() : 1.0;
  return ReturnCode::ok;
}

ReturnCode Gain::step(const StepContext&) noexcept {
  out.write({in.value().tick, in.value().value * gain_});
  return ReturnCode::ok;
}

ReturnCode NoisyFilter::on_configure(const YAML::Node&, std::uint64_t seed) {
  rng_.seed(seed);
  return ReturnCode::ok;
}

ReturnCode NoisyFilter::step(const StepContext& context) noexcept {
  state_ = 0.9 * state_ + 0.1 * (in.value().value + noise_(rng_));
  out.write({context.tick, state_});
  return ReturnCode::ok;
}

void Planner::shift_plan(Plan& p) noexcept {
  for (std::size_t i = 0; i + 1 < p.steering_rad.size(); ++i) p.steering_rad[i] = p.steering_rad[i + 1];
  ++p.shifts;
}

ReturnCode Planner::on_configure(const YAML::Node&, std::uint64_t) {
  plan.set_fallback(&Planner::shift_plan);
  return ReturnCode::ok;
}

ReturnCode Planner::step(const StepContext& context) noexcept {
  steps_run.fetch_add(1);
  if (const int ms = spin_ms.exchange(0); ms > 0) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    while (std::chrono::steady_clock::now() < until) {
    }
  }
  if (cooperative_timeout.exchange(false)) return ReturnCode::timed_out;
  if (fail.exchange(false)) return ReturnCode::error;
  Plan p;
  for (std::size_t i = 0; i < p.steering_rad.size(); ++i) p.steering_rad[i] = in.value().value + static_cast<double>(i);
  p.computed_at_tick = context.tick;
  plan.write(p);
  return ReturnCode::ok;
}

ReturnCode EventSink::step(const StepContext& context) noexcept {
  last_step_tick = context.tick;
  lost += context.events_lost;
  for (const Event& event : context.events) {
    if (received_count < received.size()) {
      received_at_tick[received_count] = context.tick;
      received[received_count++] = event;
    }
  }
  return ReturnCode::ok;
}

std::size_t EventSink::count(EventKind kind) const noexcept {
  std::size_t n = 0;
  for (std::size_t i = 0; i < received_count; ++i) n += received[i].kind == kind;
  return n;
}

const Event* EventSink::first(EventKind kind) const noexcept {
  for (std::size_t i = 0; i < received_count; ++i) {
    if (received[i].kind == kind) return &received[i];
  }
  return nullptr;
}

ReturnCode PlanMonitor::step(const StepContext&) noexcept {
  if (plan.updated()) ++plans_seen;
  if (plan.value().shifts > max_shifts_seen) max_shifts_seen = plan.value().shifts;
  return ReturnCode::ok;
}

ReturnCode Picky::on_configure(const YAML::Node& parameters, std::uint64_t) {
  if (parameters["fail"] && parameters["fail"].as<bool>()) return ReturnCode::error;
  if (parameters["fail_because"]) return refuse_configuration(parameters["fail_because"].as<std::string>());
  fail_activate_ = parameters["fail_activate"] && parameters["fail_activate"].as<bool>();
  return ReturnCode::ok;
}

ReturnCode Picky::on_activate() { return fail_activate_ ? ReturnCode::error : ReturnCode::ok; }

ReturnCode Picky::step(const StepContext& context) noexcept {
  out.write({context.tick, 0.0});
  return ReturnCode::ok;
}

void register_test_components(ComponentRegistry& registry) {
  registry.add<TickSource>("tick_source");
  registry.add<Gain>("gain");
  registry.add<NoisyFilter>("noisy_filter");
  registry.add<Planner>("planner");
  registry.add<EventSink>("event_sink");
  registry.add<Picky>("picky");
  registry.add<PlanMonitor>("plan_monitor");
}

}  // namespace hitch::rt::testing

#include <gtest/gtest.h>

namespace hitch::rt::testing {

std::unique_ptr<Runtime> make_runtime(const std::string& yaml_text, RuntimeOptions options) {
  const DeploymentResult parsed = parse_deployment(yaml_text, "test.yaml");
  if (!parsed.deployment) {
    ADD_FAILURE() << config::join_errors(parsed.errors);
    return nullptr;
  }
  ComponentRegistry registry;
  register_test_components(registry);
  BuildResult built = Runtime::build(*parsed.deployment, registry, std::move(options));
  if (!built.runtime) ADD_FAILURE() << config::join_errors(built.errors);
  return std::move(built.runtime);
}

}  // namespace hitch::rt::testing
