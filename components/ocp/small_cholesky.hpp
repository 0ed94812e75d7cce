#pragma once
// Cholesky factorization and solves for the small fixed-size blocks of the Riccati recursion
// (nu x nu, at most nx x nx). Written out because Eigen's LLT::solve goes through its
// general triangular-solve kernels (packing, dynamic loops) even for 1x1 and 2x2 blocks, which
// cost more than the rest of a Riccati stage. Loops have compile-time bounds: the compiler
// unrolls them.
#include <Eigen/Core>

#include <cmath>

namespace hitch::ocp {

template <int N>
class SmallCholesky {
 public:
  using Matrix = Eigen::Matrix<double, N, N>;

  // Factorizes M = L L' (lower triangle of M read). False unless every pivot is positive and
  // finite (M not positive definite enough); the factor is then unusable.
  bool compute(const Matrix& m) noexcept {
    for (int j = 0; j < N; ++j) {
      double pivot = m(j, j);
      for (int k = 0; k < j; ++k) pivot -= lower_(j, k) * lower_(j, k);
      if (!(pivot > 0.0) || !std::isfinite(pivot)) return false;
      const double diagonal = std::sqrt(pivot);
      lower_(j, j) = diagonal;
      inverse_diagonal_(j) = 1.0 / diagonal;
      for (int i = j + 1; i < N; ++i) {
        double value = m(i, j);
        for (int k = 0; k < j; ++k) value -= lower_(i, k) * lower_(j, k);
        lower_(i, j) = value * inverse_diagonal_(j);
      }
    }
    return true;
  }

  // B <- L^{-1} B.
  template <int C>
  void solve_lower_in_place(Eigen::Matrix<double, N, C>& b) const noexcept {
    for (int i = 0; i < N; ++i) {
      for (int k = 0; k < i; ++k) b.row(i) -= lower_(i, k) * b.row(k);
      b.row(i) *= inverse_diagonal_(i);
    }
  }

  // B <- L^{-T} B.
  template <int C>
  void solve_upper_in_place(Eigen::Matrix<double, N, C>& b) const noexcept {
    for (int i = N - 1; i >= 0; --i) {
      for (int k = i + 1; k < N; ++k) b.row(i) -= lower_(k, i) * b.row(k);
      b.row(i) *= inverse_diagonal_(i);
    }
  }

  // B <- B L^{-T}, i.e. the transpose of L^{-1} B' (B's columns combined, so that a
  // column-major B with many rows is handled a column at a time).
  template <int R>
  void solve_lower_transposed_right_in_place(Eigen::Matrix<double, R, N>& b) const noexcept {
    for (int i = 0; i < N; ++i) {
      for (int k = 0; k < i; ++k) b.col(i) -= lower_(i, k) * b.col(k);
      b.col(i) *= inverse_diagonal_(i);
    }
  }

  // B <- B L^{-1}, i.e. the transpose of L^{-T} B'.
  template <int R>
  void solve_upper_transposed_right_in_place(Eigen::Matrix<double, R, N>& b) const noexcept {
    for (int i = N - 1; i >= 0; --i) {
      for (int k = i + 1; k < N; ++k) b.col(i) -= lower_(k, i) * b.col(k);
      b.col(i) *= inverse_diagonal_(i);
    }
  }

  // B <- M^{-1} B.
  template <int C>
  void solve_in_place(Eigen::Matrix<double, N, C>& b) const noexcept {
    solve_lower_in_place(b);
    solve_upper_in_place(b);
  }

 private:
  Matrix lower_ = Matrix::Identity();
  Eigen::Matrix<double, N, 1> inverse_diagonal_ = Eigen::Matrix<double, N, 1>::Ones();
};

}  // namespace hitch::ocp
