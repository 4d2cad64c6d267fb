#include "lookahead/analysis/spectral.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::kEps;

// A real matrix with eigenvalues -0.5 +- 2i and -3 (block diagonal, rotated).
Matrix KnownSpectrum() {
  Matrix D(3, 3);
  D << -0.5, 2.0, 0.0, -2.0, -0.5, 0.0, 0.0, 0.0, -3.0;
  Matrix Q(3, 3);
  const double c = std::cos(0.3), s = std::sin(0.3);
  Q << c, -s, 0, s, c, 0, 0, 0, 1;
  return Q * D * Q.transpose();
}

TEST(SpectralTest, SpectralRadiusAndAbscissaOfAKnownSpectrum) {
  const Matrix M = KnownSpectrum();
  // Eigenvalues of a well-conditioned 3x3 matrix: a few eps of |M| ~ 3.
  EXPECT_NEAR(SpectralRadius(M), 3.0, 16 * kEps * 3.0);
  const ComplexVector lambda = Eigenvalues(M);
  EXPECT_NEAR(lambda.real().maxCoeff(), -0.5, 16 * kEps * 3.0);
}

TEST(SpectralTest, LoopRadiusIsTheRadiusOfTheStepJacobian) {
  // Spectral mapping: rho(R(dt J)) = max |R(dt lambda)|.
  const Matrix J = KnownSpectrum();
  for (const LoopScheme scheme : {LoopScheme::kEuler, LoopScheme::kRungeKutta4}) {
    for (const double dt : {0.01, 0.3, 0.9}) {
      const LoopDiscretization loop{scheme, dt};
      const double direct = SpectralRadius(DiscreteStepJacobian(loop, J));
      // Both from eigenvalues of matrices of size ~ 1: a few tens of eps.
      EXPECT_NEAR(LoopSpectralRadius(loop, Eigenvalues(J)), direct, 64 * kEps)
          << LoopSchemeName(scheme) << " dt = " << dt;
      EXPECT_NEAR(StabilityIndicator(loop, Eigenvalues(J)), direct - 1.0, 64 * kEps);
    }
  }
}

TEST(SpectralTest, IndicatorIsAccurateNearOne) {
  // Euler with dt lambda = i y: |1 + iy| - 1 = sqrt(1 + y^2) - 1 = y^2 / 2 - y^4 / 8 + ...
  ComplexVector lambda(1);
  lambda(0) = std::complex<double>(0.0, 1.0);
  const double dt = 1e-6;
  const double expected = dt * dt / 2.0 - std::pow(dt, 4) / 8.0;
  // rho - 1 ~ 5e-13 is resolved to a few eps relative (forming 1 + z first would leave only
  // eps / 5e-13 ~ 4e-4 relative).
  EXPECT_NEAR(StabilityIndicator({LoopScheme::kEuler, dt}, lambda), expected, 8 * kEps * expected);
  EXPECT_NEAR(GrowthRatePerUnitTime({LoopScheme::kEuler, dt}, lambda), std::log1p(expected) / dt,
              8 * kEps * expected / dt);
  EXPECT_EQ(StabilityIndicator({LoopScheme::kContinuous, dt}, lambda), 0.0);
}

TEST(SpectralTest, RejectsBadInput) {
  EXPECT_THROW(Eigenvalues(Matrix::Zero(2, 3)), std::invalid_argument);
  EXPECT_THROW(Eigenvalues(Matrix::Constant(2, 2, std::nan(""))), std::invalid_argument);
  EXPECT_THROW(LoopSpectralRadius({LoopScheme::kEuler, 0.1}, ComplexVector(0)),
               std::invalid_argument);
  EXPECT_THROW(StabilityIndicator({LoopScheme::kEuler, -0.1}, ComplexVector::Ones(1)),
               std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
