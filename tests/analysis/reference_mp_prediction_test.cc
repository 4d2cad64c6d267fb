// reference-mp as a comparison's reference: g, dg/du, dg/dx against the LTI closed form, its own
// uncertainties, the reuse of known predictions, and the refusal of double-only plants.

#include "lookahead/analysis/reference_mp_prediction.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "lookahead/analysis/lti_closed_form.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "lookahead/systems/unicycle_point_ahead_plant.h"
#include "test_utilities/analytic_systems.h"

namespace lookahead {
namespace {

TEST(ReferenceMpPredictionTest, MatchesTheLtiClosedFormWithATinyUncertainty) {
  const LtiPlant plant = MakeRandomStableLti(4, 2, 11u);
  const Vector x = Vector::LinSpaced(4, -0.5, 0.5);
  Vector u(2);
  u << 0.2, -0.7;
  const ReferenceMpPrediction mp = PredictWithReferenceMp(plant, 0.0, x, u, 0.5, 1e-26);
  const LtiPrediction exact = PredictLti(plant, x, u, 0.5);
  // PredictLti (double, Pade) is exact to its round-off, ~1e-15.
  EXPECT_LT(test::RelativeError(mp.prediction.g, exact.g), 1e-13);
  EXPECT_LT(test::RelativeError(mp.prediction.dg_du, exact.dg_du), 1e-13);
  EXPECT_LT(test::RelativeError(mp.prediction.dg_dx, exact.dg_dx), 1e-13);
  // The check run at 1e-24 differs by about its own error: far below 1e-20, and not zero.
  for (const double uncertainty : {mp.uncertainty_g, mp.uncertainty_dgdu, mp.uncertainty_dgdx}) {
    EXPECT_GT(uncertainty, 0.0);
    EXPECT_LT(uncertainty, 1e-20);
  }
  EXPECT_EQ(mp.statistics.calls, 1);
  EXPECT_GT(mp.statistics.steps, 0);
}

TEST(ReferenceMpPredictionTest, ReferenceReusesKnownPredictionsAndReportsItsUncertainty) {
  const InvertedPendulumPlant plant(1.0, 0.2);
  Vector x(2), u(1);
  x << 0.6, 0.2;
  u << 0.5;
  const ReferenceMpHorizons known = PredictWithReferenceMpAt(plant, 0.0, x, u, {0.15, 0.5}, 1e-26);
  ASSERT_EQ(known.predictions.size(), 2u);
  const LookaheadPoint point{"pendulum", 0.0, x, u, 0.5};
  const ComparisonReference reference = ReferenceMpReference(plant, point, known);
  EXPECT_EQ(reference.uncertainty_g, known.predictions[1].uncertainty_g);
  EXPECT_EQ(reference.uncertainty_dgdu, known.predictions[1].uncertainty_dgdu);
  EXPECT_EQ(reference.agreement_label.value_or(""), "reference (reference-mp 1e-26)");
  EXPECT_EQ(reference.predict(0.0, x, u, 0.15).dg_du, known.predictions[0].prediction.dg_du);
  // A horizon it does not know is computed: the same prediction as a fresh call.
  EXPECT_EQ(reference.predict(0.0, x, u, 1.0).g,
            PredictWithReferenceMp(plant, 0.0, x, u, 1.0, 1e-26).prediction.g);
}

TEST(ReferenceMpPredictionTest, DoubleOnlyPlantsAndBadArgumentsAreRefused) {
  const UnicyclePointAheadPlant unicycle;
  try {
    PredictWithReferenceMp(unicycle, 0.0, Vector::Zero(3), Vector::Zero(2), 0.5, 1e-20);
    FAIL() << "the unicycle has no extended-precision model";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(unicycle.name()), std::string::npos) << error.what();
  }
  const InvertedPendulumPlant plant;
  EXPECT_THROW(PredictWithReferenceMp(plant, 0.0, Vector::Zero(2), Vector::Zero(1), 0.0, 1e-20),
               std::invalid_argument);
  EXPECT_THROW(PredictWithReferenceMp(plant, 0.0, Vector::Zero(2), Vector::Zero(1), 0.5, 0.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
