// Tolerance proportionality of CVODES against the LTI closed form: rows in order, errors that
// fall with the tolerance, the fitted slopes, the JSON shape and bad specs refused by name.

#include "lookahead/analysis/tolerance_proportionality.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "lookahead/analysis/lti_closed_form.h"
#include "lookahead/reporting/tolerance_proportionality_report.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {
namespace {

struct Fixture {
  LtiPlant plant = MakePositionWithDrag(-1.0, 2.0);
  LookaheadPoint point{"position", 0.0, Vector::Constant(2, 0.5), Vector::Constant(1, 1.5), 0.5};
  Prediction reference() const {
    const LtiPrediction exact = PredictLti(plant, point.x, point.u, point.T);
    return {exact.g, exact.dg_du, exact.dg_dx};
  }
};

TEST(ToleranceProportionalityTest, ErrorsFallWithTheToleranceForBothMethodsAndControls) {
  const Fixture f;
  ToleranceProportionalitySpec spec;
  spec.rtols = {1e-4, 1e-7, 1e-10};
  const ToleranceProportionality result =
      MeasureToleranceProportionality(f.plant, f.point, f.reference(), spec);
  ASSERT_EQ(result.rows.size(), 2u * 2u * 3u);
  ASSERT_EQ(result.fits.size(), 2u * 2u * 2u);
  EXPECT_EQ(result.rows[0].integrator, "cvodes-bdf");
  EXPECT_TRUE(result.rows[0].sensitivity_error_control);
  EXPECT_FALSE(result.rows[3].sensitivity_error_control);
  EXPECT_EQ(result.rows[6].integrator, "cvodes-adams");
  for (std::size_t group = 0; group < 4; ++group) {
    const ToleranceRow& loose = result.rows[3 * group];
    const ToleranceRow& tight = result.rows[3 * group + 2];
    EXPECT_EQ(loose.rtol, 1e-4);
    EXPECT_EQ(loose.atol, 1e-4);
    // Six decades of tolerance must buy at least three of error in g (a tolerance that is not
    // passed on would give equal errors), and the tight one is within 1e3 of its tolerance.
    EXPECT_LT(tight.error_g, 1e-3 * loose.error_g) << loose.integrator;
    EXPECT_LT(tight.error_g, 1e3 * tight.rtol) << loose.integrator;
    EXPECT_GT(tight.statistics.steps, loose.statistics.steps) << loose.integrator;
  }
  for (const ToleranceFit& fit : result.fits) {
    ASSERT_TRUE(fit.slope.has_value()) << fit.integrator << " " << fit.quantity;
    EXPECT_EQ(fit.points, 3);
    EXPECT_GT(*fit.slope, 0.5) << fit.integrator << " " << fit.quantity;
  }
  const nlohmann::json row = ToleranceRowToJson(result.rows[0]);
  EXPECT_EQ(row["integrator"], "cvodes-bdf");
  EXPECT_EQ(row["rtol"], 1e-4);
  EXPECT_EQ(ToleranceFitToJson(result.fits[1])["quantity"], "dg/du");
  EXPECT_EQ(ToleranceProportionalityTable(result.rows).rows(), result.rows.size());
}

TEST(ToleranceProportionalityTest, BadSpecsAreRefusedByName) {
  const Fixture f;
  const auto message_of = [&f](const ToleranceProportionalitySpec& spec) -> std::string {
    try {
      MeasureToleranceProportionality(f.plant, f.point, f.reference(), spec);
    } catch (const std::invalid_argument& error) {
      return error.what();
    }
    return "<no exception>";
  };
  ToleranceProportionalitySpec spec;
  spec.integrators = {"rk4"};
  EXPECT_NE(message_of(spec).find("integrators[0]"), std::string::npos) << message_of(spec);
  spec = {};
  spec.rtols = {1e-6, -1.0};
  EXPECT_NE(message_of(spec).find("rtols[1]"), std::string::npos) << message_of(spec);
  spec = {};
  spec.atol_ratio = 0.0;
  EXPECT_NE(message_of(spec).find("atol_ratio"), std::string::npos) << message_of(spec);
  spec = {};
  spec.integrators.clear();
  EXPECT_NE(message_of(spec).find("integrators"), std::string::npos) << message_of(spec);
}

}  // namespace
}  // namespace lookahead
