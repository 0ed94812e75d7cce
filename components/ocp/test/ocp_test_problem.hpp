#pragma once
// A centralized tracking problem for the OCP tests (the same as the paper's CeNMPC, defined
// here so the OCP layer is tested without the NMPC layer): y = [x; u], y_N = x.
#include <Eigen/Core>

#include <numbers>

#include "components/model/tractor_trailer_model.hpp"
#include "components/ocp/ocp_settings.hpp"

namespace hitch::ocp::testing {

struct TrackingProblem {
  using Model = model::TractorTrailerModel;
  static constexpr int kStageOutputs = 8;
  static constexpr int kTerminalOutputs = 6;
  static void stage_output(const Model::State& x, const Model::Input& u, const Model::Parameters&,
                           Eigen::Matrix<double, 8, 1>& y, Eigen::Matrix<double, 8, 6>& y_x,
                           Eigen::Matrix<double, 8, 2>& y_u) noexcept {
    y << x, u;
    y_x.setZero();
    y_x.topRows<6>().setIdentity();
    y_u.setZero();
    y_u.bottomRows<2>().setIdentity();
  }
  static void terminal_output(const Model::State& x, const Model::Parameters&, Eigen::Matrix<double, 6, 1>& y,
                              Eigen::Matrix<double, 6, 6>& y_x) noexcept {
    y = x;
    y_x.setIdentity();
  }
};

// The settings of /work/shared/bench/README.md (and the paper's weights).
inline OcpSettings<TrackingProblem> reference_settings() {
  OcpSettings<TrackingProblem> s;
  s.horizon = 15;
  s.interval_s = 0.2;
  s.stage_weight << 0.5, 0.5, 1e-6, 0.5, 0.5, 1e-6, 5, 5;
  s.terminal_weight << 5, 5, 1e-6, 5, 5, 1e-6;
  constexpr double deg = std::numbers::pi / 180.0;
  s.input_upper << 35 * deg, 25 * deg;
  s.input_lower = -s.input_upper;
  return s;
}

// v 1, beta 0, mu 0.9, kappa 0.85, eta 0.9.
inline Eigen::Matrix<double, 5, 1> reference_parameters() {
  Eigen::Matrix<double, 5, 1> p;
  p << 1.0, 0.0, 0.9, 0.85, 0.9;
  return p;
}

}  // namespace hitch::ocp::testing
