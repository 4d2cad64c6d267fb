#include "lookahead/analysis/closed_loop_jacobian.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "lookahead/analysis/lti_closed_form.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/simulation/closed_loop_system.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/analytic_systems.h"
#include "test_utilities/discrete_lti_flow.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::kEps;

PredictorConfig PredictorWith(double T, const std::string& name, int steps,
                              const std::string& method = "integrator") {
  PredictorConfig config;
  config.horizon = T;
  config.lookahead.name = name;
  config.lookahead.step_count = steps;
  config.derivative_method = method;
  return config;
}

TEST(ClosedLoopJacobianTest, AnalyticLtiIsPhiT) {
  for (const double a : {-1.0, 0.5, 2.0}) {
    for (const double alpha : {1.0, 5.0}) {
      const LtiPlant plant = MakePositionWithDrag(a, 2.0);
      const Equilibrium point = FindEquilibrium(plant, Vector::Zero(1));
      Predictor predictor(plant, PredictorWith(0.7, "rk4", 100, "analytic"));
      const Matrix J = ClosedLoopJacobian(predictor, point, alpha);
      const Matrix phi = LtiClosedLoopMatrix(plant, 0.7, alpha);
      // Same closed form, the inverse of C Gamma_T taken by LU instead of Psi_T: a few eps of
      // the entries' size.
      EXPECT_LT(test::RelativeError(J, phi), 64 * kEps) << "a = " << a << ", alpha = " << alpha;
    }
  }
}

TEST(ClosedLoopJacobianTest, EulerLookaheadMatchesTheDiscreteClosedForm) {
  // J of the Euler lookahead from R(hM)^N (test utility, independent of the integrators).
  const double a = -1.0, T = 0.6, alpha = 2.0;
  const int steps = 37;
  const LtiPlant plant = MakePositionWithDrag(a, 2.0);
  const Equilibrium point = FindEquilibrium(plant, Vector::Zero(1));
  Predictor predictor(plant, PredictorWith(T, "euler", steps));
  const Matrix J = ClosedLoopJacobian(predictor, point, alpha);
  const Matrix P = test::DiscreteLtiPropagator(plant, T, steps, 1);
  const double dg_du = (plant.C() * P.block(0, 2, 2, 1))(0, 0);
  const Matrix dg_dx = plant.C() * P.block(0, 0, 2, 2);
  Matrix expected(3, 3);
  expected << 0, 1, 0, 0, a, 1, -alpha * dg_dx(0, 0) / dg_du, -alpha * dg_dx(0, 1) / dg_du,
      -alpha;
  // Both are products of 37 Euler steps: rounding of about N eps relative.
  EXPECT_LT(test::RelativeError(J, expected), 1e3 * kEps);
}

TEST(ClosedLoopJacobianTest, ConvergesToPhiTWithTheLookaheadOrder) {
  const double T = 0.5, alpha = 1.0;
  const LtiPlant plant = MakePositionWithDrag(-1.0, 2.0);
  const Equilibrium point = FindEquilibrium(plant, Vector::Zero(1));
  const Matrix phi = LtiClosedLoopMatrix(plant, T, alpha);
  for (const auto& [name, order] : {std::pair{std::string("euler"), 1.0},
                                    std::pair{std::string("rk4"), 4.0}}) {
    Predictor coarse(plant, PredictorWith(T, name, 20));
    Predictor fine(plant, PredictorWith(T, name, 40));
    const double error_coarse = test::RelativeError(ClosedLoopJacobian(coarse, point, alpha), phi);
    const double error_fine = test::RelativeError(ClosedLoopJacobian(fine, point, alpha), phi);
    // Observed order by step halving within 0.1 of the scheme's order.
    EXPECT_NEAR(std::log2(error_coarse / error_fine), order, 0.1) << name;
  }
}

TEST(ClosedLoopJacobianTest, PendulumMatchesFiniteDifferencesOfTheClosedLoopRhs) {
  // Central differences of F(z) = (f, alpha (dg/du)^{-1} (r - g)) at the equilibrium, through
  // the library's ClosedLoopSystem: this includes the derivative of (dg/du)^{-1}, which
  // vanishes at the equilibrium, so both must agree.
  const InvertedPendulumPlant plant(1.0, 0.2);
  const double r = std::numbers::pi / 6.0, alpha = 8.0, T = 0.4;
  const Equilibrium point = FindEquilibrium(plant, Vector::Constant(1, r));
  Predictor predictor(plant, PredictorWith(T, "rk4", 50));
  const Matrix J = ClosedLoopJacobian(predictor, point, alpha);
  const ConstantReference reference(Vector::Constant(1, r));
  ControllerConfig controller_config;
  controller_config.gain = GainSchedule(alpha);
  NewtonFlowController controller(predictor, reference, controller_config);
  const ClosedLoopSystem system(controller);
  Vector z(3);
  z << point.x, point.u;
  Matrix fd(3, 3);
  Vector plus(3), minus(3), f_plus(3), f_minus(3);
  const Vector none(0);
  const double h = 1e-5;
  for (int j = 0; j < 3; ++j) {
    plus = z;
    minus = z;
    plus(j) += h;
    minus(j) -= h;
    system.Dynamics(0.0, plus, none, f_plus);
    system.Dynamics(0.0, minus, none, f_minus);
    fd.col(j) = (f_plus - f_minus) / (plus(j) - minus(j));
  }
  // Central differences: truncation O(h^2 |F'''|) ~ 1e-9 plus rounding eps |F| / h ~ 1e-10,
  // relative to |J| ~ 10.
  EXPECT_LT(test::RelativeError(fd, J), 1e-8);
}

TEST(ClosedLoopJacobianTest, RejectsBadInput) {
  const LtiPlant plant = MakePositionWithDrag(-1.0, 2.0);
  Predictor predictor(plant, PredictorWith(1.0, "euler", 10));
  const Equilibrium wrong{Vector::Zero(3), Vector::Zero(1)};
  EXPECT_THROW(ClosedLoopJacobian(predictor, wrong, 1.0), std::invalid_argument);
  const Equilibrium point = FindEquilibrium(plant, Vector::Zero(1));
  EXPECT_THROW(ClosedLoopJacobian(predictor, point, 0.0), std::invalid_argument);
  const ClosedLoopLinearization linearization = LinearizeClosedLoop(predictor, point);
  Matrix too_small(2, 2);
  EXPECT_THROW(AssembleClosedLoopJacobian(linearization, 1.0, too_small), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
