// Memoryless plants: Proposition 1 / Eq. 10 for the Newton-Raphson flow, its closed-form error
// dynamics, and quadratic convergence of the discrete Newton-Raphson integrator (Eqs. 1-2).

#include "lookahead/control/memoryless_newton.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "lookahead/control/constant_reference.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/core/errors.h"
#include "lookahead/integrators/integrator_config.h"

namespace lookahead {
namespace {

struct Case {
  std::string name;
  std::shared_ptr<const MemorylessPlant> plant;
  Vector offset;
  Vector amplitude;
};

std::vector<Case> Cases() {
  return {
      {"cubic", std::make_shared<FunctionMemorylessPlant>(MakeCubicMemorylessPlant()),
       Vector::Constant(1, 1.0), Vector::Constant(1, 0.5)},
      {"tanh", std::make_shared<FunctionMemorylessPlant>(MakeTanhMemorylessPlant()),
       Vector::Constant(1, -0.7), Vector::Constant(1, 1.2)},
      {"coupled", std::make_shared<FunctionMemorylessPlant>(MakeCoupledMemorylessPlant()),
       (Vector(2) << 1.0, -2.0).finished(), (Vector(2) << 0.8, 0.6).finished()},
  };
}

// Along the flow, e = r - g(u) obeys e' = r' - alpha e exactly (J J^{-1} = I). For
// r = offset + A sin(omega t) and e(0) = r(0) - g(u0):
//   e(t) = e^{-alpha t} (e(0) - s(0)) + s(t),  s(t) = A omega (alpha cos wt + omega sin wt) /
//   (alpha^2 + omega^2),
// so |s| <= |A| omega / sqrt(alpha^2 + omega^2) <= sup|r'| / alpha (Eq. 10), and the limsup is at
// least 1/sqrt(2) of the bound when omega <= alpha (which makes the bound check able to fail).
TEST(MemorylessNewtonFlowTest, PropositionOneWithSpeedUp) {
  const double omega = 1.0;
  IntegratorConfig rk4;
  rk4.name = "rk4";
  rk4.step_size = 1e-3;
  for (const Case& c : Cases()) {
    for (double alpha : {1.0, 5.0, 20.0}) {
      const SinusoidReference reference(c.offset, c.amplitude, omega);
      const MemorylessNewtonFlow flow(*c.plant, reference, GainSchedule(alpha));
      const int k = c.plant->dimension();
      auto integrator = MakeIntegrator(rk4);
      Vector u = Vector::Zero(k);
      Vector y(k), r(k), e0(k);
      c.plant->Evaluate(u, y);
      reference.Value(0.0, r);
      e0 = r - y;
      const double denominator = alpha * alpha + omega * omega;
      const Vector s0 = c.amplitude * omega * alpha / denominator;
      const Vector no_input(0);
      const double bound = c.amplitude.norm() * omega / alpha;  // sup |r'| / alpha
      double limsup = 0.0;
      double worst_closed_form = 0.0;
      const int samples = 3000;  // 30 s at 0.01
      for (int i = 1; i <= samples; ++i) {
        const double t0 = 0.01 * (i - 1), t1 = 0.01 * i;
        integrator->Advance(flow, t0, t1, no_input, u);
        c.plant->Evaluate(u, y);
        reference.Value(t1, r);
        const Vector e = r - y;
        const Vector s = c.amplitude * omega *
                         ((alpha * std::cos(omega * t1) + omega * std::sin(omega * t1)) /
                          denominator);
        const Vector expected = std::exp(-alpha * t1) * (e0 - s0) + s;
        worst_closed_form = std::max(worst_closed_form, (e - expected).lpNorm<Eigen::Infinity>());
        if (t1 >= 20.0) limsup = std::max(limsup, e.norm());
      }
      // RK4 at h = 1e-3 on a flow with rates <= ~20: global error ~ (alpha h)^4 ~ 1e-7 relative
      // at worst (alpha = 20); 1e-6 absolute on errors of order 1.
      EXPECT_LT(worst_closed_form, 1e-6) << c.name << " alpha = " << alpha;
      // Eq. 10 plus the same discretisation margin.
      EXPECT_LE(limsup, bound + 1e-6) << c.name << " alpha = " << alpha;
      EXPECT_GE(limsup, 0.5 * bound) << c.name << " alpha = " << alpha;
    }
  }
}

// A constant target is reached exponentially: |r - y(t)| = e^{-alpha t} |r - y(0)|.
TEST(MemorylessNewtonFlowTest, ConstantTargetDecaysExponentially) {
  const FunctionMemorylessPlant plant = MakeCoupledMemorylessPlant();
  const ConstantReference reference((Vector(2) << 3.0, -1.0).finished());
  const MemorylessNewtonFlow flow(plant, reference, GainSchedule(2.0));
  IntegratorConfig rk4;
  rk4.name = "rk4";
  rk4.step_size = 1e-3;
  auto integrator = MakeIntegrator(rk4);
  Vector u = Vector::Zero(2);
  Vector y(2);
  const Vector no_input(0);
  integrator->Advance(flow, 0.0, 3.0, no_input, u);
  plant.Evaluate(u, y);
  const Vector e = (Vector(2) << 3.0, -1.0).finished() - y;
  const Vector expected = std::exp(-6.0) * (Vector(2) << 3.0, -1.0).finished();
  // RK4 at alpha h = 2e-3: relative error ~ (alpha h)^4 t ~ 5e-11 of the initial error 3.
  EXPECT_LT((e - expected).lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST(NewtonRaphsonIteratesTest, FirstStepsByHand) {
  // y = u^3 + u, r = 2: u1 = 0 + (2 - 0) / 1 = 2; u2 = 2 + (2 - 10) / 13 = 18 / 13.
  const FunctionMemorylessPlant plant = MakeCubicMemorylessPlant(1.0);
  const auto iterates =
      NewtonRaphsonIterates(plant, Vector::Constant(1, 2.0), Vector::Zero(1), 2);
  ASSERT_EQ(iterates.size(), 3u);
  EXPECT_EQ(iterates[0](0), 0.0);
  EXPECT_EQ(iterates[1](0), 2.0);
  EXPECT_DOUBLE_EQ(iterates[2](0), 18.0 / 13.0);
}

// Quadratic convergence: e_{n+1} <= C e_n^2 with C -> |g''/(2 g')| at the root (0.75 for the
// cubic at u* = 1); 1.5 bounds every ratio before the error reaches rounding (1e-7, below which
// e_n^2 is under 1e-14 and the ratio measures rounding).
TEST(NewtonRaphsonIteratesTest, ConvergesQuadraticallyToAConstantTarget) {
  const FunctionMemorylessPlant plant = MakeCubicMemorylessPlant(1.0);
  const auto iterates =
      NewtonRaphsonIterates(plant, Vector::Constant(1, 2.0), Vector::Zero(1), 10);
  int checked = 0;
  for (std::size_t n = 1; n + 1 < iterates.size(); ++n) {
    const double e = std::abs(iterates[n](0) - 1.0);
    const double e_next = std::abs(iterates[n + 1](0) - 1.0);
    if (e < 1e-7) break;
    EXPECT_LT(e_next / (e * e), 1.5) << "n = " << n;
    ++checked;
  }
  EXPECT_GE(checked, 3);
  EXPECT_LT(std::abs(iterates.back()(0) - 1.0), 1e-15);

  // Two dimensions, by the residual |r - g(u_n)|, which converges quadratically as well.
  const FunctionMemorylessPlant coupled = MakeCoupledMemorylessPlant();
  const Vector r = (Vector(2) << 4.0, -3.0).finished();
  const auto iterates2 = NewtonRaphsonIterates(coupled, r, Vector::Zero(2), 8);
  Vector y(2);
  std::vector<double> residuals;
  for (const Vector& u : iterates2) {
    coupled.Evaluate(u, y);
    residuals.push_back((r - y).norm());
  }
  int quadratic = 0;
  for (std::size_t n = 0; n + 1 < residuals.size() && residuals[n] > 1e-7; ++n) {
    // The residual Newton constant is |g''| |g'^{-1}| / 2 <= 0.1 * ~1 / 2 here; 1 is generous.
    EXPECT_LT(residuals[n + 1] / (residuals[n] * residuals[n]), 1.0) << "n = " << n;
    ++quadratic;
  }
  EXPECT_GE(quadratic, 2);
  EXPECT_LT(residuals.back(), 1e-13);
}

TEST(MemorylessNewtonTest, SingularAndBadInput) {
  // y = u^3 has dg/du = 0 at u = 0.
  const FunctionMemorylessPlant flat(
      "flat-cubic", 1, [](const VectorConstRef& u, VectorRef y) { y(0) = u(0) * u(0) * u(0); },
      [](const VectorConstRef& u, MatrixRef j) { j(0, 0) = 3.0 * u(0) * u(0); });
  const ConstantReference reference(Vector::Constant(1, 1.0));
  const MemorylessNewtonFlow flow(flat, reference);
  Vector u_dot(1);
  EXPECT_THROW(flow.Dynamics(0.5, Vector::Zero(1), Vector(0), u_dot), SingularJacobianError);
  EXPECT_THROW(NewtonRaphsonIterates(flat, Vector::Constant(1, 1.0), Vector::Zero(1), 3),
               SingularJacobianError);

  const ConstantReference wrong(Vector::Constant(2, 1.0));
  try {
    const MemorylessNewtonFlow bad(flat, wrong);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("reference dimension"), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(NewtonRaphsonIterates(flat, Vector::Constant(2, 1.0), Vector::Zero(1), 3),
               std::invalid_argument);
  EXPECT_THROW(NewtonRaphsonIterates(flat, Vector::Constant(1, 1.0), Vector::Zero(1), -1),
               std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
