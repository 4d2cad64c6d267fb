// ControlLaw: names, and the feed-forward law against its known answer. With
// u' = G_u^{-1} (alpha e + r'(t + T) - G_x f) the prediction error e = r(t + T) - g(x, u) obeys
// e' = -alpha e in continuous time; on an LTI plant with the exact (affine) lookahead, one
// forward Euler loop step of size h gives exactly
//   e_{n+1} = (1 - alpha h) e_n + rho_n,  rho_n = r(t_n + h + T) - r(t_n + T) - h r'(t_n + T),
// so |rho_n| <= h^2 max|r''| / 2 and |e_n - (1 - alpha h)^n e_0| <= h max|r''| / (2 alpha). The
// tests compare e(t) with e(0) exp(-alpha t) within exactly that loop-integrator error.

#include "lookahead/control/control_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <memory>
#include <utility>
#include <vector>
#include <stdexcept>

#include "lookahead/control/ramp_reference.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {
namespace {

TEST(ControlLawTest, NamesRoundTripAndUnknownOnesAreRefused) {
  EXPECT_EQ(ParseControlLaw("paper"), ControlLaw::kPaper);
  EXPECT_EQ(ParseControlLaw("feedforward"), ControlLaw::kFeedforward);
  EXPECT_EQ(ControlLawName(ControlLaw::kFeedforward), "feedforward");
  EXPECT_EQ(ControlLawName(ControlLaw::kPaper), "paper");
  EXPECT_THROW(ParseControlLaw("enhanced"), std::invalid_argument);
}

// A damped oscillator x1' = x2, x2' = -2 x1 - 0.5 x2 + u, y = x1.
std::shared_ptr<const LtiPlant> Oscillator() {
  Matrix A(2, 2), B(2, 1), C(1, 2);
  A << 0.0, 1.0, -2.0, -0.5;
  B << 0.0, 1.0;
  C << 1.0, 0.0;
  return std::make_shared<const LtiPlant>(A, B, C);
}

constexpr double kT = 0.5;
constexpr double kAlpha = 3.0;
constexpr double kStep = 0.01;

ClosedLoopCase FeedforwardCase(std::shared_ptr<const Reference> reference, ControlLaw law) {
  ClosedLoopCase c;
  c.plant = Oscillator();
  c.reference = std::move(reference);
  c.predictor.horizon = kT;
  c.controller.gain = GainSchedule(kAlpha);
  c.predictor.derivative_method = "analytic";
  c.controller.law = law;
  c.simulation.t_final = 4.0;
  c.error_window = {0.0, 4.0};
  return c;  // Euler loop, dt = 0.01 (the defaults)
}

// e_i = r(t_i + T) - g(x_i, u_i) at every recorded sample, from an independent predictor.
std::vector<double> PredictionErrors(const ClosedLoopCaseRun& run) {
  PredictorConfig config;
  config.horizon = kT;
  config.derivative_method = "analytic";
  Predictor predictor(*run.spec.plant, config);
  std::vector<double> errors;
  Vector r(1);
  for (std::size_t i = 0; i < run.result.sample_count(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    const Vector x = run.result.states.row(row).transpose();
    const Vector u = run.result.inputs.row(row).transpose();
    run.spec.reference->Value(run.result.time[i] + kT, r);
    errors.push_back(r(0) - predictor.Predict(run.result.time[i], x, u).g(0));
  }
  return errors;
}

// The largest excess of |e(t) - e(0) exp(-alpha t)| over the Euler loop's error bound with
// max|r''| = second_derivative_bound (<= 0: the law decays as the continuous law does).
double ExcessOverBound(const ClosedLoopCaseRun& run, double second_derivative_bound) {
  const std::vector<double> e = PredictionErrors(run);
  double worst = -1.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const double t = run.result.time[i];
    const double n = std::round(t / kStep);
    const double discrete = std::pow(1.0 - kAlpha * kStep, n);
    // Euler's factor against the exponential, the reference's local errors summed over the
    // geometric series, and rounding (hundreds of steps on O(1) numbers: 1e-12).
    const double bound = std::abs(e[0]) * std::abs(discrete - std::exp(-kAlpha * t)) +
                         kStep * second_derivative_bound / (2.0 * kAlpha) + 1e-12;
    worst = std::max(worst, std::abs(e[i] - e[0] * std::exp(-kAlpha * t)) - bound);
  }
  return worst;
}

TEST(ControlLawTest, FeedforwardPredictionErrorDecaysExactlyOnARamp) {
  // r'' = 0: the Euler loop gives e_n = (1 - alpha h)^n e_0 up to rounding.
  auto ramp = std::make_shared<const RampReference>(Vector::Constant(1, 0.2),
                                                    Vector::Constant(1, 0.5));
  const ClosedLoopCaseRun run = RunClosedLoopCase(FeedforwardCase(ramp, ControlLaw::kFeedforward));
  ASSERT_FALSE(run.metrics.diverged);
  const std::vector<double> e = PredictionErrors(run);
  ASSERT_GT(std::abs(e[0]), 0.1);  // a real initial error to decay
  EXPECT_LE(ExcessOverBound(run, 0.0), 0.0);
}

TEST(ControlLawTest, FeedforwardPredictionErrorDecaysAsExponentialOnASinusoid) {
  const double amplitude = 0.3, omega = 1.3;
  auto sine = std::make_shared<const SinusoidReference>(Vector::Constant(1, 0.5),
                                                        Vector::Constant(1, amplitude), omega);
  const ClosedLoopCaseRun run = RunClosedLoopCase(FeedforwardCase(sine, ControlLaw::kFeedforward));
  ASSERT_FALSE(run.metrics.diverged);
  EXPECT_LE(ExcessOverBound(run, amplitude * omega * omega), 0.0);
}

TEST(ControlLawTest, PaperLawDoesNotDecayLikeThatOnASinusoid) {
  // The check above can fail: the paper law leaves e' = -alpha e + r' - G_x f, whose error
  // settles near |r'| / alpha instead of decaying.
  const double amplitude = 0.3, omega = 1.3;
  auto sine = std::make_shared<const SinusoidReference>(Vector::Constant(1, 0.5),
                                                        Vector::Constant(1, amplitude), omega);
  const ClosedLoopCaseRun run = RunClosedLoopCase(FeedforwardCase(sine, ControlLaw::kPaper));
  EXPECT_GT(ExcessOverBound(run, amplitude * omega * omega), 1e-2);
}

}  // namespace
}  // namespace lookahead
