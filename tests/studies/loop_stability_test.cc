#include "common/loop_stability.h"

#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "lookahead/analysis/position_example.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/analytic_systems.h"

namespace lookahead {
namespace {

ClosedLoopCase RampCase(double T, double alpha = 1.0) {
  ClosedLoopCase c;
  c.label = "test";
  c.plant = std::make_shared<const LtiPlant>(MakePositionWithDrag(-1.0, 2.0));
  c.reference = std::make_shared<const ConstantReference>(Vector::Zero(1));
  c.T = T;
  c.gain = GainSchedule(alpha);
  return c;
}

TEST(LoopStabilityTest, DifferencesOfOneLoopStepMatchTheEulerFormulaFromThePredictor) {
  for (double T : {1.0, 0.5, 0.53}) {
    for (double alpha : {1.0, 5.0}) {
      const ClosedLoopCase c = RampCase(T, alpha);
      const Vector z = Vector::Zero(3);
      const Matrix by_differences = LoopStepJacobianByDifferences(c, 0.0, z);
      const Matrix by_formula = EulerLoopStepJacobian(c, 0.0, z);
      // The step map is affine: the central difference is exact up to rounding of two loop
      // steps of entries of order 1-100 (a few hundred eps).
      EXPECT_LT(test::RelativeError(by_differences, by_formula), 1e-12) << "T = " << T;
    }
  }
}

TEST(LoopStabilityTest, TheStepMapIsAffineSoItsJacobianDoesNotDependOnThePoint) {
  const ClosedLoopCase c = RampCase(0.5);
  Vector z(3);
  z << 0.7, -1.3, 2.1;
  const Matrix at_zero = LoopStepJacobianByDifferences(c, 0.0, Vector::Zero(3));
  const Matrix elsewhere = LoopStepJacobianByDifferences(c, 12.34, z, 0.25);
  // Rounding of the differences, divided by a step of 0.25: a few thousand eps.
  EXPECT_LT(test::RelativeError(at_zero, elsewhere), 1e-12);
}

TEST(LoopStabilityTest, FineStepsRecoverTheContinuousGrowthRateOfProposition2) {
  // Loop dt = 1e-4 and 10000 lookahead steps: ln(rho) / dt tends to max Re eig(Phi_T) (Eq. 30).
  for (double T : {1.0, 0.5, 0.4}) {
    ClosedLoopCase c = RampCase(T);
    c.loop.step_size = 1e-4;
    c.lookahead.step_count = 10000;
    const double rate = std::log(SpectralRadius(LoopStepJacobianByDifferences(c, 0.0,
                                                                              Vector::Zero(3)))) /
                        1e-4;
    Eigen::EigenSolver<Matrix> solver(PositionExampleClosedLoopMatrix(-1.0, T), false);
    const double continuous = solver.eigenvalues().real().maxCoeff();
    // Euler loop error dt |lambda|^2 / 2 ~ 3e-4 plus the lookahead's O(T / 10000) error in
    // g and dg/du, each moving the rate by well under 2e-3.
    EXPECT_NEAR(rate, continuous, 2e-3) << "T = " << T;
  }
}

TEST(LoopStabilityTest, SpectralRadiusOfARotationScaling) {
  Matrix m(2, 2);
  m << 0.6, -0.8, 0.8, 0.6;
  // |0.6 +- 0.8 i| = 1; eigenvalue solver error of a few eps.
  EXPECT_NEAR(SpectralRadius(m), 1.0, 1e-14);
  EXPECT_NEAR(SpectralRadius(2.0 * m), 2.0, 1e-14);
}

TEST(LoopStabilityTest, EnvelopeGrowthRateRecoversTheExponentOfADampedAndAGrowingSine) {
  for (double sigma : {-0.1, 0.02, 0.3}) {
    std::vector<double> t, v;
    for (int i = 0; i <= 4000; ++i) {
      t.push_back(0.01 * i);
      v.push_back(std::exp(sigma * t.back()) * std::sin(2.0 * t.back()));
    }
    const auto rate = EnvelopeGrowthRate(t, v, 20.0);
    ASSERT_TRUE(rate.has_value());
    // The peaks are sampled on a 0.01 grid: ln|v| at a sampled peak is off by at most
    // (2 * 0.005)^2 / 2 = 5e-5, which moves a slope fitted over 20 s by far less than 1e-4.
    EXPECT_NEAR(*rate, sigma, 1e-4) << "sigma = " << sigma;
  }
}

TEST(LoopStabilityTest, EnvelopeGrowthRateNeedsThreePeaks) {
  std::vector<double> t, v;
  for (int i = 0; i <= 1000; ++i) {
    t.push_back(0.01 * i);
    v.push_back(std::exp(-t.back()));  // monotone: no local maximum
  }
  EXPECT_FALSE(EnvelopeGrowthRate(t, v, 0.0).has_value());
}

TEST(LoopStabilityTest, RefusesAnAdaptiveLoopIntegrator) {
  ClosedLoopCase c = RampCase(1.0);
  c.loop.name = "cvodes-bdf";
  c.loop.step_size.reset();
  EXPECT_THROW(LoopStepJacobianByDifferences(c, 0.0, Vector::Zero(3)), std::invalid_argument);
  EXPECT_THROW(EulerLoopStepJacobian(c, 0.0, Vector::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
