#pragma once
// The controllers of paper section 3 as runtime components, each placeable on its own (one
// per process if a deployment wants): meant to run as workers at the control rate with a
// deadline budget, their inputs the samples latched at release.
//   cooperative_tractor  cDiNMPC (eq. 8): the tractor's steering, with the trailer's plan
//   cooperative_trailer  iDiNMPC (eq. 10): the trailer's steering, with the tractor's plan
//                        (each reads the other's `plan` through a delayed connection, so each
//                        sees its partner's plan of the previous sample, shifted by one interval)
//   centralized          CeNMPC: both steering angles from one problem
//   decentralized        tractor and trailer NMPC, each ignoring the other's plan
// Inputs: `nodes` (reference) and `mode` (which controller set the supervisor runs). A
// controller the mode does not run solves nothing; when it is selected it is warm-started
// from the nodes' state and measured steering before its first solve. Output `references`:
// the steering references of the bodies it controls, its solve count and status; when a
// solve misses its deadline the runtime publishes the previous result shifted by one sample.
#include <chrono>
#include <memory>
#include <vector>

#include "components/control_stack/controller_set.hpp"
#include "components/nmpc/nmpc_controller.hpp"
#include "components/vehicle_ports/vehicle_ports.hpp"
#include "components/vehicle_ports/vehicle_setup.hpp"
#include "framework/runtime/component.hpp"
#include "framework/runtime/registry.hpp"

namespace hitch::controllers {

using State = control_stack::State;

class ControllerComponent : public rt::Component {
 public:
  rt::InputPort<vehicle_ports::NodesSample> nodes{*this, "nodes"};
  rt::InputPort<vehicle_ports::ModeSample> mode{*this, "mode"};
  rt::OutputPort<vehicle_ports::ReferencesSample> references{*this, "references"};

 protected:
  ControllerComponent(const vehicle_ports::VehicleSetup& setup, supervisor::ControllerSet runs, std::uint8_t bodies);
  rt::ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t seed) override;
  rt::ReturnCode step(const rt::StepContext& context) noexcept override;

  virtual rt::ReturnCode create_controller(std::string& error) = 0;
  virtual int horizon() const noexcept = 0;
  virtual void set_node(int k, const nmpc::NodeReference& reference, const nmpc::NodeSignals& signals) noexcept = 0;
  virtual void set_measured_steering(const nmpc::MeasuredSteering& steering) noexcept = 0;
  virtual ocp::SolveStatus reset(const State& x0, std::int64_t now_ns) noexcept = 0;
  // One real-time iteration; fills the references of the bodies it controls and `shifted`
  // with the plan's inputs for the next sample.
  virtual ocp::SolveStatus solve(const State& x0, vehicle_ports::ReferencesSample& out,
                                 vehicle_ports::ReferencesSample& shifted) noexcept = 0;

  const vehicle_ports::VehicleSetup& setup_;

 private:
  static void shift(vehicle_ports::ReferencesSample& sample) noexcept;

  supervisor::ControllerSet runs_;
  bool was_active_ = false;
  vehicle_ports::ReferencesSample sample_{};
};

void register_controllers(rt::ComponentRegistry& registry, const vehicle_ports::VehicleSetup& setup);

}  // namespace hitch::controllers
