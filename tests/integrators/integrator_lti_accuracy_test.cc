// g(u) = C x(T) and dg/du = C dx/du of every integrator against the LTI closed form
// (block matrix exponential, paper Eqs. 17-18), on the position example and a random plant.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "lookahead/analysis/lti_closed_form.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/analytic_systems.h"
#include "test_utilities/test_names.h"

namespace lookahead {
namespace {

struct AccuracyCase {
  std::string name;
  int step_count;    // fixed-step schemes
  int order;         // fixed-step schemes: tolerance = kErrorConstant h^order; adaptive: 0
  double tolerance;  // adaptive schemes: relative, on g and dg/du
};

// Fixed-step global error is C h^p. For these plants and T <= 3, C stays below 10: the
// eigenvalues are at most 3 in modulus and the unstable a = 0.5 case grows by e^{1.5} ~ 4.5.
constexpr double kErrorConstant = 10.0;

void ExpectPredictionMatchesClosedForm(const AccuracyCase& c, const LtiPlant& plant,
                                       const Vector& x0, const Vector& u, double T) {
  IntegratorConfig config;
  config.name = c.name;
  // An adaptive scheme refuses a step setting (it would be ignored).
  // A fixed-step scheme refuses a tolerance (it would be ignored too).
  if (IsFixedStepIntegratorName(c.name)) {
    config.step_count = c.step_count;
  } else {
    config.rtol = 1e-10;
    config.atol = 1e-12;
  }
  auto integrator = MakeIntegrator(config);
  const double tolerance =
      c.order > 0 ? kErrorConstant * std::pow(T / c.step_count, c.order) : c.tolerance;
  const Eigen::Index n = plant.state_dimension();
  const Eigen::Index k = plant.input_dimension();
  Vector x = x0;
  Matrix dx_dx0(n, n), dx_du(n, k);
  integrator->AdvanceWithSensitivities(plant, 0.0, T, u, x, dx_dx0, dx_du);
  const LtiPrediction exact = PredictLti(plant, x0, u, T);
  const Vector g = plant.C() * x;
  const Matrix dg_du = plant.C() * dx_du;
  EXPECT_LT(test::RelativeError(g, exact.g), tolerance) << c.name << " " << plant.name()
                                                          << " T = " << T;
  EXPECT_LT(test::RelativeError(dg_du, exact.dg_du), tolerance)
      << c.name << " " << plant.name() << " T = " << T;
  EXPECT_LT(test::RelativeError(plant.C() * dx_dx0, exact.dg_dx), tolerance)
      << c.name << " " << plant.name() << " T = " << T;
}

class IntegratorLtiAccuracyTest : public ::testing::TestWithParam<AccuracyCase> {};

TEST_P(IntegratorLtiAccuracyTest, PositionExample) {
  Vector x0(2);
  x0 << 0.3, -0.7;
  for (double a : {-1.0, 0.5}) {
    for (double T : {0.5, 1.0, 3.0}) {
      ExpectPredictionMatchesClosedForm(GetParam(), MakePositionWithDrag(a, 2.0), x0,
                                        Vector::Constant(1, 1.5), T);
    }
  }
}

TEST_P(IntegratorLtiAccuracyTest, RandomStableFourStateTwoInputPlant) {
  const LtiPlant plant = MakeRandomStableLti(4, 2, 2024u);
  const Vector x0 = Vector::LinSpaced(4, -1.0, 1.0);
  Vector u(2);
  u << 0.4, -0.9;
  for (double T : {0.5, 1.0, 3.0}) ExpectPredictionMatchesClosedForm(GetParam(), plant, x0, u, T);
}

// Adaptive at rtol 1e-10: 1e-8, the acceptance bound for CVODES dg/du.
INSTANTIATE_TEST_SUITE_P(
    AllIntegrators, IntegratorLtiAccuracyTest,
    ::testing::Values(AccuracyCase{"euler", 10000, 1, 0.0}, AccuracyCase{"rk4", 200, 4, 0.0},
                      AccuracyCase{"odeint-rk4", 200, 4, 0.0},
                      AccuracyCase{"cvodes-bdf", 0, 0, 1e-8},
                      AccuracyCase{"cvodes-adams", 0, 0, 1e-8},
                      AccuracyCase{"odeint-dopri5", 0, 0, 1e-8},
                      AccuracyCase{"odeint-rk78", 0, 0, 1e-8},
                      AccuracyCase{"odeint-bulirsch-stoer", 0, 0, 1e-8},
                      AccuracyCase{"reference-mp", 0, 0, 1e-8}),
    [](const auto& info) { return test::GoogleTestName(info.param.name); });

}  // namespace
}  // namespace lookahead
