// Seeded property tests on random Hurwitz LTI plants (n up to 6, k up to 3): Lemma 1, Lemma 2
// and the integrators against the closed form.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "lookahead/analysis/lti_closed_form.h"
#include "lookahead/analysis/spectral.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/closed_loop_simulator.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/analytic_systems.h"

namespace lookahead {
namespace {

constexpr int kCases = 40;

struct RandomCase {
  LtiPlant plant;
  Vector x0;
  Vector u;
};

RandomCase MakeCase(unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_int_distribution<int> state_size(1, 6);
  const int n = state_size(generator);
  std::uniform_int_distribution<int> input_size(1, std::min(3, n));
  const int k = input_size(generator);
  std::normal_distribution<double> normal(0.0, 1.0);
  Vector x0(n), u(k);
  for (int i = 0; i < n; ++i) x0[i] = normal(generator);
  for (int i = 0; i < k; ++i) u[i] = normal(generator);
  return {MakeRandomStableLti(n, k, 1000u + seed), x0, u};
}

TEST(RandomLtiPropertyTest, LemmaOnePhiIsHurwitzForLargeHorizons) {
  // A Hurwitz with real parts <= -0.5: at T = 60, e^{AT} ~ e^{-30}, so Phi_T is within ~1e-13 (times
  // the gains) of [[A, B], [0, -I]], whose spectrum is that of A and -1.
  for (unsigned seed = 0; seed < kCases; ++seed) {
    const RandomCase c = MakeCase(seed);
    EXPECT_TRUE(IsHurwitz(LtiClosedLoopMatrix(c.plant, 60.0))) << "seed " << seed;
  }
}

TEST(RandomLtiPropertyTest, LemmaTwoConstantTargetIsTrackedWhenPhiIsHurwitz) {
  // For every random plant and horizon T with Phi_T Hurwitz, the simulated closed loop (analytic
  // lookahead, rk4 loop) drives y to a constant target. Run length: 30 time constants of the
  // slowest closed-loop mode, so the transient has decayed by e^{-30} ~ 1e-13 (times a
  // non-normal growth factor well below 1e6 for these plants): |y - r| < 1e-6 (1 + |r|).
  int tested = 0;
  for (unsigned seed = 0; seed < kCases && tested < 12; ++seed) {
    const RandomCase c = MakeCase(seed);
    for (double T : {1.0, 3.0, 10.0}) {
      const Matrix phi = LtiClosedLoopMatrix(c.plant, T);
      const double abscissa = SpectralAbscissa(phi);
      if (!(abscissa < -0.05)) continue;  // not Hurwitz, or too slow to simulate cheaply
      PredictorConfig predictor_config;
      predictor_config.horizon = T;
      predictor_config.derivative_method = "analytic";
      Predictor predictor(c.plant, predictor_config);
      const ConstantReference reference(c.u);  // a random constant target of size k
      NewtonFlowController controller(predictor, reference);
      SimulationConfig simulation;
      simulation.t_final = 30.0 / -abscissa;
      simulation.output_step = simulation.t_final / 10.0;
      simulation.loop.name = "rk4";
      // rk4 is stable on the loop for dt |lambda| < 2.78; the fastest modes are ~ -3 and -1.
      const double fastest = SpectralRadius(phi);
      simulation.loop.step_size = std::min(0.05, 1.0 / fastest);
      const SimulationResult result =
          Simulate(c.plant, controller, reference, c.x0, Vector::Zero(c.u.size()), simulation);
      ASSERT_FALSE(result.diverged) << "seed " << seed << " T " << T;
      const Vector y = result.outputs.bottomRows(1).transpose();
      EXPECT_LT((y - c.u).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + c.u.cwiseAbs().maxCoeff()))
          << "seed " << seed << " T " << T << " n " << c.plant.state_dimension();
      ++tested;
    }
  }
  EXPECT_GE(tested, 12);
}

TEST(RandomLtiPropertyTest, IntegratorsMatchTheClosedForm) {
  // rk4 with 400 steps over T <= 2 (h = 5e-3, |lambda| <= 3): global error ~ 10 h^4 ~ 6e-9;
  // CVODES and dopri5 at rtol 1e-10 within 1e-8 (100 x the tolerance, as in the unit tests).
  for (unsigned seed = 0; seed < kCases; seed += 2) {
    const RandomCase c = MakeCase(seed);
    const double T = 0.5 + 1.5 * (seed % 3) / 2.0;
    const LtiPrediction exact = PredictLti(c.plant, c.x0, c.u, T);
    for (const std::string name : {"rk4", "cvodes-bdf", "odeint-dopri5"}) {
      IntegratorConfig config;
      config.name = name;
      // An adaptive scheme refuses a step setting (it would be ignored).
      // A fixed-step scheme refuses a tolerance (it would be ignored too).
      if (IsFixedStepIntegratorName(name)) {
        config.step_count = 400;
      } else {
        config.rtol = 1e-10;
        config.atol = 1e-12;
      }
      auto integrator = MakeIntegrator(config);
      const Eigen::Index n = c.x0.size();
      const Eigen::Index k = c.u.size();
      Vector x = c.x0;
      Matrix dx_dx0(n, n), dx_du(n, k);
      integrator->AdvanceWithSensitivities(c.plant, 0.0, T, c.u, x, dx_dx0, dx_du);
      EXPECT_LT(test::RelativeError(c.plant.C() * x, exact.g), 1e-8) << name << " seed " << seed;
      EXPECT_LT(test::RelativeError(c.plant.C() * dx_du, exact.dg_du), 1e-8)
          << name << " seed " << seed;
      EXPECT_LT(test::RelativeError(c.plant.C() * dx_dx0, exact.dg_dx), 1e-8)
          << name << " seed " << seed;
    }
  }
}

}  // namespace
}  // namespace lookahead
