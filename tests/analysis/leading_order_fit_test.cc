#include "lookahead/analysis/leading_order_fit.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "lookahead/analysis/line_fit.h"

namespace lookahead {
namespace {

// Steps h = T / N of the comparison's fixed-step settings, T = 0.5.
std::vector<double> Steps() {
  std::vector<double> h;
  for (int n : {10, 15, 20, 30, 50}) h.push_back(0.5 / n);
  return h;
}

std::vector<double> TwoTermErrors(const std::vector<double>& h, double c, double p, double d) {
  std::vector<double> e;
  for (double hi : h) e.push_back(c * std::pow(hi, p) * (1.0 + d * hi));
  return e;
}

// The minimiser finds d to about sqrt(eps) ~ 1.5e-8 relative (the sum of squares is flat to
// second order at its minimum), which moves p by about that over the range of log h: 1e-6 on
// p and 1e-5 on d leave two orders of magnitude.
constexpr double kOrderTolerance = 1e-6;

TEST(FitLeadingOrderWithNextTerm, RecoversTheOrderAndTheNextTermOfExactTwoTermData) {
  // The pendulum's rk4 g: d = -9.6 (d h_max = -0.48), where a straight line reads 3.67.
  for (const double d : {-9.6, 8.1, 0.0}) {
    const std::vector<double> h = Steps();
    const std::vector<double> e = TwoTermErrors(h, 3.0e-5, 4.0, d);
    const auto fit = FitLeadingOrderWithNextTerm(h, e);
    ASSERT_TRUE(fit.has_value()) << d;
    EXPECT_NEAR(fit->order, 4.0, kOrderTolerance) << d;
    EXPECT_NEAR(fit->next_term_coefficient, d, 1e-5 * std::max(1.0, std::abs(d))) << d;
    EXPECT_NEAR(fit->log_coefficient, std::log(3.0e-5), 1e-5) << d;
    EXPECT_LT(fit->residual, 1e-8) << d;
    EXPECT_EQ(fit->points, 5);
    if (d != 0.0) {
      // The straight line is off by much more than 0.05 on the same data.
      EXPECT_GT(std::abs(FitLogLogLine(h, e)->slope - 4.0), 0.1) << d;
    }
  }
}

TEST(FitLeadingOrderWithNextTerm, FirstOrderWithANegativeErrorConstant) {
  // Signs do not matter (|e|); Euler's error -0.2 h (1 + 3 h).
  const std::vector<double> h = Steps();
  const std::vector<double> e = TwoTermErrors(h, -0.2, 1.0, 3.0);
  const auto fit = FitLeadingOrderWithNextTerm(h, e);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->order, 1.0, kOrderTolerance);
  EXPECT_NEAR(fit->next_term_coefficient, 3.0, 1e-5 * 3.0);
}

TEST(FitLeadingOrderWithNextTerm, ATermBeyondTheModelLeavesASmallBias) {
  // e = h^4 (1 - 9.6 h + 30 h^2): the h^6 term is not modelled; its effect on p is of order
  // 30 h_max^2 = 0.075 at most and averages to a few hundredths over the range.
  std::vector<double> e;
  const std::vector<double> h = Steps();
  for (double hi : h) e.push_back(std::pow(hi, 4) * (1.0 - 9.6 * hi + 30.0 * hi * hi));
  const auto fit = FitLeadingOrderWithNextTerm(h, e);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->order, 4.0, 0.05);
  EXPECT_GT(fit->residual, 0.0);
}

TEST(FitLeadingOrderWithNextTerm, IsEmptyWhenTheDataCannotDetermineOrDoNotFitTheModel) {
  const std::vector<double> h = Steps();
  const std::vector<double> e = TwoTermErrors(h, 1.0, 4.0, -9.6);
  // Three points: three parameters and no degree of freedom.
  EXPECT_FALSE(FitLeadingOrderWithNextTerm({h[0], h[1], h[2]}, {e[0], e[1], e[2]}));
  // Points with a zero or non-finite error or a step <= 0 are not used.
  EXPECT_FALSE(FitLeadingOrderWithNextTerm({h[0], h[1], h[2], h[3]},
                                           {e[0], e[1], e[2], 0.0}));
  EXPECT_FALSE(FitLeadingOrderWithNextTerm({h[0], h[1], h[2], -h[3]},
                                           {e[0], e[1], e[2], e[3]}));
  // One step repeated.
  EXPECT_FALSE(FitLeadingOrderWithNextTerm({0.1, 0.1, 0.1, 0.1}, {1.0, 2.0, 3.0, 4.0}));
  // A "next term" 20 times the leading one at h_max (d h_max = 20) is outside the range of d:
  // the best model in range misses the data by far more than model data are missed.
  const auto outside = FitLeadingOrderWithNextTerm(h, TwoTermErrors(h, 1.0, 4.0, 20.0 / h[0]));
  if (outside) {
    EXPECT_GT(outside->residual, 1e-4);
  }
  EXPECT_THROW(FitLeadingOrderWithNextTerm(h, {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
