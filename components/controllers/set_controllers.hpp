#pragma once
// centralized and decentralized (controller_component.hpp): inputs `nodes` and `mode`,
// output `references` with both steering angles.
#include "components/controllers/controller_component.hpp"
#include "components/controllers/cooperative_controllers.hpp"

namespace hitch::controllers {

class SetController final : public ControllerComponent {
 public:
  SetController(const vehicle_ports::VehicleSetup& setup, control_stack::ControllerSetKind kind);

 protected:
  rt::ReturnCode create_controller(std::string& error) override;
  int horizon() const noexcept override { return set_->horizon(); }
  void set_node(int k, const nmpc::NodeReference& r, const nmpc::NodeSignals& s) noexcept override {
    set_->set_node(k, r, s);
  }
  void set_measured_steering(const nmpc::MeasuredSteering& steering) noexcept override {
    set_->set_measured_steering(steering);
  }
  ocp::SolveStatus reset(const State& x0, std::int64_t) noexcept override { return set_->reset(x0); }
  ocp::SolveStatus solve(const State& x0, vehicle_ports::ReferencesSample& out,
                         vehicle_ports::ReferencesSample& shifted) noexcept override;

 private:
  control_stack::ControllerSetKind kind_;
  std::unique_ptr<control_stack::ControllerSet> set_;
};

}  // namespace hitch::controllers
