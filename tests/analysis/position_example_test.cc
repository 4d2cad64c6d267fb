// Tests of the position example's closed forms (paper Eqs. 28-31, Proposition 2) against the
// general LTI block exponential, eigenvalues of Phi_T, and a long-double series for D.

#include "lookahead/analysis/position_example.h"

#include <array>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lookahead/analysis/lti_closed_form.h"
#include "lookahead/analysis/spectral.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/expect_invalid_argument.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::ExpectInvalidArgument;
using test::kEps;

constexpr double kRamp = 2.0;  // r = 2 as in the paper's Fig. 2

// The relative condition number of e^x is |x|, and the block exponential's scaling and squaring
// adds a few eps per unit of |x| (squarings) on top of its Pade backward error: 8 (1 + |aT|) eps
// bounds the disagreement between the closed forms and the general route, entry by entry.
double ClosedFormTolerance(double a, double T) { return 8.0 * (1.0 + std::abs(a * T)) * kEps; }

// e^x - 1 - x from its Taylor series in long double (64-bit mantissa), summed term by term until
// the terms stop mattering; for |x| <= 3 the terms' absolute sum is at most 8 times the sum, so
// the reference carries ~ 1e-18 relative error, 200 times below double's eps.
long double ExpRemainderReference(long double x) {
  long double term = x * x / 2.0L;
  long double sum = 0.0L;
  for (int j = 3; j < 200; ++j) {
    sum += term;
    term *= x / static_cast<long double>(j);
    if (std::abs(term) < 1e-30L * std::abs(sum)) break;
  }
  return sum;
}

std::vector<double> LogSpacedPoints(double first, double last, int points) {
  std::vector<double> grid;
  for (int i = 0; i < points; ++i) {
    grid.push_back(first * std::pow(last / first, static_cast<double>(i) / (points - 1)));
  }
  return grid;
}

// Sign changes down the Routh column, with a zero counted as +0 (the epsilon method).
int SignChanges(const std::array<double, 4>& column) {
  int changes = 0;
  for (int i = 0; i + 1 < 4; ++i) {
    if (std::signbit(column[i]) != std::signbit(column[i + 1])) ++changes;
  }
  return changes;
}

TEST(PositionExample, Equations28And29AgreeWithPredictLti) {
  const double x1 = 0.7;
  const double x2 = -1.3;
  const double u = 0.9;
  Vector x(2);
  x << x1, x2;
  const Vector input = Vector::Constant(1, u);
  for (double a : {-1.0, 0.5, 2.0, -3.0}) {
    const LtiPlant plant = MakePositionWithDrag(a, kRamp);
    for (double T : {0.05, 0.1, 0.5, 1.0, 3.0, 10.0}) {
      const LtiPrediction prediction = PredictLti(plant, x, input, T);
      const double g = PositionExamplePrediction(a, T, kRamp, x1, x2, u);
      const double dg_du = PositionExampleInputDerivative(a, T);
      // g is a sum of terms of either sign: compare relative to the sum of their magnitudes.
      const double magnitude = std::abs(x1) + std::abs(std::expm1(a * T) / a * x2) +
                               std::abs(dg_du * u) + std::abs(kRamp * T);
      const double tolerance = ClosedFormTolerance(a, T);
      EXPECT_NEAR(g, prediction.g[0], tolerance * magnitude) << "a = " << a << ", T = " << T;
      EXPECT_NEAR(dg_du, prediction.dg_du(0, 0), tolerance * dg_du)
          << "a = " << a << ", T = " << T;
      // dg/du > 0 for every a != 0 (e^x - 1 - x > 0), the fact behind c0 > 0.
      EXPECT_GT(dg_du, 0.0);
    }
  }
}

TEST(PositionExample, PredictionTendsToTheDoubleIntegratorAsDragVanishes) {
  // a -> 0: g -> x1 + T x2 + T^2 u / 2 - r T, with an O(a T) relative correction.
  const double T = 1.7;
  for (double a : {1e-7, -1e-9}) {
    const double limit = 0.7 + T * -1.3 + T * T / 2.0 * 0.9 - kRamp * T;
    const double g = PositionExamplePrediction(a, T, kRamp, 0.7, -1.3, 0.9);
    // The first-order terms a T^2 x2 / 2 + a T^3 u / 6 bound the distance (times 2 for margin).
    const double first_order = std::abs(a) * (T * T / 2.0 * 1.3 + T * T * T / 6.0 * 0.9);
    EXPECT_NEAR(g, limit, 2.0 * first_order + 16.0 * kEps * 5.0) << "a = " << a;
    EXPECT_NEAR(PositionExampleInputDerivative(a, T), T * T / 2.0,
                2.0 * std::abs(a) * T * T * T / 6.0 + 4.0 * kEps)
        << "a = " << a;
  }
}

TEST(PositionExample, Equation30AgreesWithLtiClosedLoopMatrix) {
  for (double a : {-1.0, 0.5, 2.0, -3.0}) {
    const LtiPlant plant = MakePositionWithDrag(a, kRamp);
    for (double T : {0.05, 0.1, 0.5, 1.0, 3.0, 10.0}) {
      for (double alpha : {1.0, 2.0, 5.0, 20.0}) {
        const Matrix closed_form = PositionExampleClosedLoopMatrix(a, T, alpha);
        const Matrix general = LtiClosedLoopMatrix(plant, T, alpha);
        ASSERT_EQ(closed_form.rows(), 3);
        ASSERT_EQ(closed_form.cols(), 3);
        // Entry by entry, relative to each entry (the zero entries must match to the same
        // multiple of eps in absolute terms).
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) {
            EXPECT_NEAR(closed_form(i, j), general(i, j),
                        ClosedFormTolerance(a, T) * std::max(1e-300, std::abs(general(i, j))))
                << "a = " << a << ", T = " << T << ", alpha = " << alpha << ", entry (" << i
                << ", " << j << ")";
          }
        }
        // The last row is alpha times the alpha = 1 row (Eq. 30 scaled).
        const Matrix unscaled = PositionExampleClosedLoopMatrix(a, T, 1.0);
        EXPECT_EQ(closed_form(2, 2), -alpha);
        for (int j = 0; j < 3; ++j) {
          EXPECT_NEAR(closed_form(2, j), alpha * unscaled(2, j),
                      2.0 * kEps * std::abs(alpha * unscaled(2, j)));  // one rounding each
        }
      }
    }
  }
}

TEST(PositionExample, CharacteristicPolynomialMatchesEigenvaluesOfPhi) {
  for (double a : {-2.0, -1.0, 0.3, 0.5, 2.0, -3.0}) {
    const LtiPlant plant = MakePositionWithDrag(a, kRamp);
    for (double T : {0.05, 0.5, 1.0, 3.0, 10.0}) {
      for (double alpha : {1.0, 2.0, 5.0, 20.0}) {
        const std::array<double, 4> c = PositionExampleCharacteristicPolynomial(a, T, alpha);
        // Eigenvalues of the general route's Phi_T (not of the closed form's Eq. 30).
        const Matrix phi = LtiClosedLoopMatrix(plant, T, alpha);
        const Eigen::VectorXcd lambda = Eigenvalues(phi);
        ASSERT_EQ(lambda.size(), 3);
        // (z - l0)(z - l1)(z - l2) = z^3 - e1 z^2 + e2 z - e3.
        const std::complex<double> e1 = lambda[0] + lambda[1] + lambda[2];
        const std::complex<double> e2 =
            lambda[0] * lambda[1] + lambda[0] * lambda[2] + lambda[1] * lambda[2];
        const std::complex<double> e3 = lambda[0] * lambda[1] * lambda[2];
        // The eigenvalues are exact for a matrix within ~ eps |Phi| of Phi_T (backward stable
        // QR); the symmetric functions are the trace, principal 2x2 minors and determinant, so
        // they move by ~ eps |Phi|^j. 64 covers the dimension factors and the roundings of the
        // products above; ClosedFormTolerance covers Phi_T's own entries.
        const double norm = phi.cwiseAbs().rowwise().sum().maxCoeff();
        const double tolerance = 64.0 * kEps + ClosedFormTolerance(a, T);
        EXPECT_DOUBLE_EQ(c[0], 1.0);
        EXPECT_NEAR(c[1], -e1.real(), tolerance * norm)
            << "a = " << a << ", T = " << T << ", alpha = " << alpha;
        EXPECT_NEAR(c[2], e2.real(), tolerance * norm * norm)
            << "a = " << a << ", T = " << T << ", alpha = " << alpha;
        EXPECT_NEAR(c[3], -e3.real(), tolerance * norm * norm * norm)
            << "a = " << a << ", T = " << T << ", alpha = " << alpha;
        // Direct invariants: c2 = -trace(Phi_T), c0 = -det(Phi_T).
        EXPECT_NEAR(c[1], -phi.trace(), tolerance * norm);
        EXPECT_NEAR(c[3], -phi.determinant(), tolerance * norm * norm * norm);
      }
    }
  }
}

TEST(PositionExample, AlphaOnePolynomialIsEquation31) {
  // Eq. 31 as printed: lambda^3 + (1 - a) lambda^2 + a^2 T / D lambda + a^2 / D.
  const double a = -1.0;
  const double T = 1.0;
  const double D = std::exp(-1.0);  // e^{aT} - 1 - aT = e^{-1} - 1 + 1 at aT = -1
  const std::array<double, 4> c = PositionExampleCharacteristicPolynomial(a, T);
  EXPECT_DOUBLE_EQ(c[1], 2.0);
  EXPECT_NEAR(c[2], a * a * T / D, 8.0 * kEps * c[2]);  // a few roundings of D and the quotient
  EXPECT_NEAR(c[3], a * a / D, 8.0 * kEps * c[3]);
}

TEST(PositionExample, Proposition2AgreesWithEigenvaluesOverAGrid) {
  int compared = 0;
  int skipped = 0;
  int stable = 0;
  for (double a : {-2.0, -1.0, -0.5, 0.3, 0.5, 0.9, 2.0}) {
    const LtiPlant plant = MakePositionWithDrag(a, kRamp);
    for (double T : LogSpacedPoints(0.05, 10.0, 29)) {
      for (double alpha : {1.0, 2.0, 5.0, 20.0}) {
        if (a < alpha) {
          const double boundary = 1.0 / (alpha - a);
          // Within 1e-6 of the boundary the spectral abscissa is ~ 1e-6 and its sign is not a
          // fair test of a double-precision eigen solver.
          if (std::abs(T - boundary) <= 1e-6 * boundary) {
            ++skipped;
            continue;
          }
        }
        const Matrix phi = LtiClosedLoopMatrix(plant, T, alpha);
        const bool hurwitz = IsHurwitz(phi);
        EXPECT_EQ(PositionExampleIsStable(a, T, alpha), hurwitz)
            << "a = " << a << ", T = " << T << ", alpha = " << alpha
            << ", abscissa = " << SpectralAbscissa(phi);
        // Routh: the number of sign changes is the number of eigenvalues in Re > 0.
        const Eigen::VectorXcd lambda = Eigenvalues(phi);
        int unstable_roots = 0;
        for (Eigen::Index i = 0; i < lambda.size(); ++i) unstable_roots += lambda[i].real() > 0.0;
        const std::array<double, 4> column = PositionExampleRouthColumn(a, T, alpha);
        EXPECT_EQ(SignChanges(column), unstable_roots)
            << "a = " << a << ", T = " << T << ", alpha = " << alpha;
        EXPECT_EQ(column[0], 1.0);
        EXPECT_EQ(column[1], alpha - a);
        EXPECT_GT(column[3], 0.0);  // c0 = alpha a^2 / D > 0 always
        stable += hurwitz;
        ++compared;
      }
    }
  }
  // The grid must exercise both outcomes and skip only a handful of points.
  EXPECT_GT(stable, 100);
  EXPECT_GT(compared - stable, 100);
  EXPECT_LE(skipped, 5);
}

TEST(PositionExample, RouthColumnMatchesProofOfProposition2) {
  // c1 = ((alpha - a) alpha a^2 T - alpha a^2) / (D (alpha - a)) as printed after Prop. 2.
  const double a = 0.5;
  const double T = 3.0;
  const double alpha = 1.0;
  const double D = std::exp(a * T) - 1.0 - a * T;  // aT = 1.5: no significant cancellation
  const std::array<double, 4> column = PositionExampleRouthColumn(a, T, alpha);
  const double c1 = ((alpha - a) * alpha * a * a * T - a * a * alpha) / (D * (alpha - a));
  EXPECT_NEAR(column[2], c1, 16.0 * kEps * std::abs(c1));  // roundings of D (cond ~ 4) and c1
  EXPECT_NEAR(column[3], alpha * a * a / D, 16.0 * kEps * alpha * a * a / D);
  // c2 = 0 (a = alpha): the epsilon method gives c1 -> -infinity, two sign changes.
  const std::array<double, 4> marginal = PositionExampleRouthColumn(2.0, 1.0, 2.0);
  EXPECT_EQ(marginal[1], 0.0);
  EXPECT_EQ(marginal[2], -std::numeric_limits<double>::infinity());
  EXPECT_EQ(SignChanges(marginal), 2);
}

TEST(PositionExample, CriticalHorizonsOfThePaper) {
  // Sec. III.A: a = -1 -> boundary T = 0.5; a = 0.5 -> stability requires T > 2 (alpha = 1).
  EXPECT_DOUBLE_EQ(PositionExampleCriticalHorizon(-1.0, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(PositionExampleCriticalHorizon(0.5, 1.0), 2.0);
  EXPECT_DOUBLE_EQ(PositionExampleCriticalHorizon(0.5), 2.0);  // alpha defaults to 1
  // Fig. 3's second run: T = 0.4 with alpha = 5 is inside the region, without alpha it is not.
  EXPECT_TRUE(PositionExampleIsStable(0.5, 0.4, 5.0));
  EXPECT_FALSE(PositionExampleIsStable(0.5, 0.4, 1.0));
  EXPECT_TRUE(PositionExampleIsStable(-1.0, 1.0));   // Fig. 2, solid
  EXPECT_FALSE(PositionExampleIsStable(-1.0, 0.4));  // below the boundary
  EXPECT_FALSE(PositionExampleIsStable(1.5, 100.0));  // a > 1: no horizon helps
  ExpectInvalidArgument([] { PositionExampleCriticalHorizon(1.0, 1.0); }, "a = 1");
  ExpectInvalidArgument([] { PositionExampleCriticalHorizon(2.0, 1.0); }, "a = 2");
  ExpectInvalidArgument([] { PositionExampleCriticalHorizon(-1.0, 0.0); }, "alpha = 0");
}

TEST(PositionExample, StabilityConditionHoldsAtZeroDragThroughTheGeneralRoute) {
  // a = 0 is refused by the closed forms but Proposition 2's condition alpha T > 1 is its limit;
  // the block exponential handles the singular double integrator.
  const LtiPlant plant = MakePositionWithDrag(0.0, kRamp);
  for (double alpha : {1.0, 3.0}) {
    EXPECT_DOUBLE_EQ(PositionExampleCriticalHorizon(0.0, alpha), 1.0 / alpha);
    for (double T : {0.2, 0.5, 0.9, 1.1, 2.0, 5.0}) {
      EXPECT_EQ(PositionExampleIsStable(0.0, T, alpha),
                IsHurwitz(LtiClosedLoopMatrix(plant, T, alpha)))
          << "T = " << T << ", alpha = " << alpha;
    }
  }
}

TEST(PositionExample, RemainderIsAccurateForSmallAndModerateAT) {
  // dg/du = D / a^2 with D = e^{aT} - 1 - aT; T = 1 so that x = aT = a. Across the series
  // cut-off |x| = 1 and deep into the cancellation range of expm1(x) - x.
  for (double x : {1e-12, -1e-9, 3e-7, -1e-6, 1e-4, -3e-4, 4e-3, -0.02, 0.1, -0.3, 0.7, -0.9,
                   0.999, -0.999, 1.0, -1.0, 1.001, -1.001, 1.5, -2.5, 3.0}) {
    const long double reference = ExpRemainderReference(x) / (static_cast<long double>(x) * x);
    const double value = PositionExampleInputDerivative(x, 1.0);
    const double error = static_cast<double>(std::abs((value - reference) / reference));
    // Series by Horner (a few ulp) or expm1(x) - x (<= 4.4 eps for |x| >= 1), then / a^2.
    EXPECT_LE(error, 8.0 * kEps) << "x = " << x;
  }
  // The naive formula fails this reference badly at small x: the reference discriminates.
  const double x = 1e-6;
  const double naive = (std::exp(x) - 1.0 - x) / (x * x);
  const long double reference = ExpRemainderReference(x) / (static_cast<long double>(x) * x);
  EXPECT_GT(std::abs((naive - reference) / reference), 1e-6L);
  // The matrix and polynomial carry the same accuracy: Phi_T(3, 1) = -alpha a^2 / D.
  const double small = 1e-5;
  const long double d_reference = ExpRemainderReference(small * 2.0);
  EXPECT_NEAR(PositionExampleClosedLoopMatrix(small, 2.0)(2, 0),
              static_cast<double>(-small * small / d_reference),
              8.0 * kEps * static_cast<double>(small * small / d_reference));
  EXPECT_NEAR(PositionExampleCharacteristicPolynomial(small, 2.0)[2],
              static_cast<double>(small * small * 2.0 / d_reference),
              8.0 * kEps * static_cast<double>(small * small * 2.0 / d_reference));
}

TEST(PositionExample, BadInputNamesTheArgument) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ExpectInvalidArgument([] { PositionExamplePrediction(0.0, 1.0, 2.0, 0.0, 0.0, 0.0); }, "a = 0");
  ExpectInvalidArgument([] { PositionExampleInputDerivative(0.0, 1.0); }, "a = 0");
  ExpectInvalidArgument([] { PositionExampleClosedLoopMatrix(0.0, 1.0); }, "a = 0");
  ExpectInvalidArgument([] { PositionExampleCharacteristicPolynomial(0.0, 1.0); }, "a = 0");
  ExpectInvalidArgument([] { PositionExampleRouthColumn(0.0, 1.0); }, "a = 0");
  ExpectInvalidArgument([&] { PositionExampleInputDerivative(nan, 1.0); }, "a = nan");
  ExpectInvalidArgument([] { PositionExampleInputDerivative(-1.0, 0.0); }, "T = 0");
  ExpectInvalidArgument([] { PositionExampleClosedLoopMatrix(-1.0, -2.0); }, "T = -2");
  ExpectInvalidArgument([] { PositionExampleClosedLoopMatrix(-1.0, 1.0, 0.0); }, "alpha = 0");
  ExpectInvalidArgument([] { PositionExampleCharacteristicPolynomial(-1.0, 1.0, -1.0); },
                        "alpha = -1");
  ExpectInvalidArgument([] { PositionExampleRouthColumn(-1.0, 1.0, 0.0); }, "alpha = 0");
  ExpectInvalidArgument([&] { PositionExamplePrediction(-1.0, 1.0, nan, 0.0, 0.0, 0.0); },
                        "ramp_slope");
  ExpectInvalidArgument([&] { PositionExamplePrediction(-1.0, 1.0, 2.0, 0.0, nan, 0.0); }, "x2");
  ExpectInvalidArgument([&] { PositionExamplePrediction(-1.0, 1.0, 2.0, 0.0, 0.0, nan); }, "u = ");
  ExpectInvalidArgument([] { PositionExampleIsStable(-1.0, 0.0); }, "T = 0");
  ExpectInvalidArgument([] { PositionExampleIsStable(-1.0, 1.0, 0.0); }, "alpha = 0");
  ExpectInvalidArgument([&] { PositionExampleIsStable(nan, 1.0); }, "a = nan");
}

}  // namespace
}  // namespace lookahead
