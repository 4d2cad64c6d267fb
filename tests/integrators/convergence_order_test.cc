// Observed convergence order by step halving (fixed-step schemes) and global error against the
// tolerance (adaptive schemes), for the state and the sensitivities, on the nonlinear pendulum.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lookahead/integrators/integrator_config.h"
#include "lookahead/integrators/integrator_registry.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "test_utilities/analytic_systems.h"
#include "test_utilities/test_names.h"

namespace lookahead {
namespace {

struct Solution {
  Vector x;
  Matrix dx_dx0;
  Matrix dx_du;
};

constexpr double kHorizon = 1.0;

Solution Solve(const IntegratorConfig& config) {
  const InvertedPendulumPlant pendulum;
  auto integrator = MakeIntegrator(config);
  Solution s{Vector(2), Matrix(2, 2), Matrix(2, 1)};
  s.x << 0.5, 0.0;
  integrator->AdvanceWithSensitivities(pendulum, 0.0, kHorizon, Vector::Constant(1, 0.2), s.x,
                                       s.dx_dx0, s.dx_du);
  return s;
}

/// Reference: RK4 with 4000 steps (error ~ h^4 = 4e-15, below every error measured here).
const Solution& Reference() {
  static const Solution reference = [] {
    IntegratorConfig config;
    config.name = "rk4";
    config.step_count = 4000;
    return Solve(config);
  }();
  return reference;
}

struct Errors {
  double state;
  double dx_dx0;
  double dx_du;
};

Errors ErrorsOf(const Solution& s) {
  const Solution& r = Reference();
  return {test::RelativeError(s.x, r.x), test::RelativeError(s.dx_dx0, r.dx_dx0),
          test::RelativeError(s.dx_du, r.dx_du)};
}

struct OrderCase {
  std::string name;
  int nominal_order;
  int first_step_count;  // start of the asymptotic range, above round-off at the finest
};

class FixedStepOrderTest : public ::testing::TestWithParam<OrderCase> {};

TEST_P(FixedStepOrderTest, ObservedOrderByStepHalvingIsNominal) {
  const OrderCase& c = GetParam();
  IntegratorConfig config;
  config.name = c.name;
  std::vector<Errors> errors;
  for (int steps = c.first_step_count; steps <= 8 * c.first_step_count; steps *= 2) {
    config.step_count = steps;
    errors.push_back(ErrorsOf(Solve(config)));
  }
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    // order = log2(e(h) / e(h/2)); within 0.1 of nominal, as required.
    EXPECT_NEAR(std::log2(errors[i].state / errors[i + 1].state), c.nominal_order, 0.1)
        << c.name << " state, pair " << i;
    EXPECT_NEAR(std::log2(errors[i].dx_dx0 / errors[i + 1].dx_dx0), c.nominal_order, 0.1)
        << c.name << " dx/dx0, pair " << i;
    EXPECT_NEAR(std::log2(errors[i].dx_du / errors[i + 1].dx_du), c.nominal_order, 0.1)
        << c.name << " dx/du, pair " << i;
  }
}

// Every fixed-step scheme of the registry against its declared order (a new scheme is fitted
// with no edit here). The step halving starts where the error is asymptotic and, at 8 times
// the steps, still far above round-off on this unit interval: 80 steps for first order, 8 for
// fourth and above (RK4 at 64 steps: error ~ 1e-9).
std::vector<OrderCase> RegistryOrderCases() {
  std::vector<OrderCase> cases;
  for (const IntegratorEntry& entry : IntegratorRegistry()) {
    if (!entry.fixed_step) continue;
    cases.push_back({entry.name, entry.order, entry.order >= 4 ? 8 : 80});
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(FixedStep, FixedStepOrderTest, ::testing::ValuesIn(RegistryOrderCases()),
                         [](const auto& info) { return test::GoogleTestName(info.param.name); });

class AdaptiveAccuracyTest : public ::testing::TestWithParam<std::string> {};

TEST_P(AdaptiveAccuracyTest, GlobalErrorIsASmallMultipleOfTheTolerance) {
  // Local error control at rtol bounds each step's error; over this non-stiff unit interval
  // the global error stays within 100 x rtol (a usual factor for step-size controllers).
  for (double rtol : {1e-6, 1e-8, 1e-10}) {
    IntegratorConfig config;
    config.name = GetParam();
    config.rtol = rtol;
    config.atol = rtol;
    const Errors e = ErrorsOf(Solve(config));
    EXPECT_LT(e.state, 100 * rtol) << GetParam() << " rtol " << rtol;
    EXPECT_LT(e.dx_dx0, 100 * rtol) << GetParam() << " rtol " << rtol;
    EXPECT_LT(e.dx_du, 100 * rtol) << GetParam() << " rtol " << rtol;
  }
}

// Every adaptive scheme of the registry in double precision (reference-mp: its own test).
std::vector<std::string> RegistryAdaptiveNames() {
  std::vector<std::string> names;
  for (const IntegratorEntry& entry : IntegratorRegistry()) {
    if (!entry.fixed_step && !entry.needs_extended_precision_model) names.push_back(entry.name);
  }
  return names;
}

INSTANTIATE_TEST_SUITE_P(Adaptive, AdaptiveAccuracyTest, ::testing::ValuesIn(RegistryAdaptiveNames()),
                         [](const auto& info) { return test::GoogleTestName(info.param); });

}  // namespace
}  // namespace lookahead
