// Tests of the LTI closed forms (paper Eqs. 17-23) computed by the block matrix exponential:
// hand closed forms, quadrature of e^{As} B, finite differences, Eq. 20 and Lemma 1.

#include "lookahead/analysis/lti_closed_form.h"

#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "lookahead/systems/lti_plant.h"
#include "test_utilities/analytic_systems.h"
#include "test_utilities/expect_invalid_argument.h"
#include "test_utilities/numeric_constants.h"
#include "test_utilities/singular_values.h"

namespace lookahead {
namespace {

using test::ConditionNumber;
using test::ExpectInvalidArgument;
using test::kEps;
using test::RelativeError;
using test::SpectralNorm;

LtiPlant MakeScalarPlant(double lambda, double offset) {
  return LtiPlant(Matrix::Constant(1, 1, lambda), Matrix::Constant(1, 1, 1.0),
                  Matrix::Constant(1, 1, 1.0), Vector::Constant(1, offset), "scalar");
}

// A MakeRandomStableLti plant with a seeded random offset d added.
LtiPlant MakeRandomPlantWithOffset(unsigned seed) {
  const LtiPlant base = MakeRandomStableLti(4, 2, seed);
  std::mt19937 generator(seed + 1000u);
  std::normal_distribution<double> normal(0.0, 1.0);
  Vector d(4);
  for (int i = 0; i < 4; ++i) d[i] = normal(generator);
  return LtiPlant(base.A(), base.B(), base.C(), d, "random-with-offset");
}

Vector RandomVector(int size, unsigned seed) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Vector v(size);
  for (int i = 0; i < size; ++i) v[i] = normal(generator);
  return v;
}

// e^{As}: the transition of ComputeLtiFlow at horizon s, which the test of the transition
// checks against an eigendecomposition (no second matrix-exponential code in this file).
Matrix Exponential(const LtiPlant& plant, double s) { return ComputeLtiFlow(plant, s).transition; }

// Composite Simpson of s -> e^{As} [B, d] on [0, T] with `intervals` (even) sub-intervals,
// each node's exponential on its own (no recursion e^{A(s+h)} = e^{As}e^{Ah}).
Matrix SimpsonGain(const LtiPlant& plant, const Matrix& integrand_columns, double T,
                   int intervals) {
  const double h = T / intervals;
  Matrix sum = Matrix::Zero(plant.A().rows(), integrand_columns.cols());
  for (int i = 0; i <= intervals; ++i) {
    const double weight = (i == 0 || i == intervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    sum += weight * Exponential(plant, i * h) * integrand_columns;
  }
  return sum * (h / 3.0);
}

// The classical RK4 flow of x' = A x + B u + d over [0, T] in `steps` steps (t = n h).
Vector Rk4Flow(const LtiPlant& plant, const Vector& x0, const Vector& u, double T, int steps) {
  const double h = T / steps;
  const Vector forcing = plant.B() * u + plant.d();
  auto f = [&](const Vector& x) -> Vector { return plant.A() * x + forcing; };
  Vector x = x0;
  for (int i = 0; i < steps; ++i) {
    const Vector k1 = f(x);
    const Vector k2 = f(x + 0.5 * h * k1);
    const Vector k3 = f(x + 0.5 * h * k2);
    const Vector k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

// Scaling and squaring with a degree-13 Pade approximant has backward error <= eps on the
// scaled matrix; the s squarings (s <= 3 for the norms <= 7 here) and the condition number
// (<= |lambda T| + 1) of the exponential amplify it. 64 eps covers 2^3 * (|lambda T| + 1) eps
// with room for the few roundings in reading off the blocks.
constexpr double kScalarTolerance = 64.0 * kEps;

TEST(ComputeLtiFlow, ScalarSystemMatchesHandClosedForm) {
  const double offset = 0.4;
  for (double lambda : {-2.0, -0.7, 0.3, 1.5}) {
    for (double T : {0.1, 1.0, 3.0}) {
      const LtiFlow flow = ComputeLtiFlow(MakeScalarPlant(lambda, offset), T);
      const double transition = std::exp(lambda * T);
      const double gain = std::expm1(lambda * T) / lambda;  // (e^{lambda T} - 1) / lambda
      const double scale = 1.0 + std::abs(lambda * T);
      EXPECT_NEAR(flow.transition(0, 0), transition, kScalarTolerance * scale * transition)
          << "lambda = " << lambda << ", T = " << T;
      EXPECT_NEAR(flow.input_gain(0, 0), gain, kScalarTolerance * scale * std::abs(gain))
          << "lambda = " << lambda << ", T = " << T;
      EXPECT_NEAR(flow.offset[0], offset * gain, kScalarTolerance * scale * std::abs(offset * gain))
          << "lambda = " << lambda << ", T = " << T;
    }
  }
}

TEST(ComputeLtiFlow, SingularDoubleIntegratorMatchesHandClosedForm) {
  Matrix A(2, 2);
  A << 0.0, 1.0, 0.0, 0.0;
  Matrix B(2, 1);
  B << 0.0, 1.0;
  Matrix C(1, 2);
  C << 1.0, 0.0;
  Vector d(2);
  d << 0.3, -0.8;
  const LtiPlant plant(A, B, C, d, "double-integrator");
  for (double T : {0.25, 1.0, 4.0}) {
    const LtiFlow flow = ComputeLtiFlow(plant, T);
    Matrix transition(2, 2);
    transition << 1.0, T, 0.0, 1.0;  // e^{AT} = I + AT (A^2 = 0)
    Matrix gain(2, 1);
    gain << T * T / 2.0, T;  // int_0^T [s, 1] ds
    Vector offset(2);
    offset << d[0] * T + d[1] * T * T / 2.0, d[1] * T;  // int_0^T (I + A s) d ds
    // Nilpotent A: the Pade approximant is exact up to rounding, amplified by the squarings.
    constexpr double kTolerance = 64.0 * kEps;
    EXPECT_LE(RelativeError(flow.transition, transition), kTolerance) << "T = " << T;
    EXPECT_LE(RelativeError(flow.input_gain, gain), kTolerance) << "T = " << T;
    EXPECT_LE(RelativeError(flow.offset, offset), kTolerance) << "T = " << T;

    // Psi_T = (C Gamma_T)^{-1} = 2 / T^2 although A is singular, and Phi_T's last row is
    // -alpha [2 / T^2, 2 / T, 1] (Psi_T C e^{AT} = 2 / T^2 [1, T]).
    const double alpha = 1.7;
    EXPECT_NEAR(LtiReferenceGain(plant, T)(0, 0), 2.0 / (T * T), kTolerance * 2.0 / (T * T));
    Matrix phi(3, 3);
    phi << 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -alpha * 2.0 / (T * T), -alpha * 2.0 / T, -alpha;
    EXPECT_LE(RelativeError(LtiClosedLoopMatrix(plant, T, alpha), phi), kTolerance) << "T = " << T;
  }
}

TEST(ComputeLtiFlow, PositionWithoutDragCarriesTheRampOffset) {
  // MakePositionWithDrag(0, r): d = [-r, 0], so gamma_T = [-r T, 0] (a = 0: A singular).
  const double ramp = 2.0;
  const double T = 1.3;
  const LtiFlow flow = ComputeLtiFlow(MakePositionWithDrag(0.0, ramp), T);
  Vector offset(2);
  offset << -ramp * T, 0.0;
  EXPECT_LE(RelativeError(flow.offset, offset), 64.0 * kEps);  // as the double integrator
}

TEST(ComputeLtiFlow, ZeroHorizonIsTheIdentityFlow) {
  const LtiPlant plant = MakeRandomPlantWithOffset(3);
  const LtiFlow flow = ComputeLtiFlow(plant, 0.0);
  EXPECT_EQ(flow.transition, Matrix::Identity(4, 4));  // exp(0) = I exactly
  EXPECT_EQ(flow.input_gain, Matrix::Zero(4, 2));
  EXPECT_EQ(flow.offset, Vector::Zero(4));
}

TEST(ComputeLtiFlow, RandomStablePlantsMatchQuadratureAndEigendecomposition) {
  const double T = 1.5;
  const int intervals = 400;
  for (unsigned seed : {1u, 2u, 3u, 7u, 11u}) {
    const LtiPlant plant = MakeRandomPlantWithOffset(seed);
    const Matrix& A = plant.A();
    const LtiFlow flow = ComputeLtiFlow(plant, T);

    // e^{AT} = V diag(e^{lambda T}) V^{-1} from a complex eigendecomposition (a different
    // algorithm); its error is ~ cond(V) eps times the spread of |e^{lambda T}|.
    const Eigen::EigenSolver<Matrix> eigen(A);
    const Eigen::MatrixXcd V = eigen.eigenvectors();
    const Eigen::VectorXcd exp_lambda = (eigen.eigenvalues() * T).array().exp().matrix();
    const Eigen::MatrixXcd V_inverse = V.inverse();
    const Matrix transition = (V * exp_lambda.asDiagonal() * V_inverse).real();
    // cond_2(V) <= |V|_F |V^{-1}|_F (the Frobenius norm bounds the 2-norm).
    const double cond_v = V.norm() * V_inverse.norm();
    EXPECT_LE(RelativeError(flow.transition, transition), 64.0 * cond_v * kEps)
        << "seed " << seed;

    // Simpson: |error| <= T h^4 / 180 max_s |d^4/ds^4 e^{As} [B, d]|
    //                  <= T h^4 / 180 |A|^4 max_s |e^{As}| |[B, d]|,
    // with max_s |e^{As}| taken over the nodes and doubled; plus 64 eps per unit for rounding.
    Matrix columns(4, 3);
    columns << plant.B(), plant.d();
    const Matrix quadrature = SimpsonGain(plant, columns, T, intervals);
    const double h = T / intervals;
    double max_exponential = 0.0;
    for (int i = 0; i <= intervals; ++i) {
      max_exponential = std::max(max_exponential, SpectralNorm(Exponential(plant, i * h)));
    }
    const double norm_a = SpectralNorm(A);
    const double simpson_bound = T * std::pow(h, 4) / 180.0 * std::pow(norm_a, 4) * 2.0 *
                                 max_exponential * SpectralNorm(columns);
    const double tolerance = simpson_bound + 64.0 * kEps * quadrature.cwiseAbs().maxCoeff();
    EXPECT_LE((flow.input_gain - quadrature.leftCols(2)).cwiseAbs().maxCoeff(), tolerance)
        << "seed " << seed;
    EXPECT_LE((flow.offset - quadrature.col(2)).cwiseAbs().maxCoeff(), tolerance)
        << "seed " << seed;
    // The bound must be tight enough to detect a wrong gain (e.g. a missing factor of T).
    EXPECT_LT(tolerance, 1e-8 * quadrature.cwiseAbs().maxCoeff());
  }
}

TEST(PredictLti, PredictionAndJacobiansMatchIndependentComputations) {
  const double T = 1.5;
  for (unsigned seed : {1u, 2u, 5u}) {
    const LtiPlant plant = MakeRandomPlantWithOffset(seed);
    const Vector x = RandomVector(4, 100u + seed);
    const Vector u = RandomVector(2, 200u + seed);
    const LtiPrediction prediction = PredictLti(plant, x, u, T);
    const LtiFlow flow = ComputeLtiFlow(plant, T);

    // g = C x(T) with x(T) from RK4 at h = T / 3000: global error ~ T (|A| h)^4 / 120 |x|,
    // |A| <= 4.3 here, so ~ 1e-12 |x|; 1e-10 leaves two orders of margin.
    const Vector reference = plant.C() * Rk4Flow(plant, x, u, T, 3000);
    EXPECT_LE(RelativeError(prediction.g, reference), 1e-10) << "seed " << seed;
    EXPECT_LE(RelativeError(prediction.dg_du, plant.C() * flow.input_gain), 8.0 * kEps);
    EXPECT_LE(RelativeError(prediction.dg_dx, plant.C() * flow.transition), 8.0 * kEps);

    // Central differences: g is affine in u and x, so they are exact up to the rounding of g,
    // ~ 16 eps max|g| per evaluation, divided by 2 h.
    const double h = 1e-2;
    const double scale = 1.0 + prediction.g.cwiseAbs().maxCoeff() + u.cwiseAbs().maxCoeff() +
                         x.cwiseAbs().maxCoeff();
    const double difference_tolerance = 16.0 * kEps * scale / h;
    for (int j = 0; j < 2; ++j) {
      Vector up = u;
      Vector down = u;
      up[j] += h;
      down[j] -= h;
      const Vector column =
          (PredictLti(plant, x, up, T).g - PredictLti(plant, x, down, T).g) / (2.0 * h);
      EXPECT_LE((column - prediction.dg_du.col(j)).cwiseAbs().maxCoeff(), difference_tolerance)
          << "seed " << seed << ", u[" << j << "]";
    }
    for (int j = 0; j < 4; ++j) {
      Vector up = x;
      Vector down = x;
      up[j] += h;
      down[j] -= h;
      const Vector column =
          (PredictLti(plant, up, u, T).g - PredictLti(plant, down, u, T).g) / (2.0 * h);
      EXPECT_LE((column - prediction.dg_dx.col(j)).cwiseAbs().maxCoeff(), difference_tolerance)
          << "seed " << seed << ", x[" << j << "]";
    }
  }
}

TEST(PredictLti, ScalarPredictionMatchesHandClosedForm) {
  const double lambda = -0.7;
  const double offset = 0.4;
  const double T = 2.0;
  const Vector x = Vector::Constant(1, 1.2);
  const Vector u = Vector::Constant(1, -0.5);
  const LtiPrediction prediction = PredictLti(MakeScalarPlant(lambda, offset), x, u, T);
  const double gain = std::expm1(lambda * T) / lambda;
  const double expected = std::exp(lambda * T) * x[0] + gain * (u[0] + offset);
  EXPECT_NEAR(prediction.g[0], expected, kScalarTolerance * 3.0);  // as the flow, |g| < 3
  EXPECT_NEAR(prediction.dg_du(0, 0), gain, kScalarTolerance * 3.0 * gain);
  EXPECT_NEAR(prediction.dg_dx(0, 0), std::exp(lambda * T), kScalarTolerance * 3.0);
}

TEST(LtiClosedLoopMatrix, InvertibleAMatchesEquation20) {
  for (unsigned seed : {1u, 4u, 9u}) {
    const LtiPlant plant = MakeRandomStableLti(4, 2, seed);
    const Matrix& A = plant.A();
    for (double T : {0.3, 1.0, 4.0}) {
      // Eq. 20/21 literally: Gamma_T = A^{-1}(e^{AT} - I) B, Psi_T = (C Gamma_T)^{-1}.
      const Matrix exponential = Exponential(plant, T);
      const Matrix gain =
          A.fullPivLu().solve((exponential - Matrix::Identity(4, 4)) * plant.B());
      const Matrix output_gain = plant.C() * gain;
      const Matrix psi = output_gain.inverse();
      // The two routes differ by cond(A) eps (the solve) amplified by cond(C Gamma_T) (the
      // inverse) and the norms of the factors; 64 covers the roundings of the products.
      const double tolerance = 64.0 * kEps * ConditionNumber(A) * ConditionNumber(output_gain) *
                               (1.0 + SpectralNorm(exponential)) *
                               (1.0 + SpectralNorm(plant.C()));
      EXPECT_LE(RelativeError(LtiReferenceGain(plant, T), psi), tolerance)
          << "seed " << seed << ", T = " << T;
      for (double alpha : {1.0, 2.5}) {
        Matrix phi(6, 6);
        phi << A, plant.B(), -alpha * psi * plant.C() * exponential,
            -alpha * Matrix::Identity(2, 2);
        EXPECT_LE(RelativeError(LtiClosedLoopMatrix(plant, T, alpha), phi), tolerance)
            << "seed " << seed << ", T = " << T << ", alpha = " << alpha;
      }
    }
  }
}

TEST(LtiClosedLoopMatrix, Lemma1StablePlantsGiveHurwitzPhiAtLargeHorizon) {
  // Lemma 1: A Hurwitz => Phi_T -> [[A, B], [0, -I]] (Hurwitz) as T -> infinity.
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const LtiPlant plant = MakeRandomStableLti(4, 2, seed);
    const Matrix phi = LtiClosedLoopMatrix(plant, 20.0);
    EXPECT_TRUE(IsHurwitz(phi)) << "seed " << seed << ", abscissa " << SpectralAbscissa(phi);
    // The coupling block -Psi_T C e^{AT} decays like e^{-0.5 T} (A's abscissa <= -0.5).
    EXPECT_LT(phi.bottomLeftCorner(2, 4).norm(), 1e-2) << "seed " << seed;
  }
}

TEST(SpectralAbscissa, MatricesWithKnownEigenvalues) {
  Matrix diagonal = Matrix::Zero(2, 2);
  diagonal.diagonal() << -1.0, -2.0;
  // Eigenvalues of small matrices come out within a few eps of |M|.
  constexpr double kTolerance = 64.0 * kEps;
  EXPECT_NEAR(SpectralAbscissa(diagonal), -1.0, kTolerance);
  EXPECT_TRUE(IsHurwitz(diagonal));

  Matrix rotation(2, 2);  // -0.5 +- 3i
  rotation << -0.5, 3.0, -3.0, -0.5;
  EXPECT_NEAR(SpectralAbscissa(rotation), -0.5, kTolerance * 4.0);
  EXPECT_TRUE(IsHurwitz(rotation, 0.4));
  EXPECT_FALSE(IsHurwitz(rotation, 0.6));

  Matrix triangular(3, 3);  // eigenvalues -1, 0.2, -3
  triangular << -1.0, 100.0, 5.0, 0.0, 0.2, 7.0, 0.0, 0.0, -3.0;
  EXPECT_NEAR(SpectralAbscissa(triangular), 0.2, kTolerance * 100.0);  // |M| ~ 100
  EXPECT_FALSE(IsHurwitz(triangular));

  // A dense similarity transform of diag(-0.1, -2, -5, -0.3 +- 1.5i).
  Matrix block = Matrix::Zero(5, 5);
  block.diagonal() << -0.1, -2.0, -5.0, -0.3, -0.3;
  block(3, 4) = 1.5;
  block(4, 3) = -1.5;
  std::mt19937 generator(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  Matrix S(5, 5);
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) S(i, j) = normal(generator) + (i == j ? 3.0 : 0.0);
  const Matrix similar = S * block * S.inverse();
  EXPECT_NEAR(SpectralAbscissa(similar), -0.1, kTolerance * ConditionNumber(S) * 10.0);
  EXPECT_TRUE(IsHurwitz(similar));
  EXPECT_FALSE(IsHurwitz(similar, 0.2));
  EXPECT_FALSE(IsHurwitz(-similar));

  // A Jordan block at 0 is not Hurwitz (marginal).
  Matrix jordan(2, 2);
  jordan << 0.0, 1.0, 0.0, 0.0;
  EXPECT_FALSE(IsHurwitz(jordan));
}

TEST(LtiClosedForm, BadInputNamesTheArgument) {
  const LtiPlant plant = MakeRandomStableLti(4, 2, 1);
  const Vector x = Vector::Zero(4);
  const Vector u = Vector::Zero(2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  ExpectInvalidArgument([&] { ComputeLtiFlow(plant, -1.0); }, "T = -1");
  ExpectInvalidArgument([&] { ComputeLtiFlow(plant, inf); }, "T = inf");
  ExpectInvalidArgument([&] { PredictLti(plant, x, u, 0.0); }, "T = 0");
  ExpectInvalidArgument([&] { PredictLti(plant, x, u, nan); }, "T = nan");
  ExpectInvalidArgument([&] { PredictLti(plant, Vector::Zero(3), u, 1.0); }, "x size = 3");
  ExpectInvalidArgument([&] { PredictLti(plant, x, Vector::Zero(1), 1.0); }, "u size = 1");
  ExpectInvalidArgument([&] { PredictLti(plant, x, Vector::Constant(2, nan), 1.0); }, "u[0]");
  ExpectInvalidArgument([&] { LtiReferenceGain(plant, -0.5); }, "T = -0.5");
  ExpectInvalidArgument([&] { LtiClosedLoopMatrix(plant, 1.0, 0.0); }, "alpha = 0");
  ExpectInvalidArgument([&] { LtiClosedLoopMatrix(plant, 1.0, -2.0); }, "alpha = -2");
  ExpectInvalidArgument([&] { LtiClosedLoopMatrix(plant, 0.0, 1.0); }, "T = 0");

  // p != k: two outputs, one input.
  const LtiPlant tall(Matrix::Identity(2, 2) * -1.0, Matrix::Constant(2, 1, 1.0),
                      Matrix::Identity(2, 2), "tall");
  ExpectInvalidArgument([&] { LtiReferenceGain(tall, 1.0); }, "output dimension p");
  ExpectInvalidArgument([&] { LtiClosedLoopMatrix(tall, 1.0); }, "output dimension p");

  // C Gamma_T = C B T = 0 exactly: the output does not see the input.
  Matrix B(2, 1);
  B << 1.0, 0.0;
  Matrix C(1, 2);
  C << 0.0, 1.0;
  const LtiPlant blind(Matrix::Zero(2, 2), B, C, "blind");
  ExpectInvalidArgument([&] { LtiReferenceGain(blind, 1.0); }, "rcond(C Gamma_T)");
  ExpectInvalidArgument([&] { LtiClosedLoopMatrix(blind, 1.0); }, "rcond(C Gamma_T)");

  // C Gamma_T = T [[1, 1], [1, 1 + 2^-52]]: rcond ~ 2^-52 / 4 < 2 eps, singular to working
  // precision although not exactly singular.
  Matrix nearly(2, 2);
  nearly << 1.0, 1.0, 1.0, 1.0 + kEps;
  const LtiPlant ill(Matrix::Zero(2, 2), Matrix::Identity(2, 2), nearly, "ill-conditioned");
  ExpectInvalidArgument([&] { LtiReferenceGain(ill, 1.0); }, "rcond(C Gamma_T)");
  // ... while a well-conditioned C of the same plant structure is accepted.
  EXPECT_NO_THROW(LtiReferenceGain(
      LtiPlant(Matrix::Zero(2, 2), Matrix::Identity(2, 2), Matrix::Identity(2, 2), "fine"), 1.0));

  Matrix rectangular(2, 3);
  rectangular.setZero();
  ExpectInvalidArgument([&] { SpectralAbscissa(rectangular); }, "M shape = 2x3");
  ExpectInvalidArgument([&] { IsHurwitz(Matrix::Constant(2, 2, nan)); }, "M(0,0)");
  ExpectInvalidArgument([&] { IsHurwitz(Matrix::Identity(2, 2), nan); }, "margin");
}

}  // namespace
}  // namespace lookahead
