#include "lookahead/analysis/discrete_step_jacobian.h"

#include <numbers>

#include <gtest/gtest.h>

#include "lookahead/analysis/closed_loop_jacobian.h"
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
