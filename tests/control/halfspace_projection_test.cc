// HalfspaceProjection: the closest point in an intersection of half-spaces against its known
// answers: the closed form for one half-space, the box clip for coordinate rows, and the KKT
// conditions (which characterise the unique optimum) on seeded random problems.

#include "lookahead/control/halfspace_projection.h"

#include <gtest/gtest.h>

#include <random>

namespace lookahead {
namespace {

TEST(HalfspaceProjectionTest, OneHalfspaceHasTheClosedForm) {
  Matrix A(1, 3);
  A << 1.0, -2.0, 0.5;
  const Vector b = Vector::Constant(1, 2.0);
  const Vector phi = (Vector(3) << 0.1, 0.4, -1.0).finished();
  HalfspaceProjection projection;
  Vector v;
  const HalfspaceProjectionResult result = projection.Solve(A, b, phi, v);
  ASSERT_TRUE(result.feasible);
  const Vector a = A.row(0).transpose();
  const Vector expected = phi + (b(0) - a.dot(phi)) / a.squaredNorm() * a;
  EXPECT_LE((v - expected).norm(), 1e-14);  // a few roundings of O(1) numbers
  EXPECT_EQ(result.active_count, 1);
}

TEST(HalfspaceProjectionTest, SatisfiedHalfspacesLeavePhiUnchanged) {
  Matrix A = Matrix::Identity(2, 2);
  const Vector b = Vector::Constant(2, -1.0);
  const Vector phi = (Vector(2) << 0.3, 0.0).finished();
  HalfspaceProjection projection;
  Vector v;
  EXPECT_EQ(projection.Solve(A, b, phi, v).active_count, 0);
  EXPECT_EQ(v, phi);
}

TEST(HalfspaceProjectionTest, CoordinateRowsGiveTheBoxClip) {
  // -1 <= v_i <= 2 as rows v_i >= -1 and -v_i >= -2.
  Matrix A(4, 2);
  A << 1, 0, -1, 0, 0, 1, 0, -1;
  const Vector b = (Vector(4) << -1, -2, -1, -2).finished();
  const Vector phi = (Vector(2) << 5.0, -3.0).finished();
  HalfspaceProjection projection;
  Vector v;
  ASSERT_TRUE(projection.Solve(A, b, phi, v).feasible);
  EXPECT_NEAR(v(0), 2.0, 1e-15);
  EXPECT_NEAR(v(1), -1.0, 1e-15);
}

TEST(HalfspaceProjectionTest, EmptyIntersectionIsReported) {
  Matrix A(2, 1);
  A << 1.0, -1.0;  // v >= 1 and -v >= 0
  const Vector b = (Vector(2) << 1.0, 0.0).finished();
  HalfspaceProjection projection;
  Vector v;
  EXPECT_FALSE(projection.Solve(A, b, Vector::Zero(1), v).feasible);
}

// KKT: v = phi + A^T mu, mu >= 0, A v >= b, mu_i (A v - b)_i = 0. Random rows (m <= k keeps
// the set non-empty), tolerances 1e-10: rounding of sums of a few O(1) terms, amplified by
// the Gram matrix's conditioning (random, at most about 1e3 here).
TEST(HalfspaceProjectionTest, RandomProblemsSatisfyTheKktConditions) {
  std::mt19937 generator(2020);
  std::normal_distribution<double> normal;
  HalfspaceProjection projection;
  for (int trial = 0; trial < 200; ++trial) {
    const int k = 2 + trial % 3;
    const int m = 1 + trial % k;
    Matrix A(m, k);
    Vector b(m), phi(k);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < k; ++j) A(i, j) = normal(generator);
      b(i) = normal(generator);
    }
    for (int j = 0; j < k; ++j) phi(j) = normal(generator);
    Vector v;
    const HalfspaceProjectionResult result = projection.Solve(A, b, phi, v);
    ASSERT_TRUE(result.feasible) << trial;
    const Vector& mu = projection.multipliers();
    const Vector slack = A * v - b;
    EXPECT_LE((v - phi - A.transpose() * mu).norm(), 1e-10) << trial;
    EXPECT_GE(mu.minCoeff(), 0.0) << trial;
    EXPECT_GE(slack.minCoeff(), -1e-10) << trial;
    EXPECT_LE(std::abs(mu.dot(slack)), 1e-10) << trial;
  }
}

}  // namespace
}  // namespace lookahead
