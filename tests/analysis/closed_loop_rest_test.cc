// The rest point of a closed loop with and without model mismatch: the plant's equilibrium
// when the model is the plant, and the closed form of a scalar LTI loop under mismatch.

#include "lookahead/analysis/closed_loop_rest.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "lookahead/analysis/equilibrium.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {
namespace {

ClosedLoopCase ConstantTargetCase(std::shared_ptr<const Plant> plant, double r, double T) {
  ClosedLoopCase c;
  c.plant = std::move(plant);
  c.reference = std::make_shared<const ConstantReference>(Vector::Constant(1, r));
  c.predictor.horizon = T;
  return c;
}

LtiPlant ScalarPlant(double a) {
  return LtiPlant(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, 1.0),
                  Matrix::Constant(1, 1, 1.0));
}

// Without mismatch the controller rests where the plant does: f = 0 and h(x) = r.
TEST(ClosedLoopRestTest, WithoutMismatchTheRestIsThePlantsEquilibrium) {
  auto plant = std::make_shared<const InvertedPendulumPlant>(1.0, 0.2);
  const ClosedLoopCase c = ConstantTargetCase(plant, M_PI / 6.0, 2.0);
  const ClosedLoopRest rest = FindClosedLoopRest(c);
  const Equilibrium equilibrium = FindEquilibrium(*plant, Vector::Constant(1, M_PI / 6.0));
  // Newton converges to |F| <= 1e-11 with a central-difference Jacobian: z to about 1e-10.
  EXPECT_NEAR(rest.z(0), equilibrium.x(0), 1e-10);
  EXPECT_NEAR(rest.z(1), equilibrium.x(1), 1e-10);
  EXPECT_NEAR(rest.z(2), equilibrium.u(0), 1e-10);
  EXPECT_NEAR(rest.output(0), M_PI / 6.0, 1e-10);
  EXPECT_LE(rest.residual, 1e-11 * std::max(1.0, rest.z.lpNorm<Eigen::Infinity>()));
}

// Plant x' = a_p x + u, model x' = a_m x + u, y = x, exact lookahead: at rest u = -a_p x and
// g_model = e^{a_m T} x + (e^{a_m T} - 1) / a_m u = r, so x* = r / (e^{a_m T} - a_p (e^{a_m T}
// - 1) / a_m): a steady-state error r - x* that vanishes for a_p = a_m. The loop's Jacobian is
// [[a_p, 1], [-alpha G_x / G_u, -alpha]] with G_x = e^{a_m T}, G_u = (e^{a_m T} - 1) / a_m.
TEST(ClosedLoopRestTest, ScalarLtiMismatchMatchesTheClosedForm) {
  const double a_plant = -0.5, a_model = -1.0, T = 0.8, r = 2.0, alpha = 3.0;
  ClosedLoopCase c = ConstantTargetCase(std::make_shared<const LtiPlant>(ScalarPlant(a_plant)),
                                        r, T);
  c.model = std::make_shared<const LtiPlant>(ScalarPlant(a_model));
  c.predictor.derivative_method = "analytic";
  c.controller.gain = GainSchedule(alpha);
  const ClosedLoopRest rest = FindClosedLoopRest(c);
  const double e = std::exp(a_model * T);
  const double g_u = (e - 1.0) / a_model;
  const double x_star = r / (e - a_plant * g_u);
  EXPECT_NEAR(rest.z(0), x_star, 1e-10 * std::abs(x_star));
  EXPECT_NEAR(rest.z(1), -a_plant * x_star, 1e-10 * std::abs(x_star));
  EXPECT_GT(std::abs(rest.output(0) - r), 0.1);  // the mismatch's steady-state error
  // Central differences of an affine F: exact up to rounding, eps |F| / h ~ 1e-10.
  EXPECT_NEAR(rest.jacobian(0, 0), a_plant, 1e-8);
  EXPECT_NEAR(rest.jacobian(0, 1), 1.0, 1e-8);
  EXPECT_NEAR(rest.jacobian(1, 0), -alpha * e / g_u, 1e-7);
  EXPECT_NEAR(rest.jacobian(1, 1), -alpha, 1e-7);
}

TEST(ClosedLoopRestTest, BadOptionsAreRefusedByName) {
  const ClosedLoopCase c = ConstantTargetCase(
      std::make_shared<const InvertedPendulumPlant>(1.0, 0.2), 0.5, 2.0);
  ClosedLoopRestOptions options;
  options.initial_z = Vector::Zero(2);
  EXPECT_THROW(FindClosedLoopRest(c, options), std::invalid_argument);
  options = {};
  options.tolerance = 0.0;
  EXPECT_THROW(FindClosedLoopRest(c, options), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
