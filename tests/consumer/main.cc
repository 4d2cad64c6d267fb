// A program of one's own against the installed toolkit: a plant the toolkit does not ship (a
// mass-spring-damper with a cubic spring), its tracking loop, and the horizon T* where the
// simulated loop's stability changes, confirmed by simulating just below and above it.
// Exit status 0 when every result is sane, 1 otherwise.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "lookahead/analysis/boundary_search.h"
#include "lookahead/analysis/closed_loop_stability.h"
#include "lookahead/analysis/envelope_growth_rate.h"
#include "lookahead/analysis/equilibrium.h"
#include "lookahead/analysis/parameter_grid.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/version.h"

namespace {

using namespace lookahead;

// x1' = x2, x2' = -k x1 - k3 x1^3 - c x2 + u, y = x1 (unit mass), with exact Jacobians.
class CubicSpringPlant final : public Plant {
 public:
  std::string name() const override { return "cubic-spring"; }
  int state_dimension() const override { return 2; }
  int input_dimension() const override { return 1; }
  void Dynamics(double, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override {
    xdot << x(1), -k_ * x(0) - k3_ * x(0) * x(0) * x(0) - c_ * x(1) + u(0);
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double, const VectorConstRef& x, const VectorConstRef&, MatrixRef dfdx,
                         MatrixRef dfdu) const override {
    dfdx << 0.0, 1.0, -k_ - 3.0 * k3_ * x(0) * x(0), -c_;
    dfdu << 0.0, 1.0;
  }
  void Output(const VectorConstRef& x, VectorRef y) const override { y(0) = x(0); }
  bool has_analytic_output_jacobian() const override { return true; }
  void OutputJacobian(const VectorConstRef&, MatrixRef dhdx) const override { dhdx << 1.0, 0.0; }

 private:
  double k_ = 1.0, k3_ = 0.5, c_ = 0.4;
};

// The case: track r = 1 with horizon T and alpha = 1, the paper's discretisation (the
// defaults: forward Euler loop, dt = 0.01; Euler lookahead, 100 steps), 60 s.
ClosedLoopCase MakeCase(double T) {
  ClosedLoopCase spec;
  spec.label = "T = " + std::to_string(T);
  spec.plant = std::make_shared<CubicSpringPlant>();
  spec.reference = std::make_shared<ConstantReference>(Vector::Constant(1, 1.0));
  spec.T = T;
  spec.gain = GainSchedule(1.0);
  spec.t_final = 60.0;
  spec.error_window = {0.0, spec.t_final};
  return spec;
}

Vector Target(const ClosedLoopCase& spec) {
  Vector r(spec.reference->dimension());
  spec.reference->Value(0.0, r);
  return r;
}

// T* of the case's simulated loop: every horizon in [0.05, 5] where the spectral radius of one
// loop step at the equilibrium crosses 1 (the case's loop, lookahead and alpha; its T unused).
std::vector<Crossing> FindHorizonBoundaries(const ClosedLoopCase& spec) {
  const LoopDiscretization loop{LoopSchemeForIntegrator(spec.loop.name), *spec.loop.step_size};
  ClosedLoopStabilityAnalyzer analyzer(*spec.plant, FindEquilibrium(*spec.plant, Target(spec)),
                                       {spec.lookahead, spec.sensitivity});
  const double alpha = spec.gain.final_alpha();
  return FindCrossings([&](double T) { return analyzer.Indicator(loop, T, alpha); },
                       LinearGrid(0.05, 5.0, 100));
}

// Envelope growth rate of |y - r| of the case, started at the equilibrium with x1 displaced by
// 1e-3, fitted over the last two thirds of the run.
double SimulatedGrowthRate(ClosedLoopCase spec) {
  const Equilibrium rest = FindEquilibrium(*spec.plant, Target(spec));
  spec.x0 = rest.x;
  spec.x0(0) += 1e-3;
  spec.u0 = rest.u;
  const ClosedLoopCaseRun run = RunClosedLoopCase(spec);
  std::vector<double> e(run.result.sample_count());
  for (std::size_t i = 0; i < e.size(); ++i) e[i] = run.result.outputs(i, 0) - Target(spec)(0);
  return FitEnvelopeGrowth(run.result.time, e, spec.t_final / 3.0).rate;
}

}  // namespace

int main() {
  std::cout << "lookahead " << LOOKAHEAD_VERSION << ", plant " << MakeCase(1.0).plant->name()
            << "\n";
  // Tracking from rest at T = 1; a stable loop settles far below 1e-6 within the 60 s.
  const ClosedLoopCaseRun run = RunClosedLoopCase(MakeCase(1.0));
  const double final_error = std::abs(run.metrics.final_output(0) - 1.0);
  std::cout << "tracking r = 1 at T = 1: mean |r - y| " << run.metrics.mean_abs_error
            << ", final |r - y| " << final_error << (run.metrics.diverged ? ", diverged" : "")
            << "\n";
  bool sane = !run.metrics.diverged && final_error < 1e-6;

  const std::vector<Crossing> boundaries = FindHorizonBoundaries(MakeCase(1.0));
  if (boundaries.empty()) std::cout << "no T* found in [0.05, 5]\n";
  sane = sane && !boundaries.empty();
  for (const Crossing& boundary : boundaries) {
    const double T = boundary.location;
    const double below = SimulatedGrowthRate(MakeCase(0.98 * T));
    const double above = SimulatedGrowthRate(MakeCase(1.02 * T));
    // direction +1: stable below T*, unstable above; -1: the other way round.
    const bool confirmed = boundary.direction > 0 ? (below < 0.0 && above > 0.0)
                                                  : (below > 0.0 && above < 0.0);
    std::cout << "T* = " << T << " (direction " << boundary.direction
              << "), envelope growth rate at 0.98 T*: " << below << " /s, at 1.02 T*: " << above
              << " /s" << (confirmed ? "" : "  NOT CONFIRMED") << "\n";
    sane = sane && confirmed;
  }
  return sane ? 0 : 1;
}
