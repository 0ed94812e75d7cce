#pragma once
// The reference as a runtime component, at the control rate: from the newest estimate
// (`estimate`) and the filtered wheel speed (`lowlevel`), the path point of each body at every
// shooting node (TrackingReference, preview or look-ahead), published on `nodes` with the
// state and signals the controllers start from. The plan is spatial: node k is where the body
// gets at the ground speed the NMPC predicts with (mu times the filtered wheel speed, held at
// least at min_planning_speed_mps; control_stack.hpp says why).
#include <vector>

#include "components/reference/tracking_reference.hpp"
#include "components/vehicle_ports/vehicle_ports.hpp"
#include "components/vehicle_ports/vehicle_setup.hpp"
#include "framework/runtime/component.hpp"

namespace hitch::reference {

class ReferenceComponent final : public rt::Component {
 public:
  explicit ReferenceComponent(const vehicle_ports::VehicleSetup& setup);
  rt::InputPort<vehicle_ports::EstimateSample> estimate{*this, "estimate"};
  rt::InputPort<vehicle_ports::LowlevelSample> lowlevel{*this, "lowlevel"};
  rt::OutputPort<vehicle_ports::NodesSample> nodes{*this, "nodes"};

 protected:
  rt::ReturnCode on_configure(const YAML::Node& parameters, std::uint64_t seed) override;
  rt::ReturnCode step(const rt::StepContext& context) noexcept override;

 private:
  const vehicle_ports::VehicleSetup& setup_;
  std::unique_ptr<TrackingReference> reference_;  // built by on_configure
  std::vector<PathPoint> tractor_points_;
  std::vector<PathPoint> trailer_points_;
  std::array<double, 9> view_{};  // the newest finite estimate
  bool have_view_ = false;
  vehicle_ports::NodesSample sample_{};
};

}  // namespace hitch::reference
