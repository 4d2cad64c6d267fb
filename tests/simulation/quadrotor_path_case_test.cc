// QuadrotorPathCase: the paths against their closed forms, the start on the path with the
// path's velocity and hover input, the case's settings, and the refusals.
#include "lookahead/simulation/quadrotor_path_case.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "lookahead/systems/quadrotor_plant.h"

namespace lookahead {
namespace {

// 1e-14: sines of arguments below 10, each rounded once, at amplitudes of a few metres.
constexpr double kPathTolerance = 1e-14;

Vector PathAt(const Reference& r, double t, bool derivative) {
  Vector value(4);
  if (derivative) {
    r.Derivative(t, value);
  } else {
    r.Value(t, value);
  }
  return value;
}

TEST(QuadrotorPathCaseTest, PathsAreTheirClosedForms) {
  const double R = 1.5, h = 0.7, w = 3.0 / R;
  const auto circle = QuadrotorPathReference(QuadrotorPath::kHorizontalCircle, 3.0, R, h);
  const auto vertical = QuadrotorPathReference(QuadrotorPath::kVerticalCircle, 3.0, R, h);
  const auto eight = QuadrotorPathReference(QuadrotorPath::kFigureEight, 3.0, R, h);
  for (double t : {0.0, 0.3, 2.9}) {
    const Vector c = PathAt(*circle, t, false), v = PathAt(*vertical, t, false), e = PathAt(*eight, t, false);
    EXPECT_NEAR(c(0), R * std::cos(w * t), kPathTolerance);
    EXPECT_NEAR(c(1), R * std::sin(w * t), kPathTolerance);
    EXPECT_NEAR(c(2), h, kPathTolerance);
    EXPECT_NEAR(v(0), R * std::cos(w * t), kPathTolerance);
    EXPECT_NEAR(v(1), 0.0, kPathTolerance);
    EXPECT_NEAR(v(2), h + R * std::sin(w * t), kPathTolerance);
    EXPECT_NEAR(e(0), R * std::sin(w * t), kPathTolerance);
    EXPECT_NEAR(e(1), R / 2 * std::sin(2 * w * t), kPathTolerance);
    EXPECT_NEAR(e(2), h, kPathTolerance);
    EXPECT_NEAR(c(3) + v(3) + e(3), 0.0, kPathTolerance);  // yaw 0 on every path
    // The circles' speed is the given one.
    EXPECT_NEAR(PathAt(*circle, t, true).head(3).norm(), 3.0, kPathTolerance);
  }
}

TEST(QuadrotorPathCaseTest, StartsOnThePathHovering) {
  QuadrotorPathSettings settings;
  settings.path = QuadrotorPath::kFigureEight;
  settings.speed = 2.0;
  settings.t_final = 4.0;
  settings.window_start = 1.5;
  const ClosedLoopCase c = QuadrotorPathCase(settings);
  EXPECT_EQ(c.label, "figure-eight 2 m/s");
  EXPECT_EQ(c.plant->name(), "quadrotor");
  const Vector r = PathAt(*c.reference, 0.0, false), r_dot = PathAt(*c.reference, 0.0, true);
  EXPECT_EQ(c.x0.head(3), r.head(3));
  EXPECT_EQ(c.x0.segment(3, 3), r_dot.head(3));
  EXPECT_EQ(c.x0.segment(6, 3), Vector::Zero(3));
  EXPECT_DOUBLE_EQ(c.u0(0), QuadrotorPlant().hover_thrust());
  EXPECT_EQ(c.u0.tail(3), Vector::Zero(3));
  EXPECT_EQ(c.simulation.loop.name, "rk4");
  EXPECT_EQ(c.predictor.lookahead.step_count, 20);
  EXPECT_EQ(*c.simulation.sample_period, 0.01);
  EXPECT_EQ(ErrorWindowOf(c)[0], 1.5);
  EXPECT_EQ(ErrorWindowOf(c)[1], 4.0);
  EXPECT_EQ(c.predictor.horizon, 0.5);
}

TEST(QuadrotorPathCaseTest, RefusesBadGeometry) {
  EXPECT_THROW(QuadrotorPathReference(QuadrotorPath::kHorizontalCircle, 1.0, 0.0, 1.0),
               std::invalid_argument);
  EXPECT_THROW(QuadrotorPathReference(QuadrotorPath::kVerticalCircle,
                                      std::numeric_limits<double>::infinity(), 1.0, 1.0),
               std::invalid_argument);
  EXPECT_THROW(QuadrotorPathReference(QuadrotorPath::kFigureEight, 1.0, 1.0, std::nan("")),
               std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
