// The contract every integrator keeps, run for each name of the factory.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lookahead/core/errors.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/integrators/integrator_registry.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "test_utilities/analytic_systems.h"
#include "test_utilities/numeric_constants.h"
#include "test_utilities/test_names.h"

namespace lookahead {
namespace {

using test::kEps;

IntegratorConfig ConfigFor(const std::string& name) {
  IntegratorConfig config;
  config.name = name;
  if (IsFixedStepIntegratorName(name)) config.step_count = 50;
  if (IntegratorReadsTolerances(name)) {  // a fixed-step scheme refuses a tolerance
    config.rtol = 1e-9;
    config.atol = 1e-11;
  }
  return config;
}

/// x' = 1 with a record of the largest time the right-hand side saw.
class UnitRateSystem : public OdeSystem {
 public:
  int state_dimension() const override { return 1; }
  int input_dimension() const override { return 0; }
  void Dynamics(double t, const VectorConstRef&, const VectorConstRef&,
                VectorRef xdot) const override {
    latest_time_ = std::max(latest_time_, t);
    xdot[0] = 1.0;
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double, const VectorConstRef&, const VectorConstRef&, MatrixRef dfdx,
                         MatrixRef) const override {
    dfdx(0, 0) = 0.0;
  }
  mutable double latest_time_ = -std::numeric_limits<double>::infinity();
};

class IntegratorContractTest : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Integrator> integrator_ = MakeIntegrator(ConfigFor(GetParam()));
};

TEST_P(IntegratorContractTest, LandsOnTheEndTimeWithoutOvershoot) {
  // x' = 1 from x = 0: x(t1) = t1 - t0 for every consistent scheme, up to rounding of the sum
  // of the step lengths (a few eps per step).
  UnitRateSystem system;
  Vector x = Vector::Zero(1);
  integrator_->Advance(system, 0.25, 1.0, Vector(0), x);
  EXPECT_NEAR(x[0], 0.75, 1e3 * kEps);
  EXPECT_LE(system.latest_time_, 1.0);
}

TEST_P(IntegratorContractTest, ZeroLengthIntervalChangesNothing) {
  const InvertedPendulumPlant plant;
  Vector x(2);
  x << 0.3, -0.1;
  const Vector before = x;
  Matrix dx_dx0 = Matrix::Constant(2, 2, 7.0), dx_du = Matrix::Constant(2, 1, 7.0);
  integrator_->AdvanceWithSensitivities(plant, 2.0, 2.0, Vector::Ones(1), x, dx_dx0, dx_du);
  EXPECT_EQ(x, before);
  EXPECT_EQ(dx_dx0, Matrix::Identity(2, 2));
  EXPECT_EQ(dx_du, Matrix::Zero(2, 1));
  EXPECT_EQ(integrator_->statistics().calls, 0);
  EXPECT_EQ(integrator_->statistics().rhs_evaluations, 0);
}

TEST_P(IntegratorContractTest, InputSensitivityAloneMatchesTheFullSensitivity) {
  // The same state and dx/du as AdvanceWithSensitivities. Fixed-step schemes carry only dx/du
  // (each column of W follows its own recursion: bit-identical), the odeint schemes compute dx/dx0
  // and drops it (bit-identical); CVODES integrates the k sensitivities alone, so its error
  // control sees fewer of them and may choose other steps: both answers are then within the
  // global error of the exact flow, a small multiple of rtol = 1e-9 here.
  const InvertedPendulumPlant plant;
  Vector x0(2);
  x0 << 0.6, -0.2;
  const Vector u = Vector::Constant(1, 0.25);
  Vector x_full = x0, x_alone = x0;
  Matrix dx_dx0(2, 2), dx_du(2, 1), dx_du_alone(2, 1);
  integrator_->AdvanceWithSensitivities(plant, 0.5, 1.5, u, x_full, dx_dx0, dx_du);
  const IntegratorStatistics full = integrator_->statistics();
  integrator_->ResetStatistics();
  integrator_->AdvanceWithInputSensitivity(plant, 0.5, 1.5, u, x_alone, dx_du_alone);
  EXPECT_EQ(integrator_->statistics().calls, 1);
  EXPECT_GT(integrator_->statistics().sensitivity_rhs_evaluations, 0);
  if (GetParam().rfind("cvodes", 0) == 0) {
    const double tolerance = 1e3 * 1e-9;
    EXPECT_LT(test::RelativeError(x_alone, x_full), tolerance);
    EXPECT_LT(test::RelativeError(dx_du_alone, dx_du), tolerance);
    return;
  }
  EXPECT_EQ(x_alone, x_full);
  EXPECT_EQ(dx_du_alone, dx_du);
  EXPECT_EQ(integrator_->statistics().steps, full.steps);
  EXPECT_EQ(integrator_->statistics().sensitivity_rhs_evaluations,
            full.sensitivity_rhs_evaluations);
}

TEST_P(IntegratorContractTest, InputSensitivityAloneChecksItsArguments) {
  const InvertedPendulumPlant plant;
  Vector x(2);
  x << 0.3, -0.1;
  const Vector before = x;
  Matrix dx_du = Matrix::Constant(2, 1, 7.0);
  integrator_->AdvanceWithInputSensitivity(plant, 2.0, 2.0, Vector::Ones(1), x, dx_du);
  EXPECT_EQ(x, before);
  EXPECT_EQ(dx_du, Matrix::Zero(2, 1));
  EXPECT_EQ(integrator_->statistics().calls, 0);
  Matrix wrong(2, 2);
  try {
    integrator_->AdvanceWithInputSensitivity(plant, 0.0, 1.0, Vector::Ones(1), x, wrong);
    FAIL() << "a 2 x 2 dx_du accepted for k = 1";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("dx_du"), std::string::npos) << error.what();
  }
  EXPECT_THROW(integrator_->AdvanceWithInputSensitivity(plant, 0.0, 1.0, Vector::Ones(2), x,
                                                        dx_du),
               std::invalid_argument);
}

TEST_P(IntegratorContractTest, GoingBackwardsIsRefused) {
  const InvertedPendulumPlant plant;
  Vector x = Vector::Zero(2);
  try {
    integrator_->Advance(plant, 1.0, 0.5, Vector::Zero(1), x);
    FAIL() << "t1 < t0 accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("t1 = 0.5"), std::string::npos) << error.what();
  }
}

TEST_P(IntegratorContractTest, BadArgumentsAreRefusedByName) {
  const InvertedPendulumPlant plant;
  Vector wrong_size = Vector::Zero(3);
  EXPECT_THROW(integrator_->Advance(plant, 0.0, 1.0, Vector::Zero(1), wrong_size),
               std::invalid_argument);
  Vector x = Vector::Zero(2);
  EXPECT_THROW(integrator_->Advance(plant, 0.0, 1.0, Vector::Zero(2), x), std::invalid_argument);
  x[1] = std::nan("");
  try {
    integrator_->Advance(plant, 0.0, 1.0, Vector::Zero(1), x);
    FAIL() << "NaN state accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("x[1] = nan"), std::string::npos) << error.what();
  }
  x[1] = 0.0;
  EXPECT_THROW(integrator_->Advance(plant, 0.0, std::numeric_limits<double>::infinity(),
                                    Vector::Zero(1), x),
               std::invalid_argument);
  Matrix bad(3, 2), dx_du(2, 1);
  EXPECT_THROW(
      integrator_->AdvanceWithSensitivities(plant, 0.0, 1.0, Vector::Zero(1), x, bad, dx_du),
      std::invalid_argument);
}

TEST_P(IntegratorContractTest, ReinitialisationAcrossSystemsAndCalls) {
  // A run on another system (other dimensions) in between must not change the answer.
  const InvertedPendulumPlant pendulum;
  const test::HarmonicOscillator oscillator(2.0);
  const test::ScalarLinearSystem scalar(-0.5);
  auto pendulum_run = [&](Integrator& integrator) {
    Vector x(2);
    x << 0.2, 0.0;
    Matrix dx_dx0(2, 2), dx_du(2, 1);
    integrator.AdvanceWithSensitivities(pendulum, 0.0, 1.0, Vector::Constant(1, 0.1), x, dx_dx0,
                                        dx_du);
    return std::make_pair(x, dx_du);
  };
  const auto first = pendulum_run(*integrator_);
  Vector y = Vector::Ones(1);
  integrator_->Advance(scalar, 0.0, 3.0, Vector::Ones(1), y);
  Vector z = Vector::Ones(2);
  integrator_->Advance(oscillator, 0.0, 1.0, Vector::Zero(1), z);
  const auto again = pendulum_run(*integrator_);
  const auto fresh = pendulum_run(*integrator_->Clone());
  EXPECT_EQ(first.first, again.first);
  EXPECT_EQ(first.second, again.second);
  EXPECT_EQ(first.first, fresh.first);
  EXPECT_EQ(first.second, fresh.second);
}

TEST_P(IntegratorContractTest, StatisticsAreCountedAndReset) {
  const InvertedPendulumPlant plant;
  Vector x(2);
  x << 0.5, 0.0;
  integrator_->Advance(plant, 0.0, 1.0, Vector::Zero(1), x);
  const IntegratorStatistics after_plain = integrator_->statistics();
  EXPECT_EQ(after_plain.calls, 1);
  EXPECT_GT(after_plain.steps, 0);
  EXPECT_GE(after_plain.rhs_evaluations, after_plain.steps);
  Matrix dx_dx0(2, 2), dx_du(2, 1);
  integrator_->AdvanceWithSensitivities(plant, 1.0, 2.0, Vector::Zero(1), x, dx_dx0, dx_du);
  const IntegratorStatistics& total = integrator_->statistics();
  EXPECT_EQ(total.calls, 2);
  EXPECT_GT(total.steps, after_plain.steps);
  EXPECT_GT(total.sensitivity_rhs_evaluations, 0);
  integrator_->ResetStatistics();
  EXPECT_EQ(integrator_->statistics().steps, 0);
  EXPECT_EQ(integrator_->statistics().calls, 0);
}

/// x' = NaN: a right-hand side gone bad.
class NotANumberSystem : public OdeSystem {
 public:
  int state_dimension() const override { return 1; }
  int input_dimension() const override { return 0; }
  void Dynamics(double, const VectorConstRef&, const VectorConstRef&,
                VectorRef xdot) const override {
    xdot[0] = std::nan("");
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double, const VectorConstRef&, const VectorConstRef&, MatrixRef dfdx,
                         MatrixRef) const override {
    dfdx(0, 0) = 0.0;
  }
};

TEST_P(IntegratorContractTest, NonFiniteStateIsASolverErrorNotASilentNan) {
  const NotANumberSystem system;
  Vector x = Vector::Zero(1);
  EXPECT_THROW(integrator_->Advance(system, 0.0, 1.0, Vector(0), x), SolverError);
  Matrix dx_dx0(1, 1), dx_du(1, 0);
  x.setZero();
  EXPECT_THROW(integrator_->AdvanceWithSensitivities(system, 0.0, 1.0, Vector(0), x, dx_dx0, dx_du),
               SolverError);
}

// Every integrator of the registry in double precision; one that needs a plant with an
// extended-precision model (reference-mp: the test systems here are written for double only)
// keeps this contract in integrators/reference_mp_integrator_test.
std::vector<std::string> DoublePrecisionIntegratorNames() {
  std::vector<std::string> names;
  for (const IntegratorEntry& entry : IntegratorRegistry()) {
    if (!entry.needs_extended_precision_model) names.push_back(entry.name);
  }
  return names;
}

INSTANTIATE_TEST_SUITE_P(AllIntegrators, IntegratorContractTest,
                         ::testing::ValuesIn(DoublePrecisionIntegratorNames()),
                         [](const auto& info) { return test::GoogleTestName(info.param); });

}  // namespace
}  // namespace lookahead
