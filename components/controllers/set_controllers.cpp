// centralized (CeNMPC) and decentralized (tractor and trailer NMPC side by side): each one
// component around its controller set (components/control_stack controller_set.hpp).
#include "components/controllers/set_controllers.hpp"

namespace hitch::controllers {

SetController::SetController(const vehicle_ports::VehicleSetup& setup, control_stack::ControllerSetKind kind)
    : ControllerComponent(setup,
                          kind == control_stack::ControllerSetKind::kCentralized ? supervisor::ControllerSet::kCentralized
                                                                                  : supervisor::ControllerSet::kDecentralized,
                          vehicle_ports::kControlsTractor | vehicle_ports::kControlsTrailer),
      kind_(kind) {}

rt::ReturnCode SetController::create_controller(std::string& error) {
  set_ = control_stack::ControllerSet::create(kind_, setup_.stack.nmpc, error);
  return set_ ? rt::ReturnCode::ok : rt::ReturnCode::error;
}

ocp::SolveStatus SetController::solve(const State& x0, vehicle_ports::ReferencesSample& out,
                                      vehicle_ports::ReferencesSample& shifted) noexcept {
  const control_stack::SteeringReferences r = set_->step(x0, nullptr);
  out.tractor_rad = r.tractor_rad;
  out.trailer_rad = r.trailer_rad;
  shifted.tractor_rad = set_->shifted_plan().tractor_rad;
  shifted.trailer_rad = set_->shifted_plan().trailer_rad;
  return r.status;
}

void register_controllers(rt::ComponentRegistry& registry, const vehicle_ports::VehicleSetup& setup) {
  registry.add("cooperative_tractor", [&setup]() -> std::unique_ptr<rt::Component> {
    if (setup.stack.nmpc.cooperative_tractor_model == nmpc::CooperativeTractorModel::kCoupled) {
      return std::make_unique<CoupledCooperativeTractor>(setup, true);
    }
    return std::make_unique<CooperativeTractor>(setup, true);
  });
  registry.add("cooperative_trailer", [&setup] { return std::make_unique<CooperativeTrailer>(setup, false); });
  registry.add("centralized", [&setup] {
    return std::make_unique<SetController>(setup, control_stack::ControllerSetKind::kCentralized);
  });
  registry.add("decentralized", [&setup] {
    return std::make_unique<SetController>(setup, control_stack::ControllerSetKind::kDecentralized);
  });
}

}  // namespace hitch::controllers
