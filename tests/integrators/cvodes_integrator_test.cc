#include "lookahead/integrators/cvodes_integrator.h"

#include <cmath>
#include <cstdint>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "lookahead/core/errors.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/analytic_systems.h"

namespace lookahead {

// Readable parameter values in gtest messages (found by argument-dependent lookup).
void PrintTo(CvodesIntegrator::Method method, std::ostream* out) {
  *out << (method == CvodesIntegrator::Method::kBdf ? "kBdf" : "kAdams");
}

namespace {

using Method = CvodesIntegrator::Method;
using test::HarmonicOscillator;
using test::PolynomialInTime;
using test::RelativeError;
using test::ScalarLinearSystem;

constexpr double kRtol = 1e-10;
constexpr double kAtol = 1e-12;
// CVODES keeps each step's local error below rtol |x| + atol (weighted RMS norm). The global
// error is the sum of the local errors carried forward by the flow; for these non-stiff
// problems over a few time units (growth at most e^{1.5}, a handful of error-test margins and
// the O(10) ratio between global and local error of variable-order methods) it stays within
// 100 rtol relative.
constexpr double kGlobalErrorFactor = 100.0;
constexpr double kStateTolerance = kGlobalErrorFactor * kRtol;
// The acceptance criterion for dg/du of the position example at rtol = 1e-10.
constexpr double kInputDerivativeTolerance = 1e-8;

CvodesIntegrator::Options TightOptions(Method method) {
  CvodesIntegrator::Options options;
  options.method = method;
  options.rtol = kRtol;
  options.atol = kAtol;
  return options;
}

std::string MethodName(const ::testing::TestParamInfo<Method>& info) {
  return info.param == Method::kBdf ? "Bdf" : "Adams";
}

class CvodesIntegratorTest : public ::testing::TestWithParam<Method> {
 protected:
  CvodesIntegrator MakeIntegrator() const { return CvodesIntegrator(TightOptions(GetParam())); }
};

TEST_P(CvodesIntegratorTest, NameReflectsMethod) {
  const CvodesIntegrator integrator = MakeIntegrator();
  EXPECT_EQ(integrator.name(), GetParam() == Method::kBdf ? "cvodes-bdf" : "cvodes-adams");
  EXPECT_FALSE(integrator.is_fixed_step());
}

TEST_P(CvodesIntegratorTest, ScalarLinearStateAndSensitivitiesMatchClosedForm) {
  for (const double lambda : {-0.8, 0.6}) {
    SCOPED_TRACE("lambda = " + std::to_string(lambda));
    const ScalarLinearSystem system(lambda);
    CvodesIntegrator integrator = MakeIntegrator();
    const double t0 = 0.25;
    const double t1 = 2.25;
    const double x0 = 1.3;
    const Vector u = Vector::Constant(1, -0.4);
    Vector x = Vector::Constant(1, x0);
    Matrix dx_dx0(1, 1);
    Matrix dx_du(1, 1);
    integrator.AdvanceWithSensitivities(system, t0, t1, u, x, dx_dx0, dx_du);

    const double duration = t1 - t0;
    EXPECT_LT(RelativeError(x, Vector::Constant(1, system.Flow(duration, x0, u[0]))),
              kStateTolerance);
    EXPECT_LT(RelativeError(dx_dx0, Matrix::Constant(1, 1, system.FlowDx0(duration))),
              kStateTolerance);
    EXPECT_LT(RelativeError(dx_du, Matrix::Constant(1, 1, system.FlowDu(duration))),
              kStateTolerance);
  }
}

// The oscillator's flow is affine in (x0, u), so the closed-form sensitivities are flows too:
// column i of dx/dx0 is Flow(T, e_i, 0) and dx/du is Flow(T, 0, 1).
TEST_P(CvodesIntegratorTest, HarmonicOscillatorStateAndSensitivitiesMatchClosedForm) {
  const HarmonicOscillator system(2.0);
  CvodesIntegrator integrator = MakeIntegrator();
  const double duration = 3.0;
  const Vector x0 = (Vector(2) << 0.5, -0.2).finished();
  const Vector u = Vector::Constant(1, 0.3);
  Vector x = x0;
  Matrix dx_dx0(2, 2);
  Matrix dx_du(2, 1);
  integrator.AdvanceWithSensitivities(system, 1.0, 1.0 + duration, u, x, dx_dx0, dx_du);

  Matrix expected_dx_dx0(2, 2);
  expected_dx_dx0.col(0) = system.Flow(duration, Vector::Unit(2, 0), 0.0);
  expected_dx_dx0.col(1) = system.Flow(duration, Vector::Unit(2, 1), 0.0);
  const Vector expected_dx_du = system.Flow(duration, Vector::Zero(2), 1.0);
  EXPECT_LT(RelativeError(x, system.Flow(duration, x0, u[0])), kStateTolerance);
  EXPECT_LT(RelativeError(dx_dx0, expected_dx_dx0), kStateTolerance);
  EXPECT_LT(RelativeError(dx_du, expected_dx_du), kStateTolerance);
}

TEST_P(CvodesIntegratorTest, AdvanceWithoutSensitivitiesMatchesClosedForm) {
  const HarmonicOscillator system(2.0);
  CvodesIntegrator integrator = MakeIntegrator();
  const Vector x0 = (Vector(2) << -0.7, 0.4).finished();
  const Vector u = Vector::Constant(1, -1.1);
  Vector x = x0;
  integrator.Advance(system, 0.0, 2.5, u, x);
  EXPECT_LT(RelativeError(x, system.Flow(2.5, x0, u[0])), kStateTolerance);
}

// Paper Eqs. 28-29 for x1' = x2 - r, x2' = a x2 + u, y = x1 (r = 2).
TEST_P(CvodesIntegratorTest, PositionExampleMatchesPaperEquations28And29) {
  const double r = 2.0;
  const double x1 = 0.4;
  const double x2 = -0.3;
  const double u_value = 0.8;
  for (const double a : {-1.0, 0.5}) {
    const LtiPlant plant = MakePositionWithDrag(a, r);
    for (const double T : {0.5, 1.0, 3.0}) {
      SCOPED_TRACE("a = " + std::to_string(a) + ", T = " + std::to_string(T));
      CvodesIntegrator integrator = MakeIntegrator();
      Vector x = (Vector(2) << x1, x2).finished();
      const Vector u = Vector::Constant(1, u_value);
      Matrix dx_dx0(2, 2);
      Matrix dx_du(2, 1);
      integrator.AdvanceWithSensitivities(plant, 0.0, T, u, x, dx_dx0, dx_du);
      const double g = (plant.C() * x)(0);
      const double dg_du = (plant.C() * dx_du)(0, 0);

      const double growth = std::exp(a * T) - 1.0;  // e^{aT} - 1
      const double expected_g =
          x1 + growth / a * x2 + growth / (a * a) * u_value - T * u_value / a - r * T;
      const double expected_dg_du = (growth - a * T) / (a * a);
      EXPECT_LT(RelativeError(Vector::Constant(1, g), Vector::Constant(1, expected_g)),
                kStateTolerance);
      EXPECT_LT(std::abs(dg_du - expected_dg_du) / std::abs(expected_dg_du),
                kInputDerivativeTolerance);
    }
  }
}

// dx/du alone runs a solver of its own with the k sensitivities: it meets Eq. 29 as the full one
// does, and calls of the three kinds interleaved on one integrator repeat a fresh integrator's
// answers exactly (each solver is re-initialised, never re-created).
TEST_P(CvodesIntegratorTest, InputSensitivityAloneMatchesEquation29AndReusesItsSolver) {
  const double r = 2.0;
  const Vector x0 = (Vector(2) << 0.4, -0.3).finished();
  const double u_value = 0.8;
  const Vector u = Vector::Constant(1, u_value);
  CvodesIntegrator reused = MakeIntegrator();
  for (const double a : {-1.0, 0.5}) {
    const LtiPlant plant = MakePositionWithDrag(a, r);
    for (const double T : {0.5, 3.0}) {
      SCOPED_TRACE("a = " + std::to_string(a) + ", T = " + std::to_string(T));
      Vector x_full = x0, x_plain = x0, x_alone = x0, x_fresh = x0;
      Matrix dx_dx0(2, 2), dx_du_full(2, 1), dx_du_alone(2, 1), dx_du_fresh(2, 1);
      reused.AdvanceWithSensitivities(plant, 0.0, T, u, x_full, dx_dx0, dx_du_full);
      reused.Advance(plant, 0.0, T, u, x_plain);
      reused.AdvanceWithInputSensitivity(plant, 0.0, T, u, x_alone, dx_du_alone);
      CvodesIntegrator fresh = MakeIntegrator();
      fresh.AdvanceWithInputSensitivity(plant, 0.0, T, u, x_fresh, dx_du_fresh);
      EXPECT_EQ(x_alone, x_fresh);
      EXPECT_EQ(dx_du_alone, dx_du_fresh);
      const double growth = std::exp(a * T) - 1.0;
      const double expected_dg_du = (growth - a * T) / (a * a);
      const double dg_du = (plant.C() * dx_du_alone)(0, 0);
      EXPECT_LT(std::abs(dg_du - expected_dg_du) / std::abs(expected_dg_du),
                kInputDerivativeTolerance);
      EXPECT_LT(RelativeError(x_alone, x_full), kStateTolerance);
    }
  }
  // k = 0: nothing to integrate beyond the state.
  const PolynomialInTime no_input(2);
  Vector x = Vector::Constant(1, 0.5);
  Matrix empty(1, 0);
  reused.AdvanceWithInputSensitivity(no_input, 1.0, 2.0, Vector(0), x, empty);
  EXPECT_LT(RelativeError(x, Vector::Constant(1, 0.5 + (8.0 - 1.0) / 3.0)), kStateTolerance);
}

// A system with n = 1, k = 0 (x' = t^2) exercises the empty dx/du.
TEST_P(CvodesIntegratorTest, SystemWithoutInputHasIdentityStateSensitivity) {
  const PolynomialInTime system(2);
  CvodesIntegrator integrator = MakeIntegrator();
  Vector x = Vector::Constant(1, 0.5);
  Matrix dx_dx0(1, 1);
  Matrix dx_du(1, 0);
  integrator.AdvanceWithSensitivities(system, 1.0, 2.0, Vector(0), x, dx_dx0, dx_du);
  EXPECT_LT(RelativeError(x, Vector::Constant(1, 0.5 + (8.0 - 1.0) / 3.0)), kStateTolerance);
  EXPECT_LT(RelativeError(dx_dx0, Matrix::Identity(1, 1)), kStateTolerance);
}

struct Call {
  double t0;
  double t1;
  Vector x0;
  double u;
  bool with_sensitivities;
};

// Re-initialisation (CVodeReInit, CVodeSensReInit, CVodeSensToggleOff) restores the solver's
// whole state, so a reused solver repeats a fresh one's arithmetic exactly.
TEST_P(CvodesIntegratorTest, ReusedSolverMatchesFreshSolverExactly) {
  const HarmonicOscillator system(1.5);
  const std::vector<Call> calls = {
      {0.0, 0.5, (Vector(2) << 1.0, 0.0).finished(), 0.2, true},
      {0.5, 1.0, (Vector(2) << 0.3, -0.4).finished(), -0.1, false},
      {1.0, 4.0, (Vector(2) << -2.0, 1.0).finished(), 1.5, false},
      {4.0, 4.1, (Vector(2) << 0.0, 0.0).finished(), 0.0, true},
      {-3.0, 2.0, (Vector(2) << 5.0, 5.0).finished(), -3.0, true},
      {2.0, 2.001, (Vector(2) << 0.1, 0.2).finished(), 0.4, false},
      {0.0, 0.5, (Vector(2) << 1.0, 0.0).finished(), 0.2, true},
  };
  CvodesIntegrator reused = MakeIntegrator();
  for (std::size_t i = 0; i < calls.size(); ++i) {
    SCOPED_TRACE("call " + std::to_string(i));
    const Call& call = calls[i];
    const Vector u = Vector::Constant(1, call.u);
    CvodesIntegrator fresh = MakeIntegrator();
    Vector x_reused = call.x0;
    Vector x_fresh = call.x0;
    if (call.with_sensitivities) {
      Matrix dx_dx0_reused(2, 2), dx_du_reused(2, 1), dx_dx0_fresh(2, 2), dx_du_fresh(2, 1);
      reused.AdvanceWithSensitivities(system, call.t0, call.t1, u, x_reused, dx_dx0_reused,
                                      dx_du_reused);
      fresh.AdvanceWithSensitivities(system, call.t0, call.t1, u, x_fresh, dx_dx0_fresh,
                                     dx_du_fresh);
      EXPECT_EQ(dx_dx0_reused, dx_dx0_fresh);
      EXPECT_EQ(dx_du_reused, dx_du_fresh);
    } else {
      reused.Advance(system, call.t0, call.t1, u, x_reused);
      fresh.Advance(system, call.t0, call.t1, u, x_fresh);
    }
    EXPECT_EQ(x_reused, x_fresh);
    // And both are right.
    EXPECT_LT(RelativeError(x_reused, system.Flow(call.t1 - call.t0, call.x0, call.u)),
              kStateTolerance);
  }
}

TEST_P(CvodesIntegratorTest, SwitchingSystemDimensionRecreatesSolver) {
  const ScalarLinearSystem scalar(-0.5);
  const HarmonicOscillator oscillator(1.0);
  const PolynomialInTime polynomial(1);
  CvodesIntegrator integrator = MakeIntegrator();
  const Vector u = Vector::Constant(1, 0.7);
  for (int round = 0; round < 2; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    Vector x1 = Vector::Constant(1, 2.0);
    Matrix dx1_dx0(1, 1), dx1_du(1, 1);
    integrator.AdvanceWithSensitivities(scalar, 0.0, 1.5, u, x1, dx1_dx0, dx1_du);
    EXPECT_LT(RelativeError(x1, Vector::Constant(1, scalar.Flow(1.5, 2.0, 0.7))),
              kStateTolerance);
    EXPECT_LT(RelativeError(dx1_du, Matrix::Constant(1, 1, scalar.FlowDu(1.5))),
              kStateTolerance);

    const Vector x0 = (Vector(2) << 1.0, -1.0).finished();
    Vector x2 = x0;
    Matrix dx2_dx0(2, 2), dx2_du(2, 1);
    integrator.AdvanceWithSensitivities(oscillator, 0.0, 1.5, u, x2, dx2_dx0, dx2_du);
    EXPECT_LT(RelativeError(x2, oscillator.Flow(1.5, x0, 0.7)), kStateTolerance);
    EXPECT_LT(RelativeError(dx2_du, oscillator.Flow(1.5, Vector::Zero(2), 1.0)),
              kStateTolerance);

    // x' = t: x(t1) = x(t0) + (t1^2 - t0^2) / 2.
    Vector x3 = Vector::Constant(1, 1.0);
    integrator.Advance(polynomial, 1.0, 3.0, Vector(0), x3);
    EXPECT_LT(RelativeError(x3, Vector::Constant(1, 1.0 + (9.0 - 1.0) / 2.0)), kStateTolerance);
  }
}

IntegratorStatistics Times(const IntegratorStatistics& statistics, int factor) {
  IntegratorStatistics result;
  for (int i = 0; i < factor; ++i) result += statistics;
  return result;
}

void ExpectEqualStatistics(const IntegratorStatistics& actual,
                           const IntegratorStatistics& expected) {
  EXPECT_EQ(actual.calls, expected.calls);
  EXPECT_EQ(actual.steps, expected.steps);
  EXPECT_EQ(actual.rhs_evaluations, expected.rhs_evaluations);
  EXPECT_EQ(actual.sensitivity_rhs_evaluations, expected.sensitivity_rhs_evaluations);
  EXPECT_EQ(actual.jacobian_evaluations, expected.jacobian_evaluations);
  EXPECT_EQ(actual.rejected_steps, expected.rejected_steps);
}

// CVODES resets its counters on re-initialisation; the integrator must add each call's counts,
// so n identical calls count exactly n times one call.
TEST_P(CvodesIntegratorTest, StatisticsAccumulateOverCalls) {
  const HarmonicOscillator system(2.0);
  const Vector x0 = (Vector(2) << 1.0, 0.5).finished();
  const Vector u = Vector::Constant(1, 0.25);
  constexpr int kCalls = 5;
  Matrix dx_dx0(2, 2), dx_du(2, 1);

  CvodesIntegrator single = MakeIntegrator();
  Vector x = x0;
  single.AdvanceWithSensitivities(system, 0.0, 2.0, u, x, dx_dx0, dx_du);
  const IntegratorStatistics one_call = single.statistics();
  EXPECT_EQ(one_call.calls, 1);
  EXPECT_GT(one_call.steps, 0);
  EXPECT_GT(one_call.rhs_evaluations, 0);
  EXPECT_GT(one_call.sensitivity_rhs_evaluations, 0);
  EXPECT_GT(one_call.jacobian_evaluations, 0);
  EXPECT_GE(one_call.rejected_steps, 0);

  CvodesIntegrator repeated = MakeIntegrator();
  for (int i = 0; i < kCalls; ++i) {
    x = x0;
    repeated.AdvanceWithSensitivities(system, 0.0, 2.0, u, x, dx_dx0, dx_du);
  }
  ExpectEqualStatistics(repeated.statistics(), Times(one_call, kCalls));

  // Without sensitivities nothing is counted as a sensitivity evaluation; Adams (fixed-point
  // iteration) then never needs df/dx.
  repeated.ResetStatistics();
  x = x0;
  repeated.Advance(system, 0.0, 2.0, u, x);
  const IntegratorStatistics plain = repeated.statistics();
  EXPECT_EQ(plain.calls, 1);
  EXPECT_GT(plain.steps, 0);
  EXPECT_GT(plain.rhs_evaluations, 0);
  EXPECT_EQ(plain.sensitivity_rhs_evaluations, 0);
  if (GetParam() == Method::kBdf) {
    EXPECT_GT(plain.jacobian_evaluations, 0);
  } else {
    EXPECT_EQ(plain.jacobian_evaluations, 0);
  }
}

TEST_P(CvodesIntegratorTest, TooManyStepsThrowsSolverError) {
  CvodesIntegrator::Options options = TightOptions(GetParam());
  options.max_steps = 1;
  CvodesIntegrator integrator(options);
  const HarmonicOscillator system(2.0);
  const Vector u = Vector::Constant(1, 0.0);
  for (const bool with_sensitivities : {false, true}) {
    SCOPED_TRACE(with_sensitivities ? "with sensitivities" : "without sensitivities");
    Vector x = (Vector(2) << 1.0, 0.0).finished();
    Matrix dx_dx0(2, 2), dx_du(2, 1);
    try {
      if (with_sensitivities) {
        integrator.AdvanceWithSensitivities(system, 0.0, 100.0, u, x, dx_dx0, dx_du);
      } else {
        integrator.Advance(system, 0.0, 100.0, u, x);
      }
      ADD_FAILURE() << "expected SolverError";
    } catch (const SolverError& error) {
      EXPECT_EQ(error.flag_name(), "CV_TOO_MUCH_WORK");
      EXPECT_LT(error.flag(), 0);
      EXPECT_EQ(error.scheme(), integrator.name());
      EXPECT_TRUE(std::isfinite(error.time()));
      // One step was taken before the limit stopped the solver.
      EXPECT_GT(error.time(), 0.0);
      EXPECT_LT(error.time(), 100.0);
      EXPECT_GT(error.step(), 0.0);
    }
  }
}

struct DynamicsFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct JacobianFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// x' = -x + u that throws from Dynamics or DynamicsJacobians once t passes throw_after.
class ThrowingSystem : public OdeSystem {
 public:
  enum class Where { kDynamics, kJacobians };
  ThrowingSystem(Where where, double throw_after) : where_(where), throw_after_(throw_after) {}
  int state_dimension() const override { return 1; }
  int input_dimension() const override { return 1; }
  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override {
    if (where_ == Where::kDynamics && t > throw_after_) throw DynamicsFailure("dynamics failed");
    xdot[0] = -x[0] + u[0];
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double t, const VectorConstRef& /*x*/, const VectorConstRef& /*u*/,
                         MatrixRef dfdx, MatrixRef dfdu) const override {
    if (where_ == Where::kJacobians && t > throw_after_) throw JacobianFailure("jacobian failed");
    dfdx(0, 0) = -1.0;
    dfdu(0, 0) = 1.0;
  }

 private:
  Where where_;
  double throw_after_;
};

TEST_P(CvodesIntegratorTest, ExceptionFromCallbacksPropagatesAndSolverRecovers) {
  CvodesIntegrator integrator = MakeIntegrator();
  const Vector u = Vector::Constant(1, 1.0);
  Vector x = Vector::Constant(1, 1.0);
  Matrix dx_dx0(1, 1), dx_du(1, 1);

  // A failing callback must end the solve at once. Regression: SUNDIALS 6.4's fixed-point
  // solver (Adams) treats the failure as a recoverable convergence failure, and CVODES then
  // crept towards t = 0.5 in ever smaller steps until max_steps (100000). Reaching t = 0.5 at
  // rtol = 1e-10 takes a few hundred steps at most.
  constexpr std::int64_t kPromptStepLimit = 1000;
  const ThrowingSystem throwing_dynamics(ThrowingSystem::Where::kDynamics, 0.5);
  EXPECT_THROW(integrator.Advance(throwing_dynamics, 0.0, 2.0, u, x), DynamicsFailure);
  EXPECT_LT(integrator.statistics().steps, kPromptStepLimit);
  integrator.ResetStatistics();
  x.setConstant(1.0);
  EXPECT_THROW(
      integrator.AdvanceWithSensitivities(throwing_dynamics, 0.0, 2.0, u, x, dx_dx0, dx_du),
      DynamicsFailure);
  EXPECT_LT(integrator.statistics().steps, kPromptStepLimit);

  // The sensitivity RHS (both methods) evaluates the Jacobians.
  integrator.ResetStatistics();
  const ThrowingSystem throwing_jacobians(ThrowingSystem::Where::kJacobians, 0.5);
  x.setConstant(1.0);
  EXPECT_THROW(
      integrator.AdvanceWithSensitivities(throwing_jacobians, 0.0, 2.0, u, x, dx_dx0, dx_du),
      JacobianFailure);
  EXPECT_LT(integrator.statistics().steps, kPromptStepLimit);

  // The same solver memory still integrates correctly afterwards: x' = -x + u.
  const ScalarLinearSystem system(-1.0);
  x.setConstant(1.0);
  integrator.AdvanceWithSensitivities(system, 0.0, 2.0, u, x, dx_dx0, dx_du);
  EXPECT_LT(RelativeError(x, Vector::Constant(1, system.Flow(2.0, 1.0, 1.0))), kStateTolerance);
  EXPECT_LT(RelativeError(dx_du, Matrix::Constant(1, 1, system.FlowDu(2.0))), kStateTolerance);
}

TEST_P(CvodesIntegratorTest, CloneHasSameOptionsAndZeroStatistics) {
  CvodesIntegrator::Options options = TightOptions(GetParam());
  options.max_steps = 1234;
  options.sensitivity_error_control = false;
  CvodesIntegrator original(options);
  const ScalarLinearSystem system(-1.0);
  Vector x = Vector::Constant(1, 1.0);
  original.Advance(system, 0.0, 1.0, Vector::Constant(1, 0.0), x);

  const std::unique_ptr<Integrator> clone = original.Clone();
  ASSERT_NE(clone, nullptr);
  EXPECT_EQ(clone->name(), original.name());
  EXPECT_EQ(clone->statistics().calls, 0);
  const auto* cvodes_clone = dynamic_cast<const CvodesIntegrator*>(clone.get());
  ASSERT_NE(cvodes_clone, nullptr);
  EXPECT_EQ(cvodes_clone->options().method, options.method);
  EXPECT_EQ(cvodes_clone->options().rtol, options.rtol);
  EXPECT_EQ(cvodes_clone->options().atol, options.atol);
  EXPECT_EQ(cvodes_clone->options().max_steps, options.max_steps);
  EXPECT_EQ(cvodes_clone->options().sensitivity_error_control, false);
}

TEST_P(CvodesIntegratorTest, MovedIntegratorKeepsWorking) {
  const ScalarLinearSystem system(-0.3);
  const Vector u = Vector::Constant(1, 0.5);
  CvodesIntegrator original = MakeIntegrator();
  Vector x = Vector::Constant(1, 1.0);
  original.Advance(system, 0.0, 1.0, u, x);

  CvodesIntegrator moved(std::move(original));
  EXPECT_EQ(moved.statistics().calls, 1);
  x.setConstant(1.0);
  moved.Advance(system, 0.0, 1.0, u, x);
  EXPECT_LT(RelativeError(x, Vector::Constant(1, system.Flow(1.0, 1.0, 0.5))), kStateTolerance);

  // Assigning the other method's integrator takes over its name and options.
  const Method other = GetParam() == Method::kBdf ? Method::kAdams : Method::kBdf;
  CvodesIntegrator assigned(TightOptions(other));
  assigned = std::move(moved);
  EXPECT_EQ(assigned.name(), GetParam() == Method::kBdf ? "cvodes-bdf" : "cvodes-adams");
  EXPECT_EQ(assigned.options().method, GetParam());
  EXPECT_EQ(assigned.statistics().calls, 2);
  x.setConstant(1.0);
  assigned.Advance(system, 0.0, 1.0, u, x);
  EXPECT_LT(RelativeError(x, Vector::Constant(1, system.Flow(1.0, 1.0, 0.5))), kStateTolerance);
}

INSTANTIATE_TEST_SUITE_P(BothMethods, CvodesIntegratorTest,
                         ::testing::Values(Method::kBdf, Method::kAdams), MethodName);

void ExpectInvalidOption(const CvodesIntegrator::Options& options, const std::string& name) {
  try {
    CvodesIntegrator integrator(options);
    ADD_FAILURE() << "expected std::invalid_argument naming " << name;
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(name + " = "), std::string::npos) << error.what();
  }
}

TEST(CvodesIntegratorOptionsTest, RejectsBadOptions) {
  for (const double bad : {0.0, -1e-8, std::nan("")}) {
    CvodesIntegrator::Options options;
    options.rtol = bad;
    ExpectInvalidOption(options, "rtol");
    options = CvodesIntegrator::Options{};
    options.atol = bad;
    ExpectInvalidOption(options, "atol");
  }
  for (const long bad : {0L, -5L}) {
    CvodesIntegrator::Options options;
    options.max_steps = bad;
    ExpectInvalidOption(options, "max_steps");
    options = CvodesIntegrator::Options{};
    options.max_error_test_failures = static_cast<int>(bad);
    ExpectInvalidOption(options, "max_error_test_failures");
    options = CvodesIntegrator::Options{};
    options.max_convergence_failures = static_cast<int>(bad);
    ExpectInvalidOption(options, "max_convergence_failures");
  }
  {
    CvodesIntegrator::Options options;
    options.initial_step = -1e-3;
    ExpectInvalidOption(options, "initial_step");
  }
}

/// x' = -1000 x whose reported Jacobian has the wrong sign: Newton's iteration matrix
/// I - gamma J is then wrong by 2 gamma 1000, so the corrector cannot converge on a long step.
class WrongJacobianStiffSystem : public OdeSystem {
 public:
  int state_dimension() const override { return 1; }
  int input_dimension() const override { return 0; }
  void Dynamics(double, const VectorConstRef& x, const VectorConstRef&,
                VectorRef xdot) const override {
    xdot[0] = -1000.0 * x[0];
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double, const VectorConstRef&, const VectorConstRef&, MatrixRef dfdx,
                         MatrixRef) const override {
    dfdx(0, 0) = +1000.0;
  }
};

TEST(CvodesFailureTest, ConvergenceFailureIsASolverError) {
  // With one convergence failure allowed per step and a first step of 0.1 (100 time constants),
  // the corrector's failure ends the solve with CV_CONV_FAILURE.
  CvodesIntegrator::Options options;
  options.method = CvodesIntegrator::Method::kBdf;
  options.max_convergence_failures = 1;
  options.initial_step = 0.1;
  CvodesIntegrator integrator(options);
  const WrongJacobianStiffSystem system;
  Vector x = Vector::Ones(1);
  try {
    integrator.Advance(system, 0.0, 1.0, Vector(0), x);
    FAIL() << "no SolverError";
  } catch (const SolverError& error) {
    EXPECT_EQ(error.flag_name(), "CV_CONV_FAILURE") << error.what();
    EXPECT_TRUE(std::isfinite(error.time()));
    EXPECT_EQ(error.scheme(), "cvodes-bdf");
  }
}

TEST(CvodesFailureTest, ErrorTestFailureIsASolverError) {
  // A first step of 1 on x' = -1000 x misses the local error tolerance by many orders of
  // magnitude; with one error-test failure allowed per step, CVODES gives up with
  // CV_ERR_FAILURE (the Jacobian is right, so the corrector converges).
  for (const auto method : {CvodesIntegrator::Method::kBdf, CvodesIntegrator::Method::kAdams}) {
    CvodesIntegrator::Options options;
    options.method = method;
    options.max_error_test_failures = 1;
    options.initial_step = 1.0;
    CvodesIntegrator integrator(options);
    const test::ScalarLinearSystem system(-1000.0);
    Vector x = Vector::Ones(1);
    try {
      integrator.Advance(system, 0.0, 2.0, Vector::Zero(1), x);
      FAIL() << "no SolverError";
    } catch (const SolverError& error) {
      // Adams' fixed-point corrector may diverge before the error test: both are the step
      // failing on the stiff problem, reported with the solver's flag, time and step.
      const bool expected = error.flag_name() == "CV_ERR_FAILURE" ||
                            (method == CvodesIntegrator::Method::kAdams &&
                             error.flag_name() == "CV_CONV_FAILURE");
      EXPECT_TRUE(expected) << error.what();
      EXPECT_TRUE(std::isfinite(error.time()));
    }
  }
}

TEST(CvodesIntegratorOptionsTest, AcceptsDefaults) {
  EXPECT_NO_THROW(CvodesIntegrator(CvodesIntegrator::Options{}));
  CvodesIntegrator::Options options;
  options.max_steps = 1;
  EXPECT_NO_THROW(CvodesIntegrator{options});
}

}  // namespace
}  // namespace lookahead
