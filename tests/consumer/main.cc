// A program of one's own against the installed toolkit: a plant the toolkit does not ship (a
// mass-spring-damper with a cubic spring), its tracking loop, and the horizons T* where the
// loop's stability changes, continuous and simulated, from one library call that confirms each
// simulated-loop T* by simulating just below and above it. Exit status 0 when every result is
// sane, 1 otherwise.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "lookahead/analysis/case_boundary.h"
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

}  // namespace

int main() {
  const auto plant = std::make_shared<CubicSpringPlant>();
  std::cout << "lookahead " << LOOKAHEAD_VERSION << ", plant " << plant->name() << "\n";

  // Tracking r = 1 from rest with T = 1, alpha = 1 and the paper's discretisation (the
  // defaults: forward Euler loop, dt = 0.01; Euler lookahead, 100 steps), for 60 s.
  ClosedLoopCase tracking;
  tracking.label = "T = 1";
  tracking.plant = plant;
  tracking.reference = std::make_shared<ConstantReference>(Vector::Constant(1, 1.0));
  tracking.simulation.t_final = 60.0;
  tracking.error_window = {0.0, 60.0};
  const ClosedLoopCaseRun run = RunClosedLoopCase(tracking);
  const double final_error = std::abs(run.metrics.final_output(0) - 1.0);
  std::cout << "tracking r = 1 at T = 1: mean |r - y| " << run.metrics.mean_abs_error
            << ", final |r - y| " << final_error << (run.metrics.diverged ? ", diverged" : "")
            << "\n";
  bool sane = !run.metrics.diverged && final_error < 1e-6;  // settles far below 1e-6 in 60 s

  // Every T* in [0.05, 5] at alpha = 1 for the continuous loop and the simulated Euler loop
  // (dt = 0.01) at the equilibrium for r = 1; each simulated-loop crossing is confirmed by
  // simulating at 0.98 T* and 1.02 T* (envelope growth rates of opposite sign).
  CaseBoundarySpec boundary;
  boundary.plant = plant;
  boundary.target = Vector::Constant(1, 1.0);
  boundary.T_range = {0.05, 5.0, 100, false};
  boundary.loops = {{"continuous", 0.0}, {"euler", 0.01}};
  boundary.confirmation.enabled = true;
  for (const CaseBoundaryRow& row : FindCaseBoundaries(boundary)) {
    std::cout << row.loop.integrator << " loop:";
    if (row.crossings.empty()) std::cout << " no T* in [0.05, 5]";
    sane = sane && !row.crossings.empty();
    for (std::size_t i = 0; i < row.crossings.size(); ++i) {
      const CrossingCheck& check = row.checks[i];
      std::cout << " T* = " << row.crossings[i].location;
      if (!check.simulated) {  // the continuous loop has no step to simulate with
        std::cout << " (" << check.note << ")";
        continue;
      }
      std::cout << " (growth rate " << check.growth_rate_below << " /s below, "
                << check.growth_rate_above << " /s above"
                << (check.confirmed ? ")" : ", NOT CONFIRMED)");
      sane = sane && check.confirmed;
    }
    std::cout << "\n";
  }
  return sane ? 0 : 1;
}
