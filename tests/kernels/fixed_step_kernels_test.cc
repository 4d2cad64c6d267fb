// The fixed-step loops of fixed_step_kernels.h along their three routes: compiled into a
// FixedSizePlant, through the virtual functions with compile-time sizes (n <= 4, k <= 2), and
// through them with dynamic sizes; and the input-only sensitivities of each route.
#include <limits>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "lookahead/integrators/euler_integrator.h"
#include "lookahead/integrators/runge_kutta4_integrator.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/analytic_systems.h"
#include "test_utilities/discrete_lti_flow.h"
#include "test_utilities/numeric_constants.h"

namespace lookahead {
namespace {

using test::kEps;

constexpr int kKernelSteps = 50;

/// The pendulum seen only through the OdeSystem virtual functions: no compiled fast path, so
/// the integrators run their own copy of the loop on it.
class VirtualOnlySystem final : public OdeSystem {
 public:
  explicit VirtualOnlySystem(const OdeSystem& inner) : inner_(inner) {}
  int state_dimension() const override { return inner_.state_dimension(); }
  int input_dimension() const override { return inner_.input_dimension(); }
  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override {
    inner_.Dynamics(t, x, u, xdot);
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                         MatrixRef dfdx, MatrixRef dfdu) const override {
    inner_.DynamicsJacobians(t, x, u, dfdx, dfdu);
  }
  void DynamicsAndJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                            VectorRef xdot, MatrixRef dfdx, MatrixRef dfdu) const override {
    inner_.DynamicsAndJacobians(t, x, u, xdot, dfdx, dfdu);
  }

 private:
  const OdeSystem& inner_;
};

std::unique_ptr<Integrator> MakeScheme(const std::string& scheme) {
  const FixedStepSettings settings{std::nullopt, kKernelSteps};
  if (scheme == "euler") return std::make_unique<EulerIntegrator>(settings);
  return std::make_unique<RungeKutta4Integrator>(settings);
}

struct Result {
  Vector x;
  Matrix dx_dx0;
  Matrix dx_du;
  Matrix dx_du_alone;  // from AdvanceWithInputSensitivity
  Vector x_plain;      // from Advance
};

Result RunAllRoutes(Integrator& integrator, const OdeSystem& system, const Vector& x0,
                    const Vector& u, double T) {
  const Eigen::Index n = x0.size();
  Result r{x0, Matrix(n, n), Matrix(n, u.size()), Matrix(n, u.size()), x0};
  integrator.AdvanceWithSensitivities(system, 0.0, T, u, r.x, r.dx_dx0, r.dx_du);
  Vector x = x0;
  integrator.AdvanceWithInputSensitivity(system, 0.0, T, u, x, r.dx_du_alone);
  EXPECT_EQ(x, r.x) << "the state must not depend on which sensitivities are carried";
  integrator.Advance(system, 0.0, T, u, r.x_plain);
  return r;
}

TEST(FixedSizePlantTest, OnlyAFixedSizePlantHasTheCompiledPath) {
  const InvertedPendulumPlant pendulum;
  const VirtualOnlySystem wrapped(pendulum);
  Vector x = Vector::Zero(2);
  const VectorConstRef u_view(Vector::Zero(1));
  VectorRef x_view(x);
  const FixedStepGrid grid(0.0, 1.0, FixedStepSettings{std::nullopt, 10});
  const FixedStepRun run{FixedStepScheme::kEuler, &grid, &u_view, &x_view, nullptr, nullptr};
  EXPECT_TRUE(pendulum.RunFixedStepKernel(run));
  EXPECT_FALSE(wrapped.RunFixedStepKernel(run));
}

class FixedStepKernelsTest : public ::testing::TestWithParam<std::string> {};

TEST_P(FixedStepKernelsTest, CompiledPathMatchesTheVirtualPath) {
  // The same operations in the same order on both routes: bit-identical where the compiler
  // contracts nothing (x86-64), and within a few roundings per step where it forms FMAs.
  const InvertedPendulumPlant pendulum(1.0, 0.2);
  const VirtualOnlySystem wrapped(pendulum);
  Vector x0(2);
  x0 << 0.7, -0.4;
  const Vector u = Vector::Constant(1, 0.3);
  auto integrator = MakeScheme(GetParam());
  const Result compiled = RunAllRoutes(*integrator, pendulum, x0, u, 1.5);
  const Result virtual_path = RunAllRoutes(*integrator, wrapped, x0, u, 1.5);
  const double tolerance = 8.0 * kKernelSteps * kEps;
  EXPECT_LT(test::RelativeError(compiled.x, virtual_path.x), tolerance);
  EXPECT_LT(test::RelativeError(compiled.x_plain, virtual_path.x_plain), tolerance);
  EXPECT_LT(test::RelativeError(compiled.dx_dx0, virtual_path.dx_dx0), tolerance);
  EXPECT_LT(test::RelativeError(compiled.dx_du, virtual_path.dx_du), tolerance);
  EXPECT_LT(test::RelativeError(compiled.dx_du_alone, virtual_path.dx_du_alone), tolerance);
  // Without sensitivities the state follows the same map.
  EXPECT_LT(test::RelativeError(compiled.x_plain, compiled.x), tolerance);
}

TEST_P(FixedStepKernelsTest, InputSensitivityAloneIsTheDxDuColumnsOfTheFullOne) {
  // Column j of W follows its own recursion, so carrying dx/dx0 or not changes nothing on the
  // compile-time-size routes (coefficient-wise arithmetic, same order).
  const InvertedPendulumPlant pendulum;
  const VirtualOnlySystem wrapped(pendulum);
  Vector x0(2);
  x0 << -0.2, 0.5;
  const Vector u = Vector::Constant(1, -0.1);
  auto integrator = MakeScheme(GetParam());
  for (const OdeSystem* system : {static_cast<const OdeSystem*>(&pendulum),
                                  static_cast<const OdeSystem*>(&wrapped)}) {
    const Result r = RunAllRoutes(*integrator, *system, x0, u, 1.0);
    EXPECT_EQ(r.dx_du_alone, r.dx_du);
  }
}

TEST_P(FixedStepKernelsTest, EveryRouteGivesTheExactDiscreteMapOnLtiPlants) {
  // N steps on an LTI plant are R(hM)^N exactly (R the scheme's stability polynomial): states,
  // dx/dx0, dx/du and dx/du alone agree with it to rounding, about N n operations of relative
  // size eps. n = 3, k = 2 takes the compile-time sizes, n = 6, k = 3 the dynamic storage.
  const int order = GetParam() == "euler" ? 1 : 4;
  for (const LtiPlant& plant : {MakeRandomStableLti(3, 2, 11u), MakeRandomStableLti(6, 3, 5u)}) {
    const Eigen::Index n = plant.state_dimension();
    const Eigen::Index k = plant.input_dimension();
    const double T = 0.8;
    const Vector x0 = Vector::LinSpaced(n, 0.3, -0.4);
    const Vector u = Vector::LinSpaced(k, 1.0, 2.0);
    auto integrator = MakeScheme(GetParam());
    const Result r = RunAllRoutes(*integrator, plant, x0, u, T);
    const Matrix P = test::DiscreteLtiPropagator(plant, T, kKernelSteps, order);
    Vector w(n + k + 1);
    w << x0, u, 1.0;
    const double tolerance = 1e3 * kEps;  // N = 50 steps times a few roundings, with margin
    EXPECT_LT(test::RelativeError(r.x, (P * w).head(n)), tolerance) << plant.name() << " n " << n;
    EXPECT_LT(test::RelativeError(r.x_plain, (P * w).head(n)), tolerance) << "n " << n;
    EXPECT_LT(test::RelativeError(r.dx_dx0, P.topLeftCorner(n, n)), tolerance) << "n " << n;
    EXPECT_LT(test::RelativeError(r.dx_du, P.block(0, n, n, k)), tolerance) << "n " << n;
    EXPECT_LT(test::RelativeError(r.dx_du_alone, P.block(0, n, n, k)), tolerance) << "n " << n;
  }
}

INSTANTIATE_TEST_SUITE_P(BothSchemes, FixedStepKernelsTest, ::testing::Values("euler", "rk4"));

}  // namespace
}  // namespace lookahead
