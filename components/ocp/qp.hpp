#pragma once
// The structured QP that one Gauss-Newton step of an optimal control problem produces, and
// the interface its solvers implement. Dimensions are template parameters (they are known
// per problem); the horizon N is chosen at construction, after which nothing allocates.
//
//   min  sum_{k=0}^{N} 0.5 x_k'Q_k x_k + u_k'S_k x_k + 0.5 u_k'R_k u_k + q_k'x_k + r_k'u_k
//        + sum_{k} soft-bound penalties
//   s.t. x_{k+1} = A_k x_k + B_k u_k + b_k,           k = 0..N-1
//        lbu_k <= u_k <= ubu_k                        (hard), k = 0..N-1
//        lbx_k - sl_k <= x_k <= ubx_k + su_k, sl, su >= 0   (soft), k = 0..N
//        x_0 = initial_state if initial_state_fixed, else x_0 is free (its prior is in Q_0, q_0)
//
// Stage N has no input: its R, S, r, B, A, b and input bounds are ignored.
// A bound of magnitude >= kInfinity (or +-inf) is absent.
// Soft-bound penalty per violated side: slack_linear * s + 0.5 * slack_quadratic * s^2.
#include <Eigen/Core>

#include <vector>

#include "components/ocp/solve_status.hpp"

namespace hitch::ocp {

inline constexpr double kInfinity = 1e20;

template <int NX, int NU>
struct QpStage {
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;

  Eigen::Matrix<double, NX, NX> Q = Eigen::Matrix<double, NX, NX>::Zero();
  Eigen::Matrix<double, NU, NU> R = Eigen::Matrix<double, NU, NU>::Zero();
  Eigen::Matrix<double, NU, NX> S = Eigen::Matrix<double, NU, NX>::Zero();
  VecX q = VecX::Zero();
  VecU r = VecU::Zero();

  Eigen::Matrix<double, NX, NX> A = Eigen::Matrix<double, NX, NX>::Identity();
  Eigen::Matrix<double, NX, NU> B = Eigen::Matrix<double, NX, NU>::Zero();
  VecX b = VecX::Zero();

  VecU lbu = VecU::Constant(-kInfinity);
  VecU ubu = VecU::Constant(kInfinity);

  VecX lbx = VecX::Constant(-kInfinity);
  VecX ubx = VecX::Constant(kInfinity);
  VecX slack_linear = VecX::Constant(1e2);
  VecX slack_quadratic = VecX::Constant(1e4);
};

template <int NX, int NU>
struct OcpQp {
  using Stage = QpStage<NX, NU>;
  using VecX = typename Stage::VecX;

  explicit OcpQp(int horizon) : stages(static_cast<std::size_t>(horizon) + 1) {}
  int horizon() const noexcept { return static_cast<int>(stages.size()) - 1; }

  std::vector<Stage> stages;  // k = 0..N
  bool initial_state_fixed = true;
  VecX initial_state = VecX::Zero();
};

template <int NX, int NU>
struct QpSolution {
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;

  explicit QpSolution(int horizon)
      : x(static_cast<std::size_t>(horizon) + 1, VecX::Zero()),
        u(static_cast<std::size_t>(horizon) + 1, VecU::Zero()),
        pi(static_cast<std::size_t>(horizon), VecX::Zero()),
        lam_lbu(static_cast<std::size_t>(horizon) + 1, VecU::Zero()),
        lam_ubu(static_cast<std::size_t>(horizon) + 1, VecU::Zero()),
        lam_lbx(static_cast<std::size_t>(horizon) + 1, VecX::Zero()),
        lam_ubx(static_cast<std::size_t>(horizon) + 1, VecX::Zero()),
        slack_lower(static_cast<std::size_t>(horizon) + 1, VecX::Zero()),
        slack_upper(static_cast<std::size_t>(horizon) + 1, VecX::Zero()) {}

  std::vector<VecX> x;        // k = 0..N
  std::vector<VecU> u;        // k = 0..N-1 (u[N] unused, kept zero)
  std::vector<VecX> pi;       // multiplier of x_{k+1} = A x_k + B u_k + b, k = 0..N-1
  std::vector<VecU> lam_lbu, lam_ubu;    // input-bound multipliers (>= 0)
  std::vector<VecX> lam_lbx, lam_ubx;    // soft state-bound multipliers (>= 0)
  std::vector<VecX> slack_lower, slack_upper;
  double objective = 0.0;     // including the soft-bound penalties
  int iterations = 0;
  double kkt_residual = 0.0;  // max-norm of the stationarity, dynamics and complementarity residuals
  SolveStatus status = SolveStatus::kSuccess;
};

// A QP backend. solve() never allocates and never throws; it may warm-start from the
// contents of `solution` when the backend supports it. On any status other than success the
// solution holds the best iterate found (never garbage); on kNonFiniteInput it is untouched.
template <int NX, int NU>
class QpSolver {
 public:
  virtual ~QpSolver() = default;
  virtual SolveStatus solve(const OcpQp<NX, NU>& qp, QpSolution<NX, NU>& solution,
                            const SolveBudget& budget) noexcept = 0;
};

}  // namespace hitch::ocp
