#pragma once
// A straight-line tracking scenario for the NMPC tests: the line y = 0 along +x, both bodies
// starting 1 m off it and 20 deg off its heading, nominal parameters (v 1, mu 0.9, kappa 0.85,
// eta 0.9, beta 0), and the nominal model (RK4, 4 substeps per sample) as the plant.
#include <numbers>

#include "components/model/tractor_trailer_model.hpp"
#include "components/nmpc/nmpc_config.hpp"
#include "components/ocp/rk4.hpp"

namespace hitch::nmpc::testing {

using FullState = model::TractorTrailerModel::State;

inline NodeSignals nominal_signals() {
  NodeSignals s;
  s.speed_mps = 1.0;
  s.hitch_angle_rad = 0.0;
  s.longitudinal_slip = 0.9;
  s.tractor_side_slip = 0.85;
  s.trailer_side_slip = 0.9;
  return s;
}

inline FullState offset_start() {
  FullState x;
  x << 0.0, 1.0, 20.0 * kDegree, -2.0, 1.0, 20.0 * kDegree;
  return x;
}

// Node k's reference: each body's projection on the line, advanced by mu v dt per node.
inline NodeReference line_reference(const FullState& x, int k, double interval_s) {
  const auto s = nominal_signals();
  const double ahead_m = s.longitudinal_slip * s.speed_mps * interval_s * k;
  NodeReference r;
  r.tractor_x_m = x(0) + ahead_m;
  r.trailer_x_m = x(3) + ahead_m;
  return r;
}

template <class Controller>
void set_line_references(Controller& controller, const FullState& x) {
  for (int k = 0; k <= controller.horizon(); ++k) {
    controller.set_node(k, line_reference(x, k, controller.config().interval_s), nominal_signals());
  }
}

class NominalPlant {
 public:
  explicit NominalPlant(double interval_s) : rk4_(model::TractorTrailerModel(), interval_s, 4) {}
  FullState step(const FullState& x, double tractor_steer_rad, double trailer_steer_rad) const {
    const auto s = nominal_signals();
    model::TractorTrailerModel::Parameters p;
    p << s.speed_mps, s.hitch_angle_rad, s.longitudinal_slip, s.tractor_side_slip, s.trailer_side_slip;
    return rk4_.step(x, model::TractorTrailerModel::Input(tractor_steer_rad, trailer_steer_rad), p);
  }

 private:
  ocp::Rk4Integrator<model::TractorTrailerModel> rk4_;
};

}  // namespace hitch::nmpc::testing
