// The structured Q + A'PA of the Riccati recursion against the dense product.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <array>
#include <cstdlib>
#include <limits>

#include "components/ocp/transition_structure.hpp"

namespace hitch::ocp {
namespace {

template <int N>
Eigen::Matrix<double, N, N> random_symmetric(unsigned seed) {
  std::srand(seed);
  const Eigen::Matrix<double, N, N> a = Eigen::Matrix<double, N, N>::Random();
  return a * a.transpose();
}

// The identity with random entries in `columns` (the yaw columns of a kinematic model).
template <int N>
Eigen::Matrix<double, N, N> identity_plus(std::initializer_list<int> columns, unsigned seed) {
  std::srand(seed);
  Eigen::Matrix<double, N, N> a = Eigen::Matrix<double, N, N>::Identity();
  for (int j : columns) a.col(j) += Eigen::Matrix<double, N, 1>::Random();
  return a;
}

// Q + A'PA with P held in R >= N rows (the recursion pads its columns to whole SIMD
// registers), against the dense product; the padding rows of the result are left untouched.
template <int N, int R = N>
void expect_congruence_like_dense(const Eigen::Matrix<double, N, N>& a, unsigned seed, bool structured,
                                  int listed) {
  const Eigen::Matrix<double, N, N> p = random_symmetric<N>(seed);
  const Eigen::Matrix<double, N, N> q = random_symmetric<N>(seed + 1);
  Eigen::Matrix<double, R, N> padded_p = Eigen::Matrix<double, R, N>::Zero();
  padded_p.template topRows<N>() = p;
  TransitionStructure<N> structure;
  structure.analyse(a);
  EXPECT_EQ(structure.structured(), structured);
  EXPECT_EQ(structure.column_count(), listed);
  constexpr double kUntouched = 7.0;
  Eigen::Matrix<double, R, N> out = Eigen::Matrix<double, R, N>::Constant(kUntouched);
  std::array<Eigen::Matrix<double, R, 1>, N> p_a;
  structure.congruence(a, padded_p, q, out, p_a);
  const Eigen::Matrix<double, N, N> expected = q + a.transpose() * p * a;
  EXPECT_LE((out.template topRows<N>() - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
  if constexpr (R > N) {
    EXPECT_TRUE((out.template bottomRows<R - N>().array() == kUntouched).all());
  }
  if (structured) {
    for (int c = 0; c < structure.column_count(); ++c) {
      const int j = structure.column(c);
      EXPECT_LE((p_a[static_cast<std::size_t>(c)].template head<N>() - p * a.col(j)).cwiseAbs().maxCoeff(), 1e-12);
      if constexpr (R > N) {
        EXPECT_TRUE((p_a[static_cast<std::size_t>(c)].template tail<R - N>().array() == 0.0).all());
      }
    }
  }
}

TEST(TransitionStructureTest, TwoBodyYawColumnsAreListedAndTheCongruenceMatchesTheDenseOne) {
  const Eigen::Matrix<double, 6, 6> a = identity_plus<6>({2, 5}, 3);
  expect_congruence_like_dense<6>(a, 11, true, 2);
  expect_congruence_like_dense<6, 8>(a, 11, true, 2);
  TransitionStructure<6> structure;
  structure.analyse(a);
  EXPECT_EQ(structure.column(0), 2);
  EXPECT_EQ(structure.column(1), 5);
}

TEST(TransitionStructureTest, EstimatorColumnsAndTheIdentityItself) {
  expect_congruence_like_dense<9>(identity_plus<9>({2, 5, 6, 7, 8}, 5), 13, true, 5);
  expect_congruence_like_dense<9, 12>(identity_plus<9>({2, 5, 6, 7, 8}, 5), 13, true, 5);
  expect_congruence_like_dense<9>(Eigen::Matrix<double, 9, 9>::Identity(), 17, true, 0);
}

TEST(TransitionStructureTest, DenseMatricesAndSmallModelsUseTheDenseProducts) {
  std::srand(7);
  expect_congruence_like_dense<6>(Eigen::Matrix<double, 6, 6>::Random(), 19, false, 6);
  expect_congruence_like_dense<6>(identity_plus<6>({0, 1, 2, 3}, 23), 29, false, 4);
  // Below six states the analysis is skipped: everything is dense.
  expect_congruence_like_dense<3>(identity_plus<3>({2}, 31), 37, false, 3);
  expect_congruence_like_dense<3, 4>(identity_plus<3>({2}, 31), 37, false, 3);
  expect_congruence_like_dense<6, 8>(Eigen::Matrix<double, 6, 6>::Random(), 19, false, 6);
}

TEST(TransitionStructureTest, ANonFiniteColumnIsListedSoThatItReachesTheProduct) {
  Eigen::Matrix<double, 6, 6> a = identity_plus<6>({2}, 41);
  a(0, 4) = std::numeric_limits<double>::quiet_NaN();
  a(1, 0) = std::numeric_limits<double>::infinity();
  TransitionStructure<6> structure;
  structure.analyse(a);
  ASSERT_EQ(structure.column_count(), 3);
  EXPECT_EQ(structure.column(0), 0);
  EXPECT_EQ(structure.column(1), 2);
  EXPECT_EQ(structure.column(2), 4);
  Eigen::Matrix<double, 6, 6> out;
  std::array<Eigen::Matrix<double, 6, 1>, 6> p_a;
  structure.congruence(a, random_symmetric<6>(43), Eigen::Matrix<double, 6, 6>::Zero(), out, p_a);
  EXPECT_FALSE(out.allFinite());
}

}  // namespace
}  // namespace hitch::ocp
