#pragma once
// The paper's four NMPC problems as OCP definitions (components/ocp/ocp_settings.hpp): the
// model view, the outputs (every state and input: y = [x; u], y_N = x), the weights, the bounds
// and how a node's domain data become parameters and references.
//   CentralizedProblem         CeNMPC: both inputs, J1 + J2, nx 6, nu 2
//   CooperativeTractorProblem  cDiNMPC (eq. 8): delta_t, rho1 J1 + rho2 J2, trailer's u2* held, nx 6, nu 1
//   TrailerProblem             iDiNMPC (eq. 10) and decentralized trailer: delta_i, J2, delta_t held, nx 3, nu 1
//   TractorProblem             decentralized tractor: delta_t, J1, nx 3, nu 1
// J2's R-term on the held u2* (eq. 8) is a constant and is left out of the cooperative cost.
#include <Eigen/Core>

#include "components/model/subsystem_models.hpp"
#include "components/model/tractor_trailer_model.hpp"
#include "components/nmpc/nmpc_config.hpp"
#include "components/ocp/ocp_settings.hpp"

namespace hitch::nmpc {

// y = [x; u] and y_N = x: the paper's costs are on states and inputs directly.
template <class ModelView>
struct StateAndInputOutputs {
  using Model = ModelView;
  static constexpr int NX = Model::kStates;
  static constexpr int NU = Model::kInputs;
  static constexpr int kStageOutputs = NX + NU;
  static constexpr int kTerminalOutputs = NX;
  using StageOutput = Eigen::Matrix<double, kStageOutputs, 1>;
  using TerminalOutput = Eigen::Matrix<double, kTerminalOutputs, 1>;

  static void stage_output(const typename Model::State& x, const typename Model::Input& u,
                           const typename Model::Parameters&, StageOutput& y,
                           Eigen::Matrix<double, kStageOutputs, NX>& y_x,
                           Eigen::Matrix<double, kStageOutputs, NU>& y_u) noexcept {
    y << x, u;
    y_x.setZero();
    y_x.template topRows<NX>().setIdentity();
    y_u.setZero();
    y_u.template bottomRows<NU>().setIdentity();
  }
  static void terminal_output(const typename Model::State& x, const typename Model::Parameters&,
                              TerminalOutput& y, Eigen::Matrix<double, NX, NX>& y_x) noexcept {
    y = x;
    y_x.setIdentity();
  }
};

// The common parameters (v, beta, mu, kappa, eta) of a node.
inline model::CommonParameters common_parameters(const NodeSignals& s) noexcept {
  model::CommonParameters p;
  p << s.speed_mps, s.hitch_angle_rad, s.longitudinal_slip, s.tractor_side_slip, s.trailer_side_slip;
  return p;
}

// The (x, y, yaw) reference of one body at a node, and the weights on one body's pose.
inline Eigen::Vector3d tractor_pose(const NodeReference& r) noexcept {
  return {r.tractor_x_m, r.tractor_y_m, r.tractor_yaw_rad};
}
inline Eigen::Vector3d trailer_pose(const NodeReference& r) noexcept {
  return {r.trailer_x_m, r.trailer_y_m, r.trailer_yaw_rad};
}
inline Eigen::Vector3d pose_weight(const NmpcConfig& c) noexcept {
  return {c.position_weight, c.position_weight, c.yaw_weight};
}
inline Eigen::Vector3d terminal_pose_weight(const NmpcConfig& c) noexcept {
  return {c.terminal_position_weight, c.terminal_position_weight, c.terminal_yaw_weight};
}

template <class Problem>
ocp::OcpSettings<Problem> base_settings(const NmpcConfig& c) {
  ocp::OcpSettings<Problem> s;
  s.horizon = c.intervals;
  s.interval_s = c.interval_s;
  s.integrator_substeps = c.integrator_substeps;
  return s;
}

// The two problems on the whole vehicle (nx 6): both poses are tracked, y_N = both poses.
template <class ModelView>
struct WholeVehicleOutputs : StateAndInputOutputs<ModelView> {
  using typename StateAndInputOutputs<ModelView>::TerminalOutput;
  static TerminalOutput terminal_reference(const NodeReference& r) noexcept {
    TerminalOutput y;
    y << tractor_pose(r), trailer_pose(r);
    return y;
  }
};

struct CentralizedProblem : WholeVehicleOutputs<model::TractorTrailerModel> {
  static constexpr bool kHoldsPartnerInput = false;
  static Model::Parameters parameters(const NodeSignals& s, double) noexcept { return common_parameters(s); }
  static StageOutput stage_reference(const NodeReference& r, const MeasuredSteering& m) noexcept {
    StageOutput y;
    y << tractor_pose(r), trailer_pose(r), m.tractor_rad, m.trailer_rad;
    return y;
  }
  static ocp::OcpSettings<CentralizedProblem> settings(const NmpcConfig& c) {
    auto s = base_settings<CentralizedProblem>(c);
    s.stage_weight << pose_weight(c), pose_weight(c), c.input_weight, c.input_weight;
    s.terminal_weight << terminal_pose_weight(c), terminal_pose_weight(c);
    s.input_upper << c.tractor_steer_limit_rad, c.trailer_steer_limit_rad;
    s.input_lower = -s.input_upper;
    return s;
  }
};

struct CooperativeTractorProblem : WholeVehicleOutputs<model::TractorInputModel> {
  static constexpr bool kHoldsPartnerInput = true;  // the trailer's predicted delta_i
  static Model::Parameters parameters(const NodeSignals& s, double held_trailer_steer_rad) noexcept {
    Model::Parameters p;
    p << common_parameters(s), held_trailer_steer_rad;
    return p;
  }
  static StageOutput stage_reference(const NodeReference& r, const MeasuredSteering& m) noexcept {
    StageOutput y;
    y << tractor_pose(r), trailer_pose(r), m.tractor_rad;
    return y;
  }
  static ocp::OcpSettings<CooperativeTractorProblem> settings(const NmpcConfig& c) {
    auto s = base_settings<CooperativeTractorProblem>(c);
    const double rho1 = c.tractor_cost_share;
    const double rho2 = c.trailer_cost_share;
    s.stage_weight << rho1 * pose_weight(c), rho2 * pose_weight(c), rho1 * c.input_weight;
    s.terminal_weight << rho1 * terminal_pose_weight(c), rho2 * terminal_pose_weight(c);
    s.input_upper << c.tractor_steer_limit_rad;
    s.input_lower = -s.input_upper;
    return s;
  }
};

// The two problems on one body (nx 3, nu 1): that body's pose and steering. Body supplies
// pose(reference), steering(measured) and steer_limit(config).
template <class Self, class ModelView, class Body>
struct OneBodyProblem : StateAndInputOutputs<ModelView> {
  using Base = StateAndInputOutputs<ModelView>;
  using typename Base::StageOutput;
  using typename Base::TerminalOutput;
  static StageOutput stage_reference(const NodeReference& r, const MeasuredSteering& m) noexcept {
    StageOutput y;
    y << Body::pose(r), Body::steering(m);
    return y;
  }
  static TerminalOutput terminal_reference(const NodeReference& r) noexcept { return Body::pose(r); }
  static ocp::OcpSettings<Self> settings(const NmpcConfig& c) {
    auto s = base_settings<Self>(c);
    s.stage_weight << pose_weight(c), c.input_weight;
    s.terminal_weight = terminal_pose_weight(c);
    s.input_upper << Body::steer_limit(c);
    s.input_lower = -s.input_upper;
    return s;
  }
};

struct TrailerBody {
  static Eigen::Vector3d pose(const NodeReference& r) noexcept { return trailer_pose(r); }
  static double steering(const MeasuredSteering& m) noexcept { return m.trailer_rad; }
  static double steer_limit(const NmpcConfig& c) noexcept { return c.trailer_steer_limit_rad; }
};
struct TractorBody {
  static Eigen::Vector3d pose(const NodeReference& r) noexcept { return tractor_pose(r); }
  static double steering(const MeasuredSteering& m) noexcept { return m.tractor_rad; }
  static double steer_limit(const NmpcConfig& c) noexcept { return c.tractor_steer_limit_rad; }
};

struct TrailerProblem : OneBodyProblem<TrailerProblem, model::TrailerModel, TrailerBody> {
  static constexpr bool kHoldsPartnerInput = true;  // the tractor's delta_t (plan or measurement)
  static Model::Parameters parameters(const NodeSignals& s, double held_tractor_steer_rad) noexcept {
    Model::Parameters p;
    p << common_parameters(s), held_tractor_steer_rad;
    return p;
  }
};

struct TractorProblem : OneBodyProblem<TractorProblem, model::TractorModel, TractorBody> {
  static constexpr bool kHoldsPartnerInput = false;
  static Model::Parameters parameters(const NodeSignals& s, double) noexcept { return common_parameters(s); }
};

}  // namespace hitch::nmpc
