#pragma once
// The cooperative set's two halves (controller_component.hpp): inputs `nodes`, `mode` and
// `partner_plan` (the other half's `plan`, through a delayed connection); outputs
// `references` and `plan`.
#include <vector>

#include "components/controllers/controller_component.hpp"
#include "components/nmpc/coupled_tractor_problem.hpp"

namespace hitch::controllers {

template <class Nmpc>
class CooperativeHalf final : public ControllerComponent {
 public:
  CooperativeHalf(const vehicle_ports::VehicleSetup& setup, bool tractor);
  rt::InputPort<vehicle_ports::PlanSample> partner_plan{*this, "partner_plan"};
  rt::OutputPort<vehicle_ports::PlanSample> plan{*this, "plan"};

 protected:
  rt::ReturnCode create_controller(std::string& error) override;
  int horizon() const noexcept override { return controller_->horizon(); }
  void set_node(int k, const nmpc::NodeReference& r, const nmpc::NodeSignals& s) noexcept override {
    controller_->set_node(k, r, s);
  }
  void set_measured_steering(const nmpc::MeasuredSteering& steering) noexcept override;
  ocp::SolveStatus reset(const State& x0, std::int64_t now_ns) noexcept override;
  ocp::SolveStatus solve(const State& x0, vehicle_ports::ReferencesSample& out,
                         vehicle_ports::ReferencesSample& shifted) noexcept override;

 private:
  bool tractor_;
  std::unique_ptr<Nmpc> controller_;
  std::vector<Eigen::Matrix<double, 1, 1>> partner_;
  std::int64_t reset_ns_ = 0;
  bool have_partner_ = false;
};

using CooperativeTractor = CooperativeHalf<nmpc::CooperativeTractorNmpc>;
// The same half predicting with the drawbar's reaction (nmpc.cooperative_tractor_model: coupled).
using CoupledCooperativeTractor = CooperativeHalf<nmpc::CoupledTractorNmpc>;
using CooperativeTrailer = CooperativeHalf<nmpc::IndependentTrailerNmpc>;

}  // namespace hitch::controllers
