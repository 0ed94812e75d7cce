#pragma once
// The structure of a stage's state transition matrix A that the Riccati recursion exploits:
// the columns of A that differ from the identity's. The discretized kinematic models of
// eq. (1) move positions by functions of the yaws only, so A = I + (the yaw columns, and the
// slips' in the estimator): 2 of 6 columns for the two-body models, 1 of 3 for one body, 5 of
// 9 for the estimator (used from 6 states up). With c the listed columns and P symmetric, A'PA is P except its rows
// and columns in c: column m is P A_m, the block c x c is A_i'P A_m. That is |c| products
// P A_m instead of the two NX x NX x NX products of the dense form; the values are those of
// the dense form with the exact zeros and ones left out (they differ by rounding only).
// With more than about half the columns listed the dense products are used, whose unrolled
// loops beat the indexed ones. The matrix-vector products stay dense: at these sizes the
// vectorized dense product costs fewer instructions than the indexed columns.
#include <Eigen/Core>

#include <array>

namespace hitch::ocp {

template <int NX>
class TransitionStructure {
 public:
  using VecX = Eigen::Matrix<double, NX, 1>;
  using MatXX = Eigen::Matrix<double, NX, NX>;
  // Below this the dense products are a few vector instructions each and the analysis costs
  // more than it saves (the one-body models, 3 x 3: measured 3 % more instructions per sample).
  static constexpr int kMinStructuredStates = 6;

  // Lists the columns of `a` that are not exactly the identity's (a non-finite column is
  // listed). A column's sum of magnitudes is zero exactly when every entry is; the sums
  // vectorize where a comparison per entry does not.
  void analyse(const MatXX& a) noexcept {
    if constexpr (NX < kMinStructuredStates) {
      return;  // dense: count_ = NX, structured_ = false
    }
    count_ = 0;
    const Eigen::Matrix<double, 1, NX> off_identity = (a - MatXX::Identity()).cwiseAbs().colwise().sum();
    for (int j = 0; j < NX; ++j) {
      if (off_identity(j) != 0.0) columns_[static_cast<std::size_t>(count_++)] = j;
    }
    structured_ = 2 * count_ <= NX + 1;
  }

  bool structured() const noexcept { return structured_; }
  int column_count() const noexcept { return count_; }

  // out = Q + A'PA for a symmetric P held in the first NX rows of an R x NX matrix (R >= NX:
  // the rows past NX pad the columns to whole SIMD registers; they are zero in P and left as
  // they are in out). In the structured form p_a[c] = P A_j for the c-th listed column j (the
  // columns of PA that are not P's), for the caller's A'PB. The entries of the listed rows and
  // columns are not symmetric to the last bit (A_i'P A_m and A_m'P A_i round differently): the
  // caller mirrors one triangle.
  template <int R>
  void congruence(const MatXX& a, const Eigen::Matrix<double, R, NX>& p, const MatXX& q,
                  Eigen::Matrix<double, R, NX>& out, std::array<Eigen::Matrix<double, R, 1>, NX>& p_a) const noexcept {
    static_assert(R >= NX);
    if (!structured_) {
      Eigen::Matrix<double, R, NX> pa;
      pa.noalias() = p.lazyProduct(a);
      out.template topRows<NX>() = q;
      out.template topRows<NX>().noalias() += a.transpose().lazyProduct(pa.template topRows<NX>());
      return;
    }
    out.template topRows<NX>() = p.template topRows<NX>() + q;
    for (int c = 0; c < count_; ++c) {
      const int j = column(c);
      Eigen::Matrix<double, R, 1>& pa = p_a[static_cast<std::size_t>(c)];
      pa.noalias() = p.lazyProduct(a.col(j));
      out.col(j).template head<NX>() = q.col(j) + pa.template head<NX>();
      out.row(j).template head<NX>() = q.row(j) + pa.template head<NX>().transpose();
    }
    for (int c = 0; c < count_; ++c) {
      for (int d = 0; d < count_; ++d) {
        out(column(c), column(d)) =
            q(column(c), column(d)) + a.col(column(c)).dot(p_a[static_cast<std::size_t>(d)].template head<NX>());
      }
    }
  }

  // The c-th listed column (c < column_count()).
  int column(int c) const noexcept { return columns_[static_cast<std::size_t>(c)]; }

 private:
  std::array<int, NX> columns_{};
  int count_ = NX;
  bool structured_ = false;
};

}  // namespace hitch::ocp
