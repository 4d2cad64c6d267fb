// The NMPC against the finite-horizon LQ tracking solution of a Riccati recursion written
// here, its warm start, its time budget and its box.

#include "lookahead/nmpc/nmpc_controller.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/systems/lti_plant.h"
#include "test_utilities/discrete_lti_flow.h"
#include "test_utilities/duffing_plant.h"
#include "test_utilities/vector_literal.h"

namespace lookahead {
namespace {

using test::V;

constexpr int kLqHorizon = 12;
constexpr double kLqPeriod = 0.1;
constexpr int kLqSteps = 4;  // RK4 steps per interval

IntegratorConfig ControllerRk4() {
  IntegratorConfig config;
  config.name = "rk4";
  config.step_count = kLqSteps;
  return config;
}

LtiPlant LqPlant() {
  return LtiPlant((Matrix(2, 2) << 0.0, 1.0, -2.0, -0.5).finished(),
                  (Matrix(2, 1) << 0.0, 1.0).finished(), (Matrix(1, 2) << 1.0, 0.0).finished());
}

NmpcOptions LqOptions() {
  NmpcOptions options;
  options.horizon_steps = kLqHorizon;
  options.output_weight = V({4.0});
  options.input_change_weight = V({0.05});
  options.terminal_weight = 6.0;
  return options;
}

// The optimal inputs u_0..u_{N-1} of
//   min sum_{i=1}^{N} w_i ||C x_i - r_i||^2_Q + sum_{i=0}^{N-1} ||u_i - u_{i-1}||^2_R,
//   x_{i+1} = A_d x_i + B_d u_i,
// by dynamic programming on z_i = (x_i, u_{i-1}) with v_i = u_i: z_{i+1} = F z_i + G v_i,
// F = [[A_d, 0], [0, 0]], G = [B_d; I]. With V_{i+1}(z) = z^T S z - 2 s^T z (+ const), the
// stage's minimiser is v = K z + kappa, (R + G^T S G) K = R E - G^T S F,
// (R + G^T S G) kappa = G^T s, where E z = u_{i-1}; then
// S_i = (K - E)^T R (K - E) + Acl^T S Acl (+ C_z^T W_i C_z), Acl = F + G K,
// s_i = -(K - E)^T R kappa - Acl^T S G kappa + Acl^T s (+ C_z^T W_i r_i).
std::vector<Vector> RiccatiInputs(const Matrix& a_d, const Matrix& b_d, const Matrix& c,
                                  const Matrix& q, const Matrix& r, double terminal_weight,
                                  const std::vector<Vector>& references, const Vector& x0,
                                  const Vector& u_previous) {
  const Eigen::Index n = a_d.rows(), k = b_d.cols(), m = n + k;
  const int horizon = static_cast<int>(references.size()) - 1;
  Matrix f = Matrix::Zero(m, m);
  f.topLeftCorner(n, n) = a_d;
  Matrix g(m, k);
  g << b_d, Matrix::Identity(k, k);
  Matrix e = Matrix::Zero(k, m);
  e.rightCols(k) = Matrix::Identity(k, k);
  Matrix c_z = Matrix::Zero(c.rows(), m);
  c_z.leftCols(n) = c;
  const auto weight = [&](int i) { return (i == horizon ? terminal_weight : 1.0) * q; };
  Matrix s_matrix = c_z.transpose() * weight(horizon) * c_z;
  Vector s_vector = c_z.transpose() * weight(horizon) * references[horizon];
  std::vector<Matrix> gains(static_cast<std::size_t>(horizon));
  std::vector<Vector> offsets(static_cast<std::size_t>(horizon));
  for (int i = horizon - 1; i >= 0; --i) {
    const Matrix h = r + g.transpose() * s_matrix * g;
    const Matrix gain = h.llt().solve(r * e - g.transpose() * s_matrix * f);
    const Vector offset = h.llt().solve(g.transpose() * s_vector);
    const Matrix closed = f + g * gain;
    const Matrix difference = gain - e;
    Matrix next_s = difference.transpose() * r * difference + closed.transpose() * s_matrix * closed;
    Vector next_v = -difference.transpose() * r * offset -
                    closed.transpose() * s_matrix * g * offset + closed.transpose() * s_vector;
    if (i >= 1) {
      next_s += c_z.transpose() * weight(i) * c_z;
      next_v += c_z.transpose() * weight(i) * references[static_cast<std::size_t>(i)];
    }
    gains[static_cast<std::size_t>(i)] = gain;
    offsets[static_cast<std::size_t>(i)] = offset;
    s_matrix = next_s;
    s_vector = next_v;
  }
  std::vector<Vector> inputs;
  Vector z(m);
  z << x0, u_previous;
  for (int i = 0; i < horizon; ++i) {
    const Vector v = gains[static_cast<std::size_t>(i)] * z + offsets[static_cast<std::size_t>(i)];
    inputs.push_back(v);
    z = f * z + g * v;
  }
  return inputs;
}

void ExpectLqSolution(const std::string& hessian, double tolerance, double agreement) {
  const LtiPlant plant = LqPlant();
  const SinusoidReference reference(V({0.3}), V({0.5}), 1.7);
  NmpcOptions options = LqOptions();
  options.hessian = hessian;
  options.tolerance = tolerance;
  options.max_iterations = 500;
  NmpcController controller(plant, reference, ControllerRk4(), kLqPeriod, options);
  const double t0 = 0.35;
  const Vector x0 = V({0.2, -0.4});
  const Vector u_previous = V({0.6});
  const NmpcSolveReport& report = controller.Solve(t0, x0, u_previous);
  // L-BFGS may stop at IPOPT's acceptable level; the inputs are checked either way.
  ASSERT_TRUE(report.applied) << report.status;

  // The RK4 map over one interval, exactly: the top rows of R(hM)^steps on (x, u, 1).
  const Matrix propagator = test::DiscreteLtiPropagator(plant, kLqPeriod, kLqSteps, 4);
  const Matrix a_d = propagator.topLeftCorner(2, 2);
  const Matrix b_d = propagator.block(0, 2, 2, 1);
  std::vector<Vector> references;
  Vector value(1);
  for (int i = 0; i <= kLqHorizon; ++i) {
    reference.Value(t0 + i * kLqPeriod, value);
    references.push_back(value);
  }
  const std::vector<Vector> expected =
      RiccatiInputs(a_d, b_d, plant.C(), options.output_weight.asDiagonal().toDenseMatrix(),
                    options.input_change_weight.asDiagonal().toDenseMatrix(),
                    options.terminal_weight, references, x0, u_previous);
  const Vector& w = controller.last_solution();
  for (int i = 0; i < kLqHorizon; ++i) {
    EXPECT_NEAR(w(i * 3 + 2), expected[static_cast<std::size_t>(i)](0), agreement)
        << "u_" << i << " with the " << hessian << " Hessian";
  }
  EXPECT_NEAR(report.input(0), expected[0](0), agreement);
}

TEST(NmpcControllerTest, LtiPlantQuadraticCostIsTheRiccatiLqSolution) {
  ExpectLqSolution("gauss-newton", 1e-12, 1e-8);
}

TEST(NmpcControllerTest, LimitedMemoryHessianReachesTheRiccatiLqSolution) {
  ExpectLqSolution("limited-memory", 1e-12, 1e-8);
}

// The exact Lagrangian Hessian: on an LTI plant Phi is affine, so it is the Gauss-Newton one
// plus zero curvature from the constraints, and IPOPT takes Newton steps on the same QP.
TEST(NmpcControllerTest, ExactHessianReachesTheRiccatiLqSolution) {
  ExpectLqSolution("exact", 1e-12, 1e-8);
}

// The Duffing plant tracking a sine over a few samples: each solve starts either from the
// previous solution shifted (warm) or from the cold guess.
std::vector<int> DuffingIterations(bool warm_start, const Vector& lower, const Vector& upper) {
  const test::DuffingPlant plant;
  const SinusoidReference reference(V({0.0}), V({0.8}), 1.5);
  NmpcOptions options;
  options.horizon_steps = 10;
  options.output_weight = V({10.0});
  options.input_change_weight = V({0.01});
  options.warm_start = warm_start;
  options.input_lower = lower;
  options.input_upper = upper;
  NmpcController controller(plant, reference, ControllerRk4(), kLqPeriod, options);
  auto integrator = MakeIntegrator(ControllerRk4());
  Vector x = V({0.5, 0.0});
  Vector u = V({0.0});
  std::vector<int> iterations;
  for (int j = 0; j < 4; ++j) {
    const double t = j * kLqPeriod;
    const NmpcSolveReport& report = controller.Solve(t, x, u);
    EXPECT_TRUE(report.applied) << report.status;
    iterations.push_back(report.iterations);
    u = report.input;
    integrator->Advance(plant, t, t + kLqPeriod, u, x);
  }
  return iterations;
}

TEST(NmpcControllerTest, WarmStartReducesIterations) {
  for (const bool boxed : {false, true}) {
    const Vector lower = boxed ? V({-1.5}) : Vector();
    const Vector upper = boxed ? V({1.5}) : Vector();
    const std::vector<int> cold = DuffingIterations(false, lower, upper);
    const std::vector<int> warm = DuffingIterations(true, lower, upper);
    EXPECT_EQ(cold[0], warm[0]) << "the first solve has nothing to start from";
    int cold_total = 0, warm_total = 0;
    for (std::size_t j = 1; j < cold.size(); ++j) {
      cold_total += cold[j];
      warm_total += warm[j];
    }
    EXPECT_LT(warm_total, cold_total) << (boxed ? "with the box" : "without a box");
    std::printf("iterations after the first solve%s: cold %d, warm %d\n",
                boxed ? " (box)" : "", cold_total, warm_total);
  }
}

TEST(NmpcControllerTest, ExceededTimeBudgetIsReportedAndThePreviousInputHeld) {
  const test::DuffingPlant plant;
  const SinusoidReference reference(V({0.0}), V({0.8}), 1.5);
  NmpcOptions options;
  options.horizon_steps = 20;
  options.time_budget = 1e-9;  // CPU seconds: less than one IPOPT iteration
  NmpcController controller(plant, reference, ControllerRk4(), kLqPeriod, options);
  const Vector previous = V({0.123});
  const NmpcSolveReport& report = controller.Solve(0.0, V({0.5, 0.0}), previous);
  EXPECT_TRUE(report.budget_exceeded);
  EXPECT_FALSE(report.applied);
  EXPECT_GT(report.cpu_seconds, options.time_budget);
  // IPOPT's own status when its coarse clock saw the budget pass, else the one it ended with.
  EXPECT_FALSE(report.status.empty());
  EXPECT_EQ(report.input(0), previous(0));
  // The same problem without a budget solves: the budget is what stopped it.
  options.time_budget = 1e20;
  NmpcController unlimited(plant, reference, ControllerRk4(), kLqPeriod, options);
  EXPECT_TRUE(unlimited.Solve(0.0, V({0.5, 0.0}), previous).applied);
}

TEST(NmpcControllerTest, IterationLimitIsAFailureUnlessAccepted) {
  const test::DuffingPlant plant;
  const SinusoidReference reference(V({0.0}), V({0.8}), 1.5);
  NmpcOptions options;
  options.max_iterations = 1;
  NmpcController strict(plant, reference, ControllerRk4(), kLqPeriod, options);
  const NmpcSolveReport& held = strict.Solve(0.0, V({0.5, 0.0}), V({0.2}));
  EXPECT_EQ(held.status, "Maximum_Iterations_Exceeded");
  EXPECT_FALSE(held.applied);
  EXPECT_EQ(held.input(0), 0.2);
  options.accept_iteration_limit = true;
  NmpcController accepting(plant, reference, ControllerRk4(), kLqPeriod, options);
  const NmpcSolveReport& applied = accepting.Solve(0.0, V({0.5, 0.0}), V({0.2}));
  EXPECT_TRUE(applied.applied);
  EXPECT_TRUE(applied.iteration_limited);
  EXPECT_EQ(applied.iterations, 1);
}

}  // namespace
}  // namespace lookahead
