#include "lookahead/analysis/discrete_step_jacobian.h"

#include <cmath>
#include <memory>
#include <numbers>

#include <gtest/gtest.h>

#include "lookahead/analysis/closed_loop_jacobian.h"
#include "lookahead/analysis/position_example.h"
#include "lookahead/analysis/spectral.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/analytic_systems.h"

namespace lookahead {
namespace {

struct LoopFixture {
  LoopFixture(const Plant& plant, const Vector& target, double T, double alpha,
              const std::string& lookahead_name, int lookahead_steps)
      : reference(target), point(FindEquilibrium(plant, target)) {
    PredictorConfig config;
    config.horizon = T;
    config.lookahead.name = lookahead_name;
    config.lookahead.step_count = lookahead_steps;
    predictor = std::make_unique<Predictor>(plant, config);
    ControllerConfig controller_config;
    controller_config.gain = GainSchedule(alpha);
    controller = std::make_unique<NewtonFlowController>(*predictor, reference, controller_config);
    system = std::make_unique<ClosedLoopSystem>(*controller);
    J = ClosedLoopJacobian(*predictor, point, alpha);
    z.resize(point.x.size() + point.u.size());
    z << point.x, point.u;
  }
  ConstantReference reference;
  Equilibrium point;
  std::unique_ptr<Predictor> predictor;
  std::unique_ptr<NewtonFlowController> controller;
  std::unique_ptr<ClosedLoopSystem> system;
  Matrix J;
  Vector z;
};

std::unique_ptr<Integrator> OneStepLoop(const std::string& name) {
  IntegratorConfig config;
  config.name = name;
  config.step_count = 1;
  return MakeIntegrator(config);
}

TEST(DiscreteStepJacobianTest, LtiStepMapIsExactlyTheStabilityFunction) {
  // The paper's loop (Euler lookahead, 100 steps) and an RK4 one, on the position example:
  // the step map is affine, so central differences are exact up to rounding.
  const LtiPlant plant = MakePositionWithDrag(-1.0, 2.0);
  for (const auto& [loop_name, scheme] : {std::pair{std::string("euler"), LoopScheme::kEuler},
                                          std::pair{std::string("rk4"), LoopScheme::kRungeKutta4}}) {
    LoopFixture fixture(plant, Vector::Zero(1), 0.5, 1.0, "euler", 100);
    auto loop = OneStepLoop(loop_name);
    const double dt = 0.01;
    const Matrix fd =
        LoopStepJacobianByFiniteDifference(*fixture.system, *loop, 0.0, dt, fixture.z);
    const Matrix R = DiscreteStepJacobian({scheme, dt}, fixture.J);
    // Rounding of the step map, eps |Phi| / h with h = 1e-4 and |Phi| ~ 2: ~ 5e-12.
    EXPECT_LT(test::RelativeError(fd, R), 1e-10) << loop_name;
  }
}

TEST(DiscreteStepJacobianTest, PendulumStepJacobianAtTheEquilibrium) {
  const InvertedPendulumPlant plant(1.0, 0.2);
  LoopFixture fixture(plant, Vector::Constant(1, std::numbers::pi / 6.0), 0.8, 1.0, "euler",
                      100);
  for (const auto& [loop_name, scheme] : {std::pair{std::string("euler"), LoopScheme::kEuler},
                                          std::pair{std::string("rk4"), LoopScheme::kRungeKutta4}}) {
    auto loop = OneStepLoop(loop_name);
    const Matrix fd =
        LoopStepJacobianByFiniteDifference(*fixture.system, *loop, 0.0, 0.05, fixture.z, 1e-5);
    const Matrix R = DiscreteStepJacobian({scheme, 0.05}, fixture.J);
    // Nonlinear map: central-difference truncation O(h^2) ~ 1e-10 times its third derivative,
    // plus rounding eps / h ~ 2e-11.
    EXPECT_LT(test::RelativeError(fd, R), 1e-8) << loop_name;
  }
}

// The position example's ramp case of paper Fig. 2 (a = -1, r = 2), target x1 -> 0, with the
// paper's loop (Euler dt = 0.01) and lookahead (Euler, 100 steps).
ClosedLoopCase RampCase(double T, double alpha = 1.0) {
  ClosedLoopCase c;
  c.label = "ramp";
  c.plant = std::make_shared<const LtiPlant>(MakePositionWithDrag(-1.0, 2.0));
  c.reference = std::make_shared<const ConstantReference>(Vector::Zero(1));
  c.predictor.horizon = T;
  c.controller.gain = GainSchedule(alpha);
  return c;
}

TEST(DiscreteStepJacobianTest, StepOfATrackingCaseIsTheEulerFunctionOfTheClosedLoopJacobian) {
  for (double T : {1.0, 0.5, 0.53}) {
    for (double alpha : {1.0, 5.0}) {
      const ClosedLoopCase c = RampCase(T, alpha);
      const Matrix by_differences =
          LoopStepJacobianByFiniteDifference(c, 0.0, Vector::Zero(3), 1.0);
      PredictorConfig config;
      config.horizon = T;
      config.lookahead = c.predictor.lookahead;
      Predictor predictor(*c.plant, config);
      const Equilibrium point = FindEquilibrium(*c.plant, Vector::Zero(1));
      const Matrix J = ClosedLoopJacobian(predictor, point, alpha);
      const Matrix by_formula = DiscreteStepJacobian({LoopScheme::kEuler, 0.01}, J);
      // The step map is affine: the central difference is exact up to rounding of two loop
      // steps of entries of order 1-100 (a few hundred eps).
      EXPECT_LT(test::RelativeError(by_differences, by_formula), 1e-12) << "T = " << T;
    }
  }
}

TEST(DiscreteStepJacobianTest, AffineStepMapOfATrackingCaseHasOneJacobianEverywhere) {
  const ClosedLoopCase c = RampCase(0.5);
  Vector z(3);
  z << 0.7, -1.3, 2.1;
  const Matrix at_zero = LoopStepJacobianByFiniteDifference(c, 0.0, Vector::Zero(3), 1.0);
  const Matrix elsewhere = LoopStepJacobianByFiniteDifference(c, 12.34, z, 0.25);
  // Rounding of the differences, divided by steps of 0.25-0.5: a few thousand eps.
  EXPECT_LT(test::RelativeError(at_zero, elsewhere), 1e-12);
}

TEST(DiscreteStepJacobianTest, FineStepsRecoverTheContinuousGrowthRateOfProposition2) {
  // Loop dt = 1e-4 and 10000 lookahead steps: ln(rho) / dt tends to max Re eig(Phi_T) (Eq. 30).
  for (double T : {1.0, 0.5, 0.4}) {
    ClosedLoopCase c = RampCase(T);
    c.simulation.loop.step_size = 1e-4;
    c.predictor.lookahead.step_count = 10000;
    const double rate =
        std::log(SpectralRadius(LoopStepJacobianByFiniteDifference(c, 0.0, Vector::Zero(3), 1.0))) /
        1e-4;
    const double continuous =
        Eigenvalues(PositionExampleClosedLoopMatrix(-1.0, T)).real().maxCoeff();
    // Euler loop error dt |lambda|^2 / 2 ~ 3e-4 plus the lookahead's O(T / 10000) error in
    // g and dg/du, each moving the rate by well under 2e-3.
    EXPECT_NEAR(rate, continuous, 2e-3) << "T = " << T;
  }
}

// Sampled-data cases are accepted (one sample; checked in tracking_linearization_test).
TEST(DiscreteStepJacobianTest, StepOfATrackingCaseNeedsAFixedStepLoop) {
  ClosedLoopCase c = RampCase(1.0);
  c.simulation.loop.name = "cvodes-bdf";
  c.simulation.loop.step_size.reset();
  EXPECT_THROW(LoopStepJacobianByFiniteDifference(c, 0.0, Vector::Zero(3)), std::invalid_argument);
  c = RampCase(1.0);
  EXPECT_THROW(LoopStepJacobianByFiniteDifference(c, 0.0, Vector::Zero(2)), std::invalid_argument);
  c.plant = nullptr;
  EXPECT_THROW(LoopStepJacobianByFiniteDifference(c, 0.0, Vector::Zero(3)), std::invalid_argument);
}

TEST(DiscreteStepJacobianTest, StabilityFunctions) {
  const std::complex<double> z(-0.3, 0.4);
  EXPECT_EQ(StabilityFunction(LoopScheme::kEuler, z), 1.0 + z);
  const std::complex<double> taylor = 1.0 + z + z * z / 2.0 + z * z * z / 6.0 +
                                      z * z * z * z / 24.0;
  // Horner against the expanded sum: a few eps.
  EXPECT_LT(std::abs(StabilityFunction(LoopScheme::kRungeKutta4, z) - taylor), 1e-15);
  EXPECT_LT(std::abs(StabilityFunction(LoopScheme::kContinuous, z) - std::exp(z)), 1e-15);
}

TEST(DiscreteStepJacobianTest, SchemesOfLoopIntegrators) {
  EXPECT_EQ(LoopSchemeForIntegrator("euler"), LoopScheme::kEuler);
  EXPECT_EQ(LoopSchemeForIntegrator("rk4"), LoopScheme::kRungeKutta4);
  EXPECT_EQ(LoopSchemeForIntegrator("odeint-rk4"), LoopScheme::kRungeKutta4);
  EXPECT_EQ(LoopSchemeForIntegrator("cvodes-bdf"), LoopScheme::kContinuous);
  EXPECT_THROW(LoopSchemeForIntegrator("leapfrog"), std::invalid_argument);
  EXPECT_EQ(LoopSchemeName(LoopScheme::kRungeKutta4), "rk4");
}

TEST(DiscreteStepJacobianTest, RejectsBadInput) {
  const Matrix J = Matrix::Identity(2, 2);
  EXPECT_THROW(DiscreteStepJacobian({LoopScheme::kContinuous, 0.1}, J), std::invalid_argument);
  EXPECT_THROW(DiscreteStepJacobian({LoopScheme::kEuler, 0.0}, J), std::invalid_argument);
  EXPECT_THROW(DiscreteStepJacobian({LoopScheme::kEuler, 0.1}, Matrix::Zero(2, 3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
