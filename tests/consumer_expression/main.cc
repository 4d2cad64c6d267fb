// A program of one's own against the installed lookahead::expression: the cubic spring of
// tests/consumer written as text, its Jacobians checked against the hand-derived ones, and the
// tracking case of r = 1 run on it. Exit status 0 when every result is sane, 1 otherwise.
#include <cmath>
#include <iostream>
#include <memory>

#include "lookahead/control/constant_reference.h"
#include "lookahead/expression/expression_plant.h"
#include "lookahead/simulation/closed_loop_case.h"

int main() {
  using namespace lookahead;
  ExpressionPlantSpec spec;
  spec.name = "cubic-spring";
  spec.states = {"x1", "x2"};
  spec.inputs = {"u"};
  spec.parameters = {{"k", 1.0}, {"k3", 0.5}, {"c", 0.4}};
  spec.f = {"x2", "-k*x1 - k3*x1^3 - c*x2 + u"};
  spec.h = {"x1"};
  const std::shared_ptr<const Plant> plant = MakeExpressionPlant(spec);

  // df/dx = [[0, 1], [-k - 3 k3 x1^2, -c]], df/du = [0; 1] at x1 = 0.5: -1.375.
  Matrix dfdx(2, 2), dfdu(2, 1);
  plant->DynamicsJacobians(0.0, Vector{{0.5, -0.2}}, Vector{{0.1}}, dfdx, dfdu);
  bool sane = dfdx(0, 0) == 0.0 && dfdx(0, 1) == 1.0 && dfdx(1, 0) == -1.375 &&
              std::abs(dfdx(1, 1) + 0.4) < 1e-15 && dfdu(0, 0) == 0.0 && dfdu(1, 0) == 1.0;
  std::cout << "plant " << plant->name() << ", df/dx(1, 0) at x1 = 0.5: " << dfdx(1, 0) << "\n";

  ClosedLoopCase tracking;
  tracking.label = "T = 1";
  tracking.plant = plant;
  tracking.reference = std::make_shared<ConstantReference>(Vector::Constant(1, 1.0));
  tracking.simulation.t_final = 60.0;
  tracking.error_window = {0.0, 60.0};
  const ClosedLoopCaseRun run = RunClosedLoopCase(tracking);
  const double final_error = std::abs(run.metrics.final_output(0) - 1.0);
  std::cout << "tracking r = 1 at T = 1: final |r - y| " << final_error << "\n";
  sane = sane && !run.metrics.diverged && final_error < 1e-6;  // as tests/consumer's plant
  return sane ? 0 : 1;
}
