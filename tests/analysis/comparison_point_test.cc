// ChooseComparisonPoint: a rest point of the plant (nothing moves over the horizon, every
// error of g is 0) is detected and replaced by a point where the state moves; the detection
// agrees with the errors the comparison measures there (ErrorsOfGAtRoundingLevel).
#include "lookahead/analysis/comparison_point.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace lookahead {
namespace {

// Van der Pol with an input: x1' = x2, x2' = mu (1 - x1^2) x2 - x1 + u, y = x1. At the
// constant target r = 0.5 its rest point is x = (0.5, 0) with u = 0.5.
class VanDerPolPlant final : public Plant {
 public:
  std::string name() const override { return "van-der-pol"; }
  int state_dimension() const override { return 2; }
  int input_dimension() const override { return 1; }
  void Dynamics(double /*t*/, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override {
    xdot(0) = x(1);
    xdot(1) = kMu * (1.0 - x(0) * x(0)) * x(1) - x(0) + u(0);
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double /*t*/, const VectorConstRef& x, const VectorConstRef& /*u*/,
                         MatrixRef dfdx, MatrixRef dfdu) const override {
    dfdx << 0.0, 1.0, -2.0 * kMu * x(0) * x(1) - 1.0, kMu * (1.0 - x(0) * x(0));
    dfdu << 0.0, 1.0;
  }
  void Output(const VectorConstRef& x, VectorRef y) const override { y(0) = x(0); }

 private:
  static constexpr double kMu = 1.0;
};

LookaheadPoint VanDerPolRestPoint() {
  LookaheadPoint point;
  point.problem = "van der pol";
  point.x = Vector(2);
  point.x << 0.5, 0.0;
  point.u = Vector::Constant(1, 0.5);
  point.T = 1.5;
  return point;
}

LookaheadComparison CompareVanDerPolAt(const Plant& plant, const LookaheadPoint& point) {
  LookaheadComparisonConfig config;
  for (const char* name : {"euler", "rk4"}) {
    for (int n : {10, 20, 40}) config.settings.push_back(FixedStepSetting(name, n));
  }
  config.timing_batches = 0;
  return CompareLookaheads(
      plant, point,
      IntegratorReference(plant, ToleranceSetting("cvodes-bdf", 1e-12, 1e-14).config), config);
}

TEST(ComparisonPointTest, ARestPointIsReplacedByTheInitialStateWithTheInputMoved) {
  const VanDerPolPlant plant;
  const LookaheadPoint rest = VanDerPolRestPoint();
  EXPECT_EQ(RelativeMotionOverHorizon(plant, rest), 0.0);
  // What the comparison sees there: every error of g at rounding level.
  EXPECT_TRUE(ErrorsOfGAtRoundingLevel(CompareVanDerPolAt(plant, rest)));

  const ComparisonPointChoice choice = ChooseComparisonPoint(plant, rest, nullptr);
  EXPECT_TRUE(choice.initial_at_rest);
  EXPECT_EQ(choice.source, "initial state with the input moved");
  EXPECT_EQ(choice.point.x, rest.x);
  EXPECT_DOUBLE_EQ(choice.point.u(0), 0.5 + 0.1);
  EXPECT_GT(choice.motion, kRestPointMotion);
  EXPECT_NE(choice.note.find("rest point"), std::string::npos) << choice.note;
  // There the integrators are told apart.
  EXPECT_FALSE(ErrorsOfGAtRoundingLevel(CompareVanDerPolAt(plant, choice.point)));
}

TEST(ComparisonPointTest, TheFirstMovingSampleOfTheRunIsTakenAndAMovingStartKept) {
  const VanDerPolPlant plant;
  SimulationResult run;
  run.time = {0.0, 0.01, 0.02};
  run.states = Matrix(3, 2);
  run.states << 0.5, 0.0, 0.5, 0.0, 0.5, 0.2;  // moves from the third sample on
  run.inputs = Matrix::Constant(3, 1, 0.5);
  const ComparisonPointChoice choice = ChooseComparisonPoint(plant, VanDerPolRestPoint(), &run);
  EXPECT_TRUE(choice.initial_at_rest);
  EXPECT_EQ(choice.source, "closed-loop sample");
  EXPECT_EQ(choice.point.t, 0.02);
  EXPECT_EQ(choice.point.x(1), 0.2);
  EXPECT_EQ(choice.point.T, VanDerPolRestPoint().T);

  LookaheadPoint moving = VanDerPolRestPoint();
  moving.x(1) = 0.3;
  const ComparisonPointChoice kept = ChooseComparisonPoint(plant, moving, &run);
  EXPECT_FALSE(kept.initial_at_rest);
  EXPECT_EQ(kept.source, "initial point");
  EXPECT_TRUE(kept.note.empty());
  EXPECT_EQ(kept.point.x, moving.x);
}

}  // namespace
}  // namespace lookahead
