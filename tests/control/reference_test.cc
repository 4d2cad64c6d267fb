// References: values against their formulas, derivatives against central differences, sums.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "lookahead/control/constant_reference.h"
#include "lookahead/control/ramp_reference.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/control/sum_reference.h"
#include "test_utilities/vector_literal.h"

namespace lookahead {
namespace {

using test::V;

// Central difference with h = 1e-5 on signals with |r'''| <= ~1: truncation h^2 / 6 ~ 2e-11,
// rounding eps / h ~ 2e-11; 1e-9 is a safe bound.
void ExpectDerivativeMatchesDifference(const Reference& reference, double t) {
  const int k = reference.dimension();
  const double h = 1e-5;
  Vector plus(k), minus(k), derivative(k);
  reference.Value(t + h, plus);
  reference.Value(t - h, minus);
  reference.Derivative(t, derivative);
  for (int i = 0; i < k; ++i) {
    EXPECT_NEAR(derivative(i), (plus(i) - minus(i)) / (2.0 * h), 1e-9)
        << reference.Describe() << " t = " << t << " component " << i;
  }
}

TEST(ReferenceTest, ConstantRampSinusoidValues) {
  const ConstantReference constant(V({1.5, -2.0}));
  const RampReference ramp(V({0.0, 1.0}), V({2.0, -0.5}));
  const SinusoidReference sinusoid(V({M_PI / 6.0}), V({M_PI / 8.0}), 1.0);
  Vector r2(2), r1(1);
  constant.Value(7.0, r2);
  EXPECT_EQ(r2, V({1.5, -2.0}));
  ramp.Value(3.0, r2);
  EXPECT_EQ(r2, V({6.0, -0.5}));
  sinusoid.Value(0.5, r1);
  // The pendulum_sine target pi/6 + (pi/8) sin t.
  EXPECT_DOUBLE_EQ(r1(0), M_PI / 6.0 + M_PI / 8.0 * std::sin(0.5));
  EXPECT_EQ(constant.dimension(), 2);
  EXPECT_NE(sinusoid.Describe().find("sinusoid"), std::string::npos);
}

TEST(ReferenceTest, DerivativesMatchCentralDifferences) {
  const ConstantReference constant(V({1.5, -2.0}));
  const RampReference ramp(V({0.0, 1.0}), V({2.0, -0.5}));
  const SinusoidReference sinusoid(V({2.0, 0.0}), V({1.0, 0.3}), 1.7, 0.4);
  const SumReference sum({std::make_shared<RampReference>(V({0.0, 1.0}), V({2.0, -0.5})),
                          std::make_shared<SinusoidReference>(V({2.0, 0.0}), V({1.0, 0.3}),
                                                              1.7, 0.4)});
  for (double t : {0.0, 0.3, 2.5, 11.0}) {
    ExpectDerivativeMatchesDifference(constant, t);
    ExpectDerivativeMatchesDifference(ramp, t);
    ExpectDerivativeMatchesDifference(sinusoid, t);
    ExpectDerivativeMatchesDifference(sum, t);
  }
}

TEST(ReferenceTest, SumIsTheSumOfItsTerms) {
  const auto a = std::make_shared<ConstantReference>(V({2.0}));
  const auto b = std::make_shared<SinusoidReference>(V({0.0}), V({1.0}), 1.0);
  const auto c = std::make_shared<RampReference>(V({0.5}), V({-0.25}));
  const SumReference sum({a, b, c});
  Vector r(1), r_dot(1);
  sum.Value(2.0, r);
  sum.Derivative(2.0, r_dot);
  // 2 + sin 2 + (0.5 - 0.25 * 2) and 0 + cos 2 - 0.25: at most three roundings of values < 3,
  // so a few eps times 3.
  EXPECT_NEAR(r(0), 2.0 + std::sin(2.0), 3e-15);
  EXPECT_NEAR(r_dot(0), std::cos(2.0) - 0.25, 1e-15);
  EXPECT_NE(sum.Describe().find(" + "), std::string::npos);
}

// Each component has its own amplitude, frequency and phase, so
// (sin t, cos t) is one SinusoidReference (it needed a SumReference); the one-phase
// constructor gives the same values as before.
TEST(ReferenceTest, SinusoidComponentsHaveTheirOwnFrequencyAndPhase) {
  const SinusoidReference circle(V({0.0, 0.0}), V({1.0, 2.0}), V({1.0, 3.0}),
                                 V({0.0, M_PI / 2.0}));
  Vector r(2), r_dot(2);
  for (double t : {0.0, 0.7, 4.0}) {
    circle.Value(t, r);
    circle.Derivative(t, r_dot);
    // One rounding of sin and one product: a few eps.
    EXPECT_NEAR(r(0), std::sin(t), 4e-16) << t;
    EXPECT_NEAR(r(1), 2.0 * std::cos(3.0 * t), 2e-15) << t;
    EXPECT_NEAR(r_dot(1), -6.0 * std::sin(3.0 * t), 1e-14) << t;
    ExpectDerivativeMatchesDifference(circle, t);
  }
  EXPECT_NE(circle.Describe().find("omega = [1, 3]"), std::string::npos) << circle.Describe();
  const SinusoidReference uniform(V({2.0}), V({1.0}), 1.0, 0.25);
  uniform.Value(1.5, r.head(1));
  EXPECT_EQ(r(0), 2.0 + std::sin(1.0 * 1.5 + 0.25) * 1.0);
  EXPECT_NE(uniform.Describe().find("omega = 1, phase = 0.25"), std::string::npos);
  EXPECT_THROW(SinusoidReference(V({0.0, 0.0}), V({1.0, 1.0}), V({1.0}), V({0.0, 0.0})),
               std::invalid_argument);
}

TEST(ReferenceTest, RejectsBadArguments) {
  EXPECT_THROW(ConstantReference(Vector(0)), std::invalid_argument);
  EXPECT_THROW(ConstantReference(V({std::nan("")})), std::invalid_argument);
  EXPECT_THROW(RampReference(V({1.0}), V({1.0, 2.0})), std::invalid_argument);
  EXPECT_THROW(SinusoidReference(V({1.0}), V({1.0}), std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  try {
    SumReference({std::make_shared<ConstantReference>(V({1.0})),
                  std::make_shared<ConstantReference>(V({1.0, 2.0}))});
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("terms[1] dimension"), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(SumReference({}), std::invalid_argument);
  EXPECT_THROW(SumReference({nullptr}), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
