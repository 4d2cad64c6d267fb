// The tracking boundary (FindTrackingBoundaries): on an LTI plant with a sinusoidal reference
// it is the boundary at rest (FindCaseBoundaries, and the closed form T* = 1/(alpha - a) of the
// continuous loop) within the window's transient term; on the pendulum sine of paper Fig. 5 the
// largest exponent changes sign once between alpha = 1 and 20 at T = 0.15, confirmed by
// simulation on both sides; bad specs are refused by name.

#include "lookahead/analysis/tracking_boundary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "lookahead/analysis/spectral.h"
#include "lookahead/analysis/tracking_linearization.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {
namespace {

constexpr double kDragA = -0.6;
constexpr double kDragAlpha = 4.0;

// y' = v, v' = a v + u (a = -0.6, not a shipped case) following 0.2 + 0.5 sin(0.9 t).
ClosedLoopCase DragSineCase(const std::string& loop, double dt) {
  ClosedLoopCase c;
  c.label = "drag sine";
  Matrix A(2, 2), B(2, 1), C(1, 2);
  A << 0.0, 1.0, 0.0, kDragA;
  B << 0.0, 1.0;
  C << 1.0, 0.0;
  c.plant = std::make_shared<const LtiPlant>(A, B, C, "drag");
  c.reference = std::make_shared<const SinusoidReference>(Vector::Constant(1, 0.2),
                                                          Vector::Constant(1, 0.5), 0.9);
  c.predictor.lookahead.step_count = 20;  // the test's cost; any lookahead gives an LTI loop
  c.simulation.loop.name = loop;
  c.simulation.loop.step_size = dt;
  c.simulation.output_step = dt;
  c.simulation.t_final = 30.0;
  c.error_window = {0.0, 30.0};
  return c;
}

TrackingBoundarySpec DragSpec(const std::string& loop, double dt) {
  TrackingBoundarySpec spec;
  spec.base = DragSineCase(loop, dt);
  spec.window = {10.0, 30.0};
  spec.alpha = kDragAlpha;
  spec.T = 0.2;
  spec.T_range = {0.1, 0.5, 5, false};
  spec.alpha_range = {2.0, 8.0, 5, false};
  spec.search = {0.0, 1e-5, 100, false};
  // The sides at p* (1 -+ 5 %): the crossing of lambda_1 over a 20 s window sits within the
  // transient term of the rest boundary, of the order of 1-2 % here (checked below), so 2 %
  // sides may both fall on one side of the true boundary that the simulations see.
  spec.confirmation.relative_offset = 0.05;
  spec.confirmation.fit_start = 10.0;
  return spec;
}

// The growth rate per unit time of an LTI loop at rest: log rho of its constant step map / dt.
double RestRate(const ClosedLoopCase& c, double T, double alpha, double dt) {
  TrackingLinearization linearization(TrackingCaseAt(c, T, alpha));
  Vector next(3);
  Matrix jacobian(3, 3);
  linearization.Step(0.0, Vector::Zero(3), next, jacobian);
  return std::log(SpectralRadius(jacobian)) / dt;
}

TEST(TrackingBoundary, LtiSineBoundaryIsTheRestBoundaryWithinTheTransientTerm) {
  // RK4 loop, dt = 0.02: its rest boundary differs from the continuous 1/(alpha - a) by
  // O(dt^5) (studies/FINDINGS.md), far below the transient term checked here.
  const double dt = 0.02;
  const TrackingBoundarySpec spec = DragSpec("rk4", dt);
  const std::vector<TrackingBoundaryRow> rows = FindTrackingBoundaries(spec);
  ASSERT_EQ(rows.size(), 2u);
  const double window = spec.window[1] - spec.window[0];
  // In T at alpha = 4: T* = 1/(4.6).
  ASSERT_EQ(rows[0].crossings.size(), 1u);
  const Crossing& in_T = rows[0].crossings[0];
  EXPECT_EQ(in_T.direction, -1);  // stable above T* (Proposition 2: T > 1/(alpha - a))
  // lambda_1 = rest rate + O(1/window) (the eigenvector basis' conditioning, as in
  // tracking_lyapunov_test): the rest rate at the tracking T* is within that term,
  const double rate = RestRate(spec.base, in_T.location, kDragAlpha, dt);
  EXPECT_LT(std::abs(rate) * window, 5.0) << rate;
  // and T* moves by that rate over the rate's slope in T, measured here by a difference.
  const double T_star = 1.0 / (kDragAlpha - kDragA);
  const double slope = (RestRate(spec.base, T_star + 1e-4, kDragAlpha, dt) -
                        RestRate(spec.base, T_star - 1e-4, kDragAlpha, dt)) / 2e-4;
  EXPECT_NEAR(in_T.location, T_star, 5.0 / window / std::abs(slope));
  EXPECT_TRUE(rows[0].checks[0].simulated);
  EXPECT_TRUE(rows[0].checks[0].confirmed);
  // In alpha at T = 0.2: alpha* = 1/T + a = 4.4, stable above.
  ASSERT_EQ(rows[1].crossings.size(), 1u);
  EXPECT_EQ(rows[1].crossings[0].direction, -1);
  const double alpha_star = 1.0 / spec.T + kDragA;
  const double alpha_slope = (RestRate(spec.base, spec.T, alpha_star + 1e-4, dt) -
                              RestRate(spec.base, spec.T, alpha_star - 1e-4, dt)) / 2e-4;
  EXPECT_NEAR(rows[1].crossings[0].location, alpha_star, 5.0 / window / std::abs(alpha_slope));
  EXPECT_TRUE(rows[1].checks[0].confirmed);
}

TEST(TrackingBoundary, LtiSineEulerLoopMatchesItsOwnRestRateNotTheContinuousOne) {
  // The paper's Euler loop moves T* by O(dt) (0.5 -> 0.52 at dt = 0.01, a = -1): the tracking
  // boundary follows the simulated loop's rest rate, which is what the search must see.
  const double dt = 0.02;
  TrackingBoundarySpec spec = DragSpec("euler", dt);
  spec.confirmation.enabled = false;
  const TrackingBoundaryRow row = FindTrackingBoundary(spec, BoundaryParameter::kHorizon);
  ASSERT_EQ(row.crossings.size(), 1u);
  const double window = spec.window[1] - spec.window[0];
  EXPECT_LT(std::abs(RestRate(spec.base, row.crossings[0].location, kDragAlpha, dt)) * window,
            5.0);
  EXPECT_TRUE(row.checks.size() == 1 && !row.checks[0].simulated);
}

TEST(TrackingBoundary, PendulumSineFindsOneConfirmedCrossingInAlphaAtT015) {
  // Paper Fig. 5: pendulum (a = 1, b = 0.2) following pi/6 + (pi/8) sin t, T = 0.15, the
  // paper's Euler loop and lookahead; exponents over [5, 25] s.
  TrackingBoundarySpec spec;
  spec.base.plant = std::make_shared<const InvertedPendulumPlant>(1.0, 0.2);
  spec.base.reference = std::make_shared<const SinusoidReference>(
      Vector::Constant(1, M_PI / 6.0), Vector::Constant(1, M_PI / 8.0), 1.0);
  spec.base.simulation.t_final = 25.0;
  spec.base.error_window = {0.0, 25.0};
  spec.window = {5.0, 25.0};
  spec.T = 0.15;
  spec.alpha_range = {1.0, 20.0, 5, true};
  spec.search = {0.0, 1e-3, 40, false};
  const TrackingBoundaryRow row = FindTrackingBoundary(spec, BoundaryParameter::kAlpha);
  EXPECT_GT(row.largest_exponent.front(), 0.0);  // alpha = 1 loses the reference
  EXPECT_LT(row.largest_exponent.back(), 0.0);   // alpha = 20 tracks it
  ASSERT_EQ(row.crossings.size(), 1u);
  EXPECT_EQ(row.crossings[0].direction, -1);
  // Above the boundary at rest of the mean target pi/6 (6.51 for the continuous loop,
  // studies/FINDINGS.md) and below alpha = 10, where lambda_1 = -0.49 over [5, 35] s.
  EXPECT_GT(row.crossings[0].location, 6.5);
  EXPECT_LT(row.crossings[0].location, 10.0);
  ASSERT_TRUE(row.checks[0].simulated);
  EXPECT_GT(row.checks[0].growth_rate_below, 0.0);
  EXPECT_LT(row.checks[0].growth_rate_above, 0.0);
  EXPECT_TRUE(row.checks[0].confirmed);
}

TEST(TrackingBoundary, BadSpecsAreRefusedByName) {
  auto refused = [](const TrackingBoundarySpec& spec, const std::string& field) {
    try {
      FindTrackingBoundaries(spec);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what()).find(field) != std::string::npos;
    }
    return false;
  };
  TrackingBoundarySpec spec = DragSpec("euler", 0.02);
  spec.T_range.min = 0.0;
  EXPECT_TRUE(refused(spec, "T_range.min"));
  spec = DragSpec("euler", 0.02);
  spec.alpha_range.points = 1;
  EXPECT_TRUE(refused(spec, "alpha_range.points"));
  spec = DragSpec("euler", 0.02);
  spec.confirmation.fit_start = 40.0;
  EXPECT_TRUE(refused(spec, "confirmation.fit_start"));
  spec = DragSpec("euler", 0.02);
  spec.window = {0.0, 50.0};
  EXPECT_TRUE(refused(spec, "window[1]"));
  spec = DragSpec("euler", 0.02);
  spec.threads = -1;
  EXPECT_TRUE(refused(spec, "threads"));
}

}  // namespace
}  // namespace lookahead
