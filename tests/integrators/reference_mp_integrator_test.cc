// reference-mp: Fehlberg 7(8) in cpp_bin_float_50 against the LTI closed form evaluated in the
// same precision (g, dg/du, dx/dx0 to 1e-30), the pendulum at two tolerances (to 1e-25), its
// error estimate, the rounded double results, and the refusal of plants written for double only.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "lookahead/core/errors.h"
#include "lookahead/integrators/extended_precision_flow.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/integrators/reference_mp_integrator.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "lookahead/systems/unicycle_point_ahead_plant.h"
#include "test_utilities/analytic_systems.h"
#include "test_utilities/extended_lti_closed_form.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::kEps;

// Tolerance of the runs checked to 1e-30: the global error of a controlled run is a modest
// multiple of its tolerance (the step controller keeps each local error below it; over the
// horizon they add up with the flow's growth, e^{0.5 |A|} here), so 1e-33 leaves a factor ~30.
ReferenceMpIntegrator::Options TightReferenceMpOptions() {
  ReferenceMpIntegrator::Options options;
  options.rtol = 1e-33;
  options.atol = 1e-33;
  return options;
}

ExtendedVector Extended(std::initializer_list<double> values) {
  ExtendedVector v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double value : values) v[i++] = value;
  return v;
}

// g = C x and dg/du = C dx/du of a run against the extended closed form, to 1e-30 relative.
void ExpectClosedFormTo1e30(const LtiPlant& plant, const Vector& x0, const Vector& u, double T) {
  const std::shared_ptr<const ExtendedPrecisionModel> model = plant.extended_precision_model();
  ASSERT_NE(model, nullptr);
  const ExtendedPrecisionFlow flow =
      AdvanceReferenceMp(*model, 0, ExtendedReal(T), ToExtendedVector(x0), ToExtendedVector(u),
                         FlowSensitivities::kFull, TightReferenceMpOptions())
          .result;
  const test::ExtendedLtiPrediction exact = test::PredictLtiExtended(plant, x0, u, T);
  const ExtendedMatrix C = ToExtendedMatrix(plant.C());
  EXPECT_LT(ExtendedRelativeDifference(C * flow.x, exact.g), 1e-30) << plant.name();
  EXPECT_LT(ExtendedRelativeDifference(C * flow.dx_du, exact.dg_du), 1e-30) << plant.name();
  EXPECT_LT(ExtendedRelativeDifference(flow.dx_dx0, exact.dx_dx0), 1e-30) << plant.name();
  EXPECT_LT(ExtendedRelativeDifference(flow.x, exact.x), 1e-30) << plant.name();
}

TEST(ReferenceMpIntegratorTest, PositionExampleMatchesTheExtendedClosedFormTo1e30) {
  Vector x0(2), u(1);
  x0 << 0.3, -0.7;
  u << 1.5;
  ExpectClosedFormTo1e30(MakePositionWithDrag(-1.0, 2.0), x0, u, 0.5);
}

TEST(ReferenceMpIntegratorTest, RandomLtiMatchesTheExtendedClosedFormTo1e30) {
  Vector x0(4), u(2);
  x0 << 0.4, -0.2, 0.9, -0.6;
  u << -0.3, 0.8;
  ExpectClosedFormTo1e30(MakeRandomStableLti(4, 2, 20240501), x0, u, 0.5);
}

TEST(ReferenceMpIntegratorTest, ExtendedClosedFormIsTheDoubleClosedFormToRounding) {
  // The test's own closed form against PredictLti's block exponential (double, Pade): they
  // must agree to the double one's round-off, so the 1e-30 checks above compare with the right
  // thing.
  const LtiPlant plant = MakePositionWithDrag(-1.0, 2.0);
  Vector x0(2), u(1);
  x0 << 0.3, -0.7;
  u << 1.5;
  const test::ExtendedLtiPrediction exact = test::PredictLtiExtended(plant, x0, u, 0.5);
  ReferenceMpIntegrator integrator(TightReferenceMpOptions());
  Vector x = x0;
  Matrix dx_dx0(2, 2), dx_du(2, 1);
  integrator.AdvanceWithSensitivities(plant, 0.0, 0.5, u, x, dx_dx0, dx_du);
  // reference-mp's results are the extended values rounded to double: half an ulp.
  EXPECT_LE(test::RelativeError(x, ToDoubleVector(exact.x)), kEps);
  EXPECT_LE(test::RelativeError(dx_du, ToDoubleMatrix(exact.dx_du)), kEps);
  EXPECT_LE(test::RelativeError(dx_dx0, ToDoubleMatrix(exact.dx_dx0)), kEps);
}

TEST(ReferenceMpIntegratorTest, PendulumAtTwoTolerancesAgreesTo1e25) {
  const InvertedPendulumPlant plant(1.0, 0.2);
  const std::shared_ptr<const ExtendedPrecisionModel> model = plant.extended_precision_model();
  ASSERT_NE(model, nullptr);
  ReferenceMpIntegrator::Options options;
  options.rtol = 1e-28;  // the check run: 1e-26
  options.atol = 1e-28;
  for (const double T : {0.15, 0.5, 2.0}) {
    const ReferenceMpRuns runs =
        AdvanceReferenceMp(*model, 0, ExtendedReal(T), Extended({0.6235987755982988, 0.2}),
                           Extended({0.5}), FlowSensitivities::kFull, options);
    EXPECT_LT(runs.relative_difference, 1e-25) << "T = " << T;
    EXPECT_GT(runs.relative_difference, 0.0) << "two runs at different tolerances differ";
    EXPECT_LT(ExtendedRelativeDifference(runs.result.dx_du, runs.check.dx_du), 1e-25);
    EXPECT_GT(runs.check.statistics.steps, 0);
    EXPECT_LT(runs.check.statistics.steps, runs.result.statistics.steps);
  }
}

TEST(ReferenceMpIntegratorTest, PendulumAgreesWithAnIndependentDoubleScheme) {
  // cvodes-bdf at rtol 1e-12 carries a global error of a few 1e-12 (growth e^{2} over T = 2).
  const InvertedPendulumPlant plant(1.0, 0.2);
  Vector x0(2), u(1);
  x0 << 0.6, 0.2;
  u << 0.5;
  IntegratorConfig bdf;
  bdf.name = "cvodes-bdf";
  bdf.rtol = 1e-12;
  bdf.atol = 1e-14;
  IntegratorConfig mp;
  mp.name = "reference-mp";
  mp.rtol = 1e-26;
  mp.atol = 1e-26;
  Vector x_bdf = x0, x_mp = x0;
  Matrix s_bdf(2, 2), u_bdf(2, 1), s_mp(2, 2), u_mp(2, 1);
  MakeIntegrator(bdf)->AdvanceWithSensitivities(plant, 0.0, 2.0, u, x_bdf, s_bdf, u_bdf);
  MakeIntegrator(mp)->AdvanceWithSensitivities(plant, 0.0, 2.0, u, x_mp, s_mp, u_mp);
  EXPECT_LT(test::RelativeError(x_bdf, x_mp), 1e-9);
  EXPECT_LT(test::RelativeError(u_bdf, u_mp), 1e-9);
  EXPECT_LT(test::RelativeError(s_bdf, s_mp), 1e-9);
}

TEST(ReferenceMpIntegratorTest, ErrorEstimateAndDifferenceAreReportedAndCountsCoverBothRuns) {
  const InvertedPendulumPlant plant(1.0, 0.2);
  ReferenceMpIntegrator::Options options;
  options.rtol = 1e-26;
  options.atol = 1e-26;
  ReferenceMpIntegrator integrator(options);
  Vector x(2), u(1);
  x << 0.6, 0.2;
  u << 0.5;
  Matrix dx_du(2, 1);
  integrator.AdvanceWithInputSensitivity(plant, 0.0, 0.5, u, x, dx_du);
  const IntegratorStatistics& s = integrator.statistics();
  EXPECT_EQ(s.calls, 1);
  EXPECT_GT(s.error_estimate, 0.0);
  EXPECT_LT(s.error_estimate, 1e-20);
  EXPECT_EQ(integrator.last_difference().x.size(), 2);
  EXPECT_EQ(integrator.last_difference().dx_du.cols(), 1);
  EXPECT_EQ(integrator.last_difference().dx_dx0.size(), 0);
  EXPECT_LT(integrator.last_difference().dx_du.cwiseAbs().maxCoeff(), 1e-20);
  // 13 stages per attempt and 2 evaluations for the starting step, in each of the two runs.
  EXPECT_EQ(s.rhs_evaluations, 13 * (s.steps + s.rejected_steps) + 2 * 2);
  EXPECT_EQ(s.sensitivity_rhs_evaluations, s.rhs_evaluations);
}

TEST(ReferenceMpIntegratorTest, InputSensitivityAloneMatchesTheFullSensitivityToRounding) {
  // The error norm sees different components, so the steps may differ; both are within 1e-20
  // of the flow, which rounds to the same doubles up to one ulp.
  const InvertedPendulumPlant plant(1.0, 0.2);
  std::unique_ptr<Integrator> integrator = MakeIntegrator({"reference-mp", {}, {}, 1e-26, 1e-26});
  Vector x0(2), u(1);
  x0 << 0.6, -0.2;
  u << 0.25;
  Vector x_full = x0, x_alone = x0;
  Matrix dx_dx0(2, 2), dx_du(2, 1), dx_du_alone(2, 1);
  integrator->AdvanceWithSensitivities(plant, 0.5, 1.5, u, x_full, dx_dx0, dx_du);
  integrator->AdvanceWithInputSensitivity(plant, 0.5, 1.5, u, x_alone, dx_du_alone);
  EXPECT_LE(test::RelativeError(x_alone, x_full), kEps);
  EXPECT_LE(test::RelativeError(dx_du_alone, dx_du), kEps);
}

TEST(ReferenceMpIntegratorTest, PlantsWrittenForDoubleOnlyAreRefusedByName) {
  const UnicyclePointAheadPlant unicycle;
  std::unique_ptr<Integrator> integrator = MakeIntegrator({"reference-mp", {}, {}, 1e-20, 1e-20});
  Vector x = Vector::Zero(3), u = Vector::Zero(2);
  try {
    integrator->Advance(unicycle, 0.0, 1.0, u, x);
    FAIL() << "a plant without an extended-precision model must be refused";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("reference-mp"), std::string::npos) << message;
    EXPECT_NE(message.find(unicycle.name()), std::string::npos) << message;
    EXPECT_NE(message.find("double only"), std::string::npos) << message;
  }
  const test::ScalarLinearSystem scalar(-1.0);
  Vector y = Vector::Ones(1);
  EXPECT_THROW(integrator->Advance(scalar, 0.0, 1.0, Vector::Zero(1), y), std::invalid_argument);
}

TEST(ReferenceMpIntegratorTest, BadOptionsAndFailuresAreReportedByName) {
  ReferenceMpIntegrator::Options options;
  options.check_factor = 1.0;
  EXPECT_THROW(ReferenceMpIntegrator{options}, std::invalid_argument);
  options = {};
  options.rtol = 0.0;
  EXPECT_THROW(ReferenceMpIntegrator{options}, std::invalid_argument);
  options = {};
  options.max_steps = 1;
  ReferenceMpIntegrator integrator(options);
  const InvertedPendulumPlant plant;
  Vector x(2);
  x << 0.3, 0.0;
  try {
    integrator.Advance(plant, 0.0, 5.0, Vector::Zero(1), x);
    FAIL() << "one step cannot reach t1 = 5 at rtol 1e-30";
  } catch (const SolverError& error) {
    EXPECT_EQ(error.scheme(), "reference-mp");
    EXPECT_EQ(error.flag_name(), "MAX_STEPS_EXCEEDED");
  }
}

}  // namespace
}  // namespace lookahead
