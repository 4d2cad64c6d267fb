#include "lookahead/analysis/closed_loop_rest.h"

#include <algorithm>
#include <string>

#include <Eigen/LU>

#include "lookahead/analysis/equilibrium.h"
#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/closed_loop_system.h"
#include "lookahead/systems/finite_difference_jacobian.h"

namespace lookahead {
namespace {

constexpr const char* kRestScheme = "newton-closed-loop-rest";

// The start of the Newton iteration: the given one, or the model's equilibrium for r(0).
Vector RestStart(const ClosedLoopCase& spec, const Plant& model,
                 const ClosedLoopRestOptions& options) {
  const int size = model.state_dimension() + model.input_dimension();
  if (options.initial_z.size() != 0) {
    RequireDimension("ClosedLoopRestOptions", "initial_z", options.initial_z.size(), size);
    RequireFinite("ClosedLoopRestOptions", "initial_z", options.initial_z);
    return options.initial_z;
  }
  Vector r(spec.reference->dimension());
  spec.reference->Value(0.0, r);
  const Equilibrium equilibrium = FindEquilibrium(model, r);
  Vector z(size);
  z << equilibrium.x, equilibrium.u;
  return z;
}

}  // namespace

ClosedLoopRest FindClosedLoopRest(const ClosedLoopCase& spec,
                                  const ClosedLoopRestOptions& options) {
  ValidateClosedLoopCase(spec);
  RequirePositive("ClosedLoopRestOptions", "tolerance", options.tolerance);
  if (options.max_iterations < 1) {
    ThrowInvalidArgument("ClosedLoopRestOptions", "max_iterations",
                         std::to_string(options.max_iterations), ">= 1");
  }
  const Plant& model = spec.model ? *spec.model : *spec.plant;
  Predictor predictor(model, spec.predictor);
  NewtonFlowController controller(predictor, *spec.reference, spec.controller);
  const ClosedLoopSystem system(controller, *spec.plant);
  const Vector no_input(0);
  const auto F = [&](const VectorConstRef& z, VectorRef value) {
    system.Dynamics(0.0, z, no_input, value);
  };

  ClosedLoopRest rest;
  rest.z = RestStart(spec, model, options);
  const Eigen::Index size = rest.z.size();
  Vector value(size), trial_value(size);
  rest.jacobian.resize(size, size);
  F(rest.z, value);
  for (;;) {
    rest.residual = value.lpNorm<Eigen::Infinity>();
    CentralDifferenceJacobian(F, rest.z, size, rest.jacobian);
    if (rest.residual <= options.tolerance * std::max(1.0, rest.z.lpNorm<Eigen::Infinity>())) {
      break;
    }
    if (rest.iterations == options.max_iterations) {
      throw SolverError(kRestScheme, "NO_CONVERGENCE", 0, 0.0, 0.0,
                        "|F|_inf = " + FormatNumber(rest.residual) + " after " +
                            std::to_string(rest.iterations) + " iterations");
    }
    const Eigen::PartialPivLU<Matrix> lu(rest.jacobian);
    if (!(lu.rcond() > 1e-14)) {
      throw SolverError(kRestScheme, "SINGULAR_JACOBIAN", 0, 0.0, 0.0,
                        "DF(z) singular at iteration " + std::to_string(rest.iterations));
    }
    const Vector step = lu.solve(value);
    double fraction = 1.0;
    Vector trial = rest.z - step;
    F(trial, trial_value);
    // Halve while the residual does not decrease (at most 30 times: the step is then noise).
    for (int halving = 0; halving < 30 && !(trial_value.lpNorm<Eigen::Infinity>() <
                                             rest.residual); ++halving) {
      fraction *= 0.5;
      trial = rest.z - fraction * step;
      F(trial, trial_value);
    }
    rest.z = trial;
    value = trial_value;
    ++rest.iterations;
  }
  rest.output.resize(spec.plant->output_dimension());
  spec.plant->Output(rest.z.head(spec.plant->state_dimension()), rest.output);
  return rest;
}

}  // namespace lookahead
