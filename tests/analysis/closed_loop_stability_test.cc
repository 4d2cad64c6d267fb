#include "lookahead/analysis/closed_loop_stability.h"

#include <cmath>

#include <gtest/gtest.h>

#include "lookahead/analysis/boundary_search.h"
#include "lookahead/analysis/envelope_growth_rate.h"
#include "lookahead/analysis/parameter_grid.h"
#include "lookahead/analysis/position_example.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/simulation/closed_loop_simulator.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {
namespace {

LookaheadSettings LookaheadWith(const std::string& name, int steps,
                                const std::string& method = "integrator") {
  LookaheadSettings settings;
  settings.integrator.name = name;
  settings.integrator.step_count = steps;
  settings.derivative_method = method;
  return settings;
}

// The crossings of the indicator in T on a log grid from 0.02 to 10.
std::vector<Crossing> CrossingsInT(ClosedLoopStabilityAnalyzer& analyzer,
                                   const LoopDiscretization& loop, double alpha) {
  return FindCrossings([&](double T) { return analyzer.Indicator(loop, T, alpha); },
                       LogGrid(0.02, 10.0, 200));
}

double CriticalHorizon(const LookaheadSettings& lookahead, const LoopDiscretization& loop,
                       double a, double alpha) {
  const LtiPlant plant = MakePositionWithDrag(a, 2.0);
  ClosedLoopStabilityAnalyzer analyzer(plant, FindEquilibrium(plant, Vector::Zero(1)), lookahead);
  const std::vector<Crossing> crossings = CrossingsInT(analyzer, loop, alpha);
  EXPECT_EQ(crossings.size(), 1u);
  return crossings.empty() ? std::nan("") : crossings.front().location;
}

TEST(ClosedLoopStabilityTest, ContinuousAnalyticBoundaryIsProposition2) {
  const LoopDiscretization continuous{LoopScheme::kContinuous, 0.0};
  for (const auto& [a, alpha] : {std::pair{-1.0, 1.0}, std::pair{0.5, 5.0}, std::pair{0.5, 1.0},
                                 std::pair{-2.0, 3.0}}) {
    const LtiPlant plant = MakePositionWithDrag(a, 2.0);
    ClosedLoopStabilityAnalyzer analyzer(plant, FindEquilibrium(plant, Vector::Zero(1)),
                                         LookaheadWith("rk4", 100, "analytic"));
    const std::vector<Crossing> crossings = CrossingsInT(analyzer, continuous, alpha);
    ASSERT_EQ(crossings.size(), 1u) << "a = " << a << ", alpha = " << alpha;
    // Root-finder tolerance 1e-12 plus the eigenvalues' rounding, ~ 100 eps |J| over a slope
    // of order 1: well below 1e-10.
    EXPECT_NEAR(crossings[0].location, 1.0 / (alpha - a), 1e-10);
    EXPECT_EQ(crossings[0].direction, -1);  // unstable below, stable above
  }
}

TEST(ClosedLoopStabilityTest, DiscreteBoundaryConvergesWithFirstOrderInTheEulerLoopStep) {
  const LookaheadSettings exact = LookaheadWith("rk4", 100, "analytic");
  const double analytic = PositionExampleCriticalHorizon(-1.0, 1.0);
  const double coarse =
      CriticalHorizon(exact, {LoopScheme::kEuler, 0.01}, -1.0, 1.0) - analytic;
  const double fine = CriticalHorizon(exact, {LoopScheme::kEuler, 0.005}, -1.0, 1.0) - analytic;
  EXPECT_GT(coarse, 0.0);  // forward Euler destabilises: the boundary moves up
  // Observed order by step halving within 0.1 of forward Euler's order 1.
  EXPECT_NEAR(std::log2(coarse / fine), 1.0, 0.1);
}

TEST(ClosedLoopStabilityTest, PositionExampleContinuousBoundaryIgnoresTheLookaheadStep) {
  // With J's last row -alpha (k1, k2, 1), Routh gives stability iff
  // (alpha - a)(dg/dx2 - a dg/du) > 1. The input perturbation (dx2, du) = (1, -a) leaves
  // x2' = a x2 + u unchanged, so every Runge-Kutta lookahead keeps x2 shifted by exactly 1 and
  // x1 moves by exactly T: dg/dx2 - a dg/du = T for any step count, and T* = 1 / (alpha - a).
  const LoopDiscretization continuous{LoopScheme::kContinuous, 0.0};
  for (const auto& [name, steps] : {std::pair{std::string("euler"), 3},
                                    std::pair{std::string("euler"), 100},
                                    std::pair{std::string("rk4"), 2}}) {
    for (const auto& [a, alpha] : {std::pair{-1.0, 1.0}, std::pair{0.5, 5.0}}) {
      // Root tolerance 1e-12 plus eigenvalue rounding (see above).
      EXPECT_NEAR(CriticalHorizon(LookaheadWith(name, steps), continuous, a, alpha),
                  1.0 / (alpha - a), 1e-10)
          << name << " " << steps << " a = " << a;
    }
  }
}

TEST(ClosedLoopStabilityTest, ContinuousBoundaryConvergesWithTheLookaheadOrder) {
  // The pendulum linearised at pi/6 (x2' = a cos(r) x1 - b x2 + u), where the lookahead step
  // does move the boundary: T*(N) -> T*(exact) with the lookahead's order.
  const double r = 3.14159265358979 / 6.0;
  Matrix A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, std::cos(r), -0.2;
  B << 0, 1;
  C << 1, 0;
  const LtiPlant plant(A, B, C);
  const Equilibrium point = FindEquilibrium(plant, Vector::Zero(1));
  const LoopDiscretization continuous{LoopScheme::kContinuous, 0.0};
  auto boundary = [&](const LookaheadSettings& lookahead) {
    ClosedLoopStabilityAnalyzer analyzer(plant, point, lookahead);
    const auto crossings = CrossingsInT(analyzer, continuous, 1.0);
    EXPECT_FALSE(crossings.empty());
    return crossings.empty() ? std::nan("") : crossings.back().location;
  };
  const double exact = boundary(LookaheadWith("rk4", 100, "analytic"));
  for (const auto& [name, order, steps] :
       {std::tuple{std::string("euler"), 1.0, 100}, std::tuple{std::string("rk4"), 4.0, 10}}) {
    const double coarse = boundary(LookaheadWith(name, steps)) - exact;
    const double fine = boundary(LookaheadWith(name, 2 * steps)) - exact;
    // Observed order by halving the lookahead step, within 0.15 of the scheme's order.
    EXPECT_NEAR(std::log2(coarse / fine), order, 0.15) << name << " " << coarse << " " << fine;
  }
}

// The envelope growth rate of the simulated paper loop (Euler dt = 0.01, Euler lookahead 100
// steps) started off the equilibrium, at horizon T.
double SimulatedGrowthRate(double T) {
  const LtiPlant plant = MakePositionWithDrag(-1.0, 2.0);
  const ConstantReference reference(Vector::Zero(1));
  const Equilibrium point = FindEquilibrium(plant, Vector::Zero(1));
  PredictorConfig config;
  config.horizon = T;
  config.lookahead.name = "euler";
  config.lookahead.step_count = 100;
  Predictor predictor(plant, config);
  NewtonFlowController controller(predictor, reference);
  SimulationConfig simulation;
  simulation.t_final = 60.0;
  Vector x0 = point.x;
  x0(0) += 1e-3;
  const SimulationResult result = Simulate(plant, controller, reference, x0, point.u, simulation);
  std::vector<double> e(result.sample_count());
  for (std::size_t i = 0; i < e.size(); ++i) e[i] = result.states(i, 0) - point.x(0);
  return FitEnvelopeGrowth(result.time, e, 20.0).rate;
}

TEST(ClosedLoopStabilityTest, SpectralRadiusCrossingIsWhereTheSimulatedEnvelopeTurns) {
  const LtiPlant plant = MakePositionWithDrag(-1.0, 2.0);
  ClosedLoopStabilityAnalyzer analyzer(plant, FindEquilibrium(plant, Vector::Zero(1)),
                                       LookaheadWith("euler", 100));
  const LoopDiscretization paper{LoopScheme::kEuler, 0.01};
  const std::vector<Crossing> crossings = CrossingsInT(analyzer, paper, 1.0);
  ASSERT_EQ(crossings.size(), 1u);
  const double T_star = crossings[0].location;
  for (const double offset : {-0.01, 0.01}) {
    const double simulated = SimulatedGrowthRate(T_star + offset);
    const double predicted = analyzer.GrowthRate(paper, T_star + offset, 1.0);
    EXPECT_EQ(simulated > 0.0, offset < 0.0) << "T = " << T_star + offset;
    // The fit sees the dominant pair plus what is left of the faster modes after 20 s
    // (e^{-20 * 1.5} relative): agreement to 5% of the rate.
    EXPECT_NEAR(simulated, predicted, 0.05 * std::abs(predicted)) << "T = " << T_star + offset;
  }
}

TEST(ClosedLoopStabilityTest, CloneAndBadInput) {
  const LtiPlant plant = MakePositionWithDrag(-1.0, 2.0);
  ClosedLoopStabilityAnalyzer analyzer(plant, FindEquilibrium(plant, Vector::Zero(1)),
                                       LookaheadWith("euler", 50));
  auto clone = analyzer.Clone();
  const LoopDiscretization loop{LoopScheme::kRungeKutta4, 0.05};
  EXPECT_EQ(clone->SpectralRadius(loop, 0.7, 2.0), analyzer.SpectralRadius(loop, 0.7, 2.0));
  EXPECT_THROW(analyzer.Indicator(loop, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(analyzer.Indicator(loop, 1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(ClosedLoopStabilityAnalyzer(plant, Equilibrium{Vector::Zero(1), Vector::Zero(1)},
                                           LookaheadWith("euler", 50)),
               std::invalid_argument);
  LookaheadSettings bad = LookaheadWith("euler", 50);
  bad.derivative_method = "guess";
  EXPECT_THROW(ClosedLoopStabilityAnalyzer(plant, FindEquilibrium(plant, Vector::Zero(1)), bad),
               std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
