// The fixed-size Cholesky of the Riccati recursion against Eigen's LLT.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cstdlib>
#include <limits>

#include "components/ocp/small_cholesky.hpp"

namespace hitch::ocp {
namespace {

template <int N>
Eigen::Matrix<double, N, N> random_spd(unsigned seed) {
  std::srand(seed);
  const Eigen::Matrix<double, N, N> a = Eigen::Matrix<double, N, N>::Random();
  return a * a.transpose() + 0.1 * Eigen::Matrix<double, N, N>::Identity();
}

template <int N, int C>
void expect_solves_like_eigen(unsigned seed) {
  const Eigen::Matrix<double, N, N> m = random_spd<N>(seed);
  const Eigen::Matrix<double, N, C> b = Eigen::Matrix<double, N, C>::Random();
  SmallCholesky<N> cholesky;
  ASSERT_TRUE(cholesky.compute(m));
  Eigen::Matrix<double, N, C> x = b;
  cholesky.solve_in_place(x);
  const Eigen::Matrix<double, N, C> expected = m.llt().solve(b);
  EXPECT_LT((x - expected).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + expected.cwiseAbs().maxCoeff()));
  // The halves: L^{-1} b, then L^{-T}, is the same solve; and L^{-1} b has the norm b' M^{-1} b.
  Eigen::Matrix<double, N, C> half = b;
  cholesky.solve_lower_in_place(half);
  EXPECT_NEAR(half.squaredNorm(), (b.transpose() * expected).trace(), 1e-9 * (1.0 + half.squaredNorm()));
  cholesky.solve_upper_in_place(half);
  EXPECT_LT((half - expected).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + expected.cwiseAbs().maxCoeff()));
}

// The right-hand forms on a matrix with R rows (the recursion's transposed gains): B L^{-T}
// is the transpose of L^{-1} B', and B L^{-T} L^{-1} = B M^{-1}.
template <int N, int R>
void expect_right_solves_like_eigen(unsigned seed) {
  const Eigen::Matrix<double, N, N> m = random_spd<N>(seed);
  const Eigen::Matrix<double, R, N> b = Eigen::Matrix<double, R, N>::Random();
  SmallCholesky<N> cholesky;
  ASSERT_TRUE(cholesky.compute(m));
  Eigen::Matrix<double, N, R> left = b.transpose();
  cholesky.solve_lower_in_place(left);
  Eigen::Matrix<double, R, N> right = b;
  cholesky.solve_lower_transposed_right_in_place(right);
  EXPECT_LT((right - left.transpose()).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + left.cwiseAbs().maxCoeff()));
  cholesky.solve_upper_transposed_right_in_place(right);
  const Eigen::Matrix<double, R, N> expected = m.llt().solve(b.transpose()).transpose();
  EXPECT_LT((right - expected).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + expected.cwiseAbs().maxCoeff()));
}

TEST(SmallCholeskyTest, RightHandSolvesMatchTheTransposedLeftHandOnes) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    expect_right_solves_like_eigen<1, 4>(seed);
    expect_right_solves_like_eigen<1, 8>(seed);
    expect_right_solves_like_eigen<2, 8>(seed);
    expect_right_solves_like_eigen<2, 12>(seed);
    expect_right_solves_like_eigen<3, 6>(seed);
  }
}

TEST(SmallCholeskyTest, SolvesLikeEigensLltForEverySizeTheRecursionUses) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    expect_solves_like_eigen<1, 1>(seed);
    expect_solves_like_eigen<1, 6>(seed);
    expect_solves_like_eigen<2, 6>(seed);
    expect_solves_like_eigen<2, 1>(seed);
    expect_solves_like_eigen<3, 1>(seed);
    expect_solves_like_eigen<6, 1>(seed);
    expect_solves_like_eigen<9, 1>(seed);
  }
}

TEST(SmallCholeskyTest, RejectsIndefiniteSingularAndNonFiniteMatrices) {
  SmallCholesky<2> cholesky;
  Eigen::Matrix2d indefinite;
  indefinite << 1.0, 2.0, 2.0, 1.0;
  EXPECT_FALSE(cholesky.compute(indefinite));
  EXPECT_FALSE(cholesky.compute(Eigen::Matrix2d::Zero()));
  Eigen::Matrix2d not_finite = Eigen::Matrix2d::Identity();
  not_finite(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(cholesky.compute(not_finite));
  not_finite(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(cholesky.compute(not_finite));
  EXPECT_TRUE(cholesky.compute(Eigen::Matrix2d::Identity()));
}

}  // namespace
}  // namespace hitch::ocp
