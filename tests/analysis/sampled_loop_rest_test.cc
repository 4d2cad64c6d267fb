// The sampled-data loop at rest: the one-sample map's exact Jacobian against the closed form of
// an LTI loop (e^{Ah}, Gamma_h and the controller's discrete update), against the loop's
// linearisation (TrackingLinearization) and its boundary with confirming simulations.

#include "lookahead/analysis/sampled_loop_rest.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "lookahead/analysis/case_boundary.h"
#include "lookahead/reporting/case_boundary_report.h"
#include "lookahead/analysis/lti_closed_form.h"
#include "lookahead/analysis/spectral.h"
#include "lookahead/analysis/tracking_linearization.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {
namespace {

double MapRelativeError(const Matrix& actual, const Matrix& expected) {
  return (actual - expected).cwiseAbs().maxCoeff() / std::max(1.0, expected.cwiseAbs().maxCoeff());
}

// [[e^{Ah}, Gamma_h], [-h alpha G_u^{-1} G_x, (1 - h alpha) I]], G = C [e^{AT}, Gamma_T].
Matrix ClosedFormSampleMap(const LtiPlant& plant, double T, double alpha, double h) {
  const LtiFlow sample = ComputeLtiFlow(plant, h);
  const LtiFlow horizon = ComputeLtiFlow(plant, T);
  const Matrix gx = plant.C() * horizon.transition;
  const Matrix gu = plant.C() * horizon.input_gain;
  const Eigen::Index n = gx.cols();
  const Eigen::Index k = gu.cols();
  Matrix map(n + k, n + k);
  map << sample.transition, sample.input_gain, -h * alpha * gu.lu().solve(gx),
      (1.0 - h * alpha) * Matrix::Identity(k, k);
  return map;
}

const LtiPlant& DragPlant() {
  static const LtiPlant plant = MakePositionWithDrag(-0.8);
  return plant;
}

Equilibrium DragRest() { return FindEquilibrium(DragPlant(), Vector::Constant(1, 0.5)); }

LookaheadSettings ExactLookahead() {
  return {ClosedLoopCase::PaperLookaheadIntegratorConfig(), "analytic"};
}

TEST(SampledLoopRest, ExactFlowMapMatchesTheLtiClosedForm) {
  ClosedLoopStabilityAnalyzer analyzer(DragPlant(), DragRest(), ExactLookahead());
  SampledLoopIndicator indicator(DragPlant(), DragRest(), "continuous", 0.0, 0.1);
  for (const double T : {0.3, 1.1, 2.7}) {
    for (const double alpha : {0.5, 4.0, 19.0}) {
      const double radius = indicator.SpectralRadius(analyzer, T, alpha);
      const Matrix expected = ClosedFormSampleMap(DragPlant(), T, alpha, 0.1);
      EXPECT_LT(MapRelativeError(indicator.map(), expected), 1e-12) << T << " " << alpha;
      EXPECT_NEAR(radius, SpectralRadius(expected), 1e-12);
    }
  }
}

TEST(SampledLoopRest, FixedStepFlowIsTheSchemesDiscretePropagator) {
  // Forward Euler with dt = 0.02 over h = 0.1: Phi = (I + dt A)^5, Gamma = sum_i (I + dt A)^i dt B.
  const SampleFlow flow = PlantSampleFlow(DragPlant(), DragRest(), "euler", 0.02, 0.1);
  const Matrix step = Matrix::Identity(2, 2) + 0.02 * DragPlant().A();
  Matrix phi = Matrix::Identity(2, 2);
  Matrix gamma = Matrix::Zero(2, 1);
  for (int i = 0; i < 5; ++i) {
    gamma += phi * (0.02 * DragPlant().B());
    phi = step * phi;
  }
  EXPECT_LT(MapRelativeError(flow.transition, phi), 1e-14);
  EXPECT_LT(MapRelativeError(flow.input_gain, gamma), 1e-14);
}

ClosedLoopCase SampledDragCase(double T, double alpha, double h) {
  ClosedLoopCase c;
  c.label = "sampled position";
  c.plant = std::make_shared<const LtiPlant>(DragPlant());
  c.reference = std::make_shared<const ConstantReference>(Vector::Constant(1, 0.5));
  c.predictor.horizon = T;
  c.controller.gain = GainSchedule(alpha);
  c.simulation.loop.step_size = 0.02;
  c.simulation.sample_period = h;
  c.simulation.output_step = h;
  c.simulation.t_final = 1.0;
  c.error_window = {0.0, 1.0};
  return c;
}

TEST(SampledLoopRest, AgreesWithTheLoopsLinearisationAtRest) {
  const Equilibrium rest = DragRest();
  TrackingLinearization linearization(SampledDragCase(0.9, 6.0, 0.1));
  Vector z(3);
  z << rest.x, rest.u;
  Vector z_next(3);
  Matrix step(3, 3);
  linearization.Step(0.0, z, z_next, step);
  LookaheadSettings paper{ClosedLoopCase::PaperLookaheadIntegratorConfig(), "integrator"};
  ClosedLoopStabilityAnalyzer analyzer(DragPlant(), rest, paper);
  SampledLoopIndicator indicator(DragPlant(), rest, "euler", 0.02, 0.1);
  indicator.SpectralRadius(analyzer, 0.9, 6.0);
  EXPECT_LT(MapRelativeError(step, indicator.map()), 1e-12);
  EXPECT_LT((z_next - z).cwiseAbs().maxCoeff(), 1e-13);  // a rest point stays put
}

TEST(SampledLoopRest, BoundaryInAlphaIsTheClosedFormsAndSimulationsConfirmIt) {
  CaseBoundarySpec spec;
  spec.plant = std::make_shared<const LtiPlant>(DragPlant());
  spec.target = Vector::Constant(1, 0.5);
  spec.T = 0.9;
  spec.lookahead = ExactLookahead();
  spec.alpha_range = {0.5, 60.0, 80, true};
  spec.loops = {{"continuous", 0.0, 0.1}, {"euler", 0.02, 0.1}};
  spec.confirmation.enabled = true;
  spec.confirmation.simulate_exact_lookahead = true;
  spec.confirmation.t_final = 40.0;
  spec.confirmation.fit_start = 20.0;
  spec.confirmation.threads = 2;
  const std::vector<CaseBoundaryRow> rows = FindCaseBoundariesInAlpha(spec);
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_FALSE(rows[0].crossings.empty());
  for (const Crossing& crossing : rows[0].crossings) {
    EXPECT_NEAR(SpectralRadius(ClosedFormSampleMap(DragPlant(), 0.9, crossing.location, 0.1)), 1.0,
                1e-10);
  }
  EXPECT_EQ(rows[0].checks[0].note,
            "not simulated: the exact plant flow between samples is an analysis device");
  ASSERT_FALSE(rows[1].crossings.empty());
  for (const CrossingCheck& check : rows[1].checks) {
    EXPECT_TRUE(check.simulated) << check.note;
    EXPECT_TRUE(check.confirmed) << check.below << " " << check.growth_rate_below << " "
                                 << check.above << " " << check.growth_rate_above;
  }
  EXPECT_EQ(CaseBoundaryRowToJson(rows[1])["sample_period"], 0.1);
}

}  // namespace
}  // namespace lookahead
