// Seeded property test of Proposition 1 (Eq. 10) on random memoryless plants: along the
// Newton-Raphson flow u' = alpha (dg/du)^{-1} (r - g(u)), limsup |r - y| <= sup |r'| / alpha.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "lookahead/control/memoryless_newton.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/systems/memoryless_plant.h"

namespace lookahead {
namespace {

/// y = M u + c tanh(u) componentwise, M = 2 I + N with |N| small and c in [0, 0.5]:
/// dg/du = M + c diag(1 - tanh^2) stays diagonally dominant, so it is invertible everywhere.
FunctionMemorylessPlant MakeRandomPlant(int k, std::mt19937& generator) {
  std::uniform_real_distribution<double> off_diagonal(-0.4 / k, 0.4 / k);
  std::uniform_real_distribution<double> curvature(0.0, 0.5);
  Matrix M = 2.0 * Matrix::Identity(k, k);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      if (i != j) M(i, j) = off_diagonal(generator);
  const double c = curvature(generator);
  return FunctionMemorylessPlant(
      "random-memoryless", k,
      [M, c](const VectorConstRef& u, VectorRef y) {
        y.noalias() = M * u;
        y += c * u.array().tanh().matrix();
      },
      [M, c](const VectorConstRef& u, MatrixRef jacobian) {
        jacobian = M;
        jacobian.diagonal() += (c * (1.0 - u.array().tanh().square())).matrix();
      });
}

TEST(RandomMemorylessPropertyTest, PropositionOneBoundHolds) {
  std::mt19937 generator(20261213u);
  std::uniform_int_distribution<int> dimension(1, 3);
  std::uniform_real_distribution<double> amplitude(0.2, 2.0);
  std::uniform_real_distribution<double> frequency(0.3, 3.0);
  for (int trial = 0; trial < 24; ++trial) {
    const int k = dimension(generator);
    const FunctionMemorylessPlant plant = MakeRandomPlant(k, generator);
    Vector offset(k), amp(k);
    for (int i = 0; i < k; ++i) {
      offset[i] = amplitude(generator) - 1.0;
      amp[i] = amplitude(generator);
    }
    const double omega = frequency(generator);
    const SinusoidReference reference(offset, amp, omega);
    // sup |r'| in the Euclidean norm of Eq. 10: |amp| omega (all components share sin).
    const double sup_rate = amp.norm() * omega;
    for (double alpha : {1.0, 5.0, 20.0}) {
      const MemorylessNewtonFlow flow(plant, reference, GainSchedule(alpha));
      IntegratorConfig config;
      config.name = "rk4";
      config.step_size = 0.2 / (alpha * std::max(1.0, omega));  // resolves both time scales
      auto integrator = MakeIntegrator(config);
      // Run 10 + 20 / alpha time units (the error contracts like e^{-alpha t}), then measure
      // max |r - y| over two periods. RK4's error at this step is ~1e-6 of the signal, far
      // below the 2 % margin allowed on the bound.
      Vector u = Vector::Zero(k);
      const double settle = 10.0 + 20.0 / alpha;
      integrator->Advance(flow, 0.0, settle, Vector(0), u);
      double worst = 0.0;
      const double period = 2.0 * M_PI / omega;
      const int samples = 400;
      Vector y(k), r(k);
      double t = settle;
      for (int i = 1; i <= samples; ++i) {
        const double next = settle + 2.0 * period * i / samples;
        integrator->Advance(flow, t, next, Vector(0), u);
        t = next;
        plant.Evaluate(u, y);
        reference.Value(t, r);
        worst = std::max(worst, (r - y).norm());
      }
      EXPECT_LE(worst, 1.02 * sup_rate / alpha)
          << "trial " << trial << " k " << k << " alpha " << alpha;
      // The bound is attained within a factor: e' = r' - alpha e gives |e| -> |r'| / sqrt(alpha^2
      // + omega^2) for a sinusoid, so the test would notice a controller that does nothing.
      EXPECT_GE(worst, 0.5 * sup_rate / std::sqrt(alpha * alpha + omega * omega))
          << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace lookahead
