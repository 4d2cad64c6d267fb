// The plants' extended-precision models: the same f, df/dx, df/du, h and dh/dx as the double
// functions, evaluated in cpp_bin_float_50 (FixedSizePlant templates generic in the scalar type,
// LtiPlant's matrices converted exactly); a plant written for double only has none.

#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "lookahead/systems/extended_precision_model.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "lookahead/systems/unicycle_point_ahead_plant.h"
#include "test_utilities/analytic_systems.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::kEps;

struct ExtendedEvaluation {
  ExtendedVector xdot, y;
  ExtendedMatrix dfdx, dfdu, dhdx;
};

ExtendedEvaluation EvaluateExtended(const ExtendedPrecisionModel& model, const Vector& x,
                                    const Vector& u) {
  const int n = model.state_dimension(), k = model.input_dimension();
  const int p = model.output_dimension();
  ExtendedEvaluation e{ExtendedVector(n), ExtendedVector(p), ExtendedMatrix(n, n),
                       ExtendedMatrix(n, k), ExtendedMatrix(p, n)};
  model.DynamicsAndJacobians(0, ToExtendedVector(x), ToExtendedVector(u), e.xdot, e.dfdx, e.dfdu);
  model.Output(ToExtendedVector(x), e.y);
  model.OutputJacobian(ToExtendedVector(x), e.dhdx);
  ExtendedVector xdot_alone(n);
  model.Dynamics(0, ToExtendedVector(x), ToExtendedVector(u), xdot_alone);
  EXPECT_EQ(xdot_alone, e.xdot) << "Dynamics and DynamicsAndJacobians write the same f";
  return e;
}

// The double functions of the plant against the model rounded to double: the double ones
// round once per term (sin, products, up to n + k + 1 = 7 sums for the LTI plant), hence a
// few eps of the largest entry (8 eps).
void ExpectSameFunctions(const Plant& plant, const Vector& x, const Vector& u) {
  const std::shared_ptr<const ExtendedPrecisionModel> model = plant.extended_precision_model();
  ASSERT_NE(model, nullptr) << plant.name();
  EXPECT_EQ(model->state_dimension(), plant.state_dimension());
  EXPECT_EQ(model->input_dimension(), plant.input_dimension());
  EXPECT_EQ(model->output_dimension(), plant.output_dimension());
  const ExtendedEvaluation e = EvaluateExtended(*model, x, u);
  const int n = plant.state_dimension(), k = plant.input_dimension();
  const int p = plant.output_dimension();
  Vector xdot(n), y(p);
  Matrix dfdx(n, n), dfdu(n, k), dhdx(p, n);
  plant.DynamicsAndJacobians(0.0, x, u, xdot, dfdx, dfdu);
  plant.Output(x, y);
  plant.OutputJacobian(x, dhdx);
  EXPECT_LE(test::RelativeError(ToDoubleVector(e.xdot), xdot), 8 * kEps) << plant.name();
  EXPECT_LE(test::RelativeError(ToDoubleMatrix(e.dfdx), dfdx), 8 * kEps) << plant.name();
  EXPECT_EQ(ToDoubleMatrix(e.dfdu), dfdu) << plant.name();
  EXPECT_LE(test::RelativeError(ToDoubleVector(e.y), y), 8 * kEps) << plant.name();
  EXPECT_EQ(ToDoubleMatrix(e.dhdx), dhdx) << plant.name();
}

TEST(ExtendedPrecisionModelTest, PendulumTemplatesGiveTheDoubleFunctionsInExtendedPrecision) {
  Vector x(2), u(1);
  x << 0.7, -0.3;
  u << 0.4;
  ExpectSameFunctions(InvertedPendulumPlant(1.0, 0.2), x, u);
}

TEST(ExtendedPrecisionModelTest, PendulumModelIsAccurateBeyondDouble) {
  // sin and cos in 50 digits: sin^2 + cos^2 = 1 to far below double's eps, read back from
  // xdot and dfdx (a = 1): xdot[1] - u + b x2 = sin x1, dfdx(1, 0) = cos x1.
  const InvertedPendulumPlant plant(1.0, 0.25);
  Vector x(2), u(1);
  x << 0.7, 0.5;
  u << 0.0;
  const ExtendedEvaluation e = EvaluateExtended(*plant.extended_precision_model(), x, u);
  const ExtendedReal sine = e.xdot[1] + ExtendedReal(0.25) * ExtendedReal(0.5);
  const ExtendedReal cosine = e.dfdx(1, 0);
  EXPECT_LT(static_cast<double>(abs(sine * sine + cosine * cosine - 1)), 1e-45);
}

TEST(ExtendedPrecisionModelTest, LtiModelIsThePlantInExtendedPrecision) {
  const LtiPlant plant = MakeRandomStableLti(4, 2, 7u);
  const Vector x = Vector::LinSpaced(4, -1.0, 1.0);
  Vector u(2);
  u << 0.3, -0.6;
  ExpectSameFunctions(plant, x, u);
  ExpectSameFunctions(MakePositionWithDrag(-1.0, 2.0), Vector::Constant(2, 0.5),
                      Vector::Constant(1, 1.5));
}

TEST(ExtendedPrecisionModelTest, PlantsWrittenForDoubleOnlyHaveNoModel) {
  EXPECT_EQ(UnicyclePointAheadPlant().extended_precision_model(), nullptr);
  EXPECT_EQ(test::ScalarLinearSystem(-1.0).extended_precision_model(), nullptr);
}

}  // namespace
}  // namespace lookahead
