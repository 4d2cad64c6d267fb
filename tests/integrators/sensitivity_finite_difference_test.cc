// The sensitivities of every integrator agree with central finite differences of its own map.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lookahead/integrators/integrator_config.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/unicycle_point_ahead_plant.h"
#include "test_utilities/analytic_systems.h"
#include "test_utilities/test_names.h"

namespace lookahead {
namespace {

void ExpectSensitivitiesMatchFiniteDifferences(const std::string& name, const OdeSystem& system,
                                               const Vector& x0, const Vector& u, double T) {
  IntegratorConfig config;
  config.name = name;
  // An adaptive scheme refuses a step setting (it would be ignored).
  // A fixed-step scheme refuses a tolerance (it would be ignored too).
  if (IsFixedStepIntegratorName(name)) {
    config.step_count = 40;
  } else {
    config.rtol = 1e-12;
    config.atol = 1e-12;
  }
  auto integrator = MakeIntegrator(config);
  const Eigen::Index n = x0.size();
  const Eigen::Index k = u.size();
  Vector x = x0;
  Matrix dx_dx0(n, n), dx_du(n, k);
  integrator->AdvanceWithSensitivities(system, 0.0, T, u, x, dx_dx0, dx_du);
  auto flow = [&](Vector start, const Vector& input) {
    integrator->Advance(system, 0.0, T, input, start);
    return start;
  };
  // Fixed step: the map is smooth, h = 1e-5 gives ~1e-10 differencing error. Adaptive: the map
  // is smooth only up to the tolerance (step choices change with the perturbation), so the
  // step must be large enough that rtol / h stays small: h = 1e-4 leaves 1e-8 from the noise;
  // the truncation error h^2 x''' / 6 is below 1e-6 (the unicycle's curvature scale is
  // l = 0.03, so (h / l)^2 / 6 ~ 2e-6 in the worst component).
  const bool fixed = integrator->is_fixed_step();
  const double h = fixed ? 1e-5 : 1e-4;
  const double tolerance = fixed ? 1e-8 : 1e-5;
  for (Eigen::Index j = 0; j < n; ++j) {
    Vector plus = x0, minus = x0;
    plus[j] += h;
    minus[j] -= h;
    EXPECT_LT(test::RelativeError(dx_dx0.col(j), (flow(plus, u) - flow(minus, u)) / (2 * h)),
              tolerance)
        << name << " dx/dx0 column " << j;
  }
  for (Eigen::Index j = 0; j < k; ++j) {
    Vector plus = u, minus = u;
    plus[j] += h;
    minus[j] -= h;
    EXPECT_LT(test::RelativeError(dx_du.col(j), (flow(x0, plus) - flow(x0, minus)) / (2 * h)),
              tolerance)
        << name << " dx/du column " << j;
  }
}

class SensitivityFiniteDifferenceTest : public ::testing::TestWithParam<std::string> {};

TEST_P(SensitivityFiniteDifferenceTest, Pendulum) {
  Vector x0(2);
  x0 << 0.7, -0.2;
  ExpectSensitivitiesMatchFiniteDifferences(GetParam(), InvertedPendulumPlant(), x0,
                                            Vector::Constant(1, 0.3), 1.2);
}

TEST_P(SensitivityFiniteDifferenceTest, UnicycleWithTwoInputs) {
  Vector x0(3);
  x0 << 0.1, -0.2, 0.8;
  Vector u(2);
  u << 0.05, 0.02;
  ExpectSensitivitiesMatchFiniteDifferences(GetParam(), UnicyclePointAheadPlant(0.03), x0, u, 0.6);
}

// reference-mp refuses the unicycle (written for double only); its sensitivities are checked
// against the extended-precision LTI closed form in integrators/reference_mp_integrator_test.
std::vector<std::string> DoublePrecisionIntegratorNames() {
  std::vector<std::string> names;
  for (const std::string& name : IntegratorNames()) {
    if (name != "reference-mp") names.push_back(name);
  }
  return names;
}

INSTANTIATE_TEST_SUITE_P(AllIntegrators, SensitivityFiniteDifferenceTest,
                         ::testing::ValuesIn(DoublePrecisionIntegratorNames()), [](const auto& info) { return test::GoogleTestName(info.param); });

}  // namespace
}  // namespace lookahead
