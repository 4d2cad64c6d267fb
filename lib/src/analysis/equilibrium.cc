#include "lookahead/analysis/equilibrium.h"

#include <string>

#include <Eigen/LU>

#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

constexpr const char* kEquilibriumContext = "FindEquilibrium";

// F(x, u) = [f(x, u); h(x) - r] into residual.
void Residual(const Plant& plant, const VectorConstRef& target, const Vector& x, const Vector& u,
              Vector& y, Vector& residual) {
  const Eigen::Index n = x.size();
  plant.Dynamics(0.0, x, u, residual.head(n));
  plant.Output(x, y);
  residual.tail(target.size()) = y - target;
}

}  // namespace

Equilibrium FindEquilibrium(const Plant& plant, const VectorConstRef& target,
                            const EquilibriumOptions& options) {
  const int n = plant.state_dimension();
  const int k = plant.input_dimension();
  const int p = plant.output_dimension();
  if (p != k || k < 1) {
    ThrowInvalidArgument(kEquilibriumContext, "plant output dimension p", std::to_string(p),
                         "equal to the input dimension k = " + std::to_string(k) + " >= 1");
  }
  RequireDimension(kEquilibriumContext, "target", target.size(), p);
  RequireFinite(kEquilibriumContext, "target", target);
  RequirePositive(kEquilibriumContext, "tolerance", options.tolerance);
  if (options.max_iterations < 1) {
    ThrowInvalidArgument(kEquilibriumContext, "max_iterations",
                         std::to_string(options.max_iterations), ">= 1");
  }
  Equilibrium point{Vector::Zero(n), Vector::Zero(k)};
  if (options.initial_x.size() > 0) {
    RequireDimension(kEquilibriumContext, "initial_x", options.initial_x.size(), n);
    RequireFinite(kEquilibriumContext, "initial_x", options.initial_x);
    point.x = options.initial_x;
  }
  if (options.initial_u.size() > 0) {
    RequireDimension(kEquilibriumContext, "initial_u", options.initial_u.size(), k);
    RequireFinite(kEquilibriumContext, "initial_u", options.initial_u);
    point.u = options.initial_u;
  }
  const double scale = std::max(1.0, target.lpNorm<Eigen::Infinity>());
  Vector y(p), residual(n + k), trial_residual(n + k), step(n + k);
  Matrix dfdx(n, n), dfdu(n, k), dhdx(p, n), newton(n + k, n + k);
  Residual(plant, target, point.x, point.u, y, residual);
  for (int iteration = 0; iteration <= options.max_iterations; ++iteration) {
    const double norm = residual.lpNorm<Eigen::Infinity>();
    if (norm <= options.tolerance * scale) return point;
    if (iteration == options.max_iterations) break;
    // Newton on [f; h - r] with Jacobian [[df/dx, df/du], [dh/dx, 0]].
    plant.DynamicsJacobians(0.0, point.x, point.u, dfdx, dfdu);
    plant.OutputJacobian(point.x, dhdx);
    newton.setZero();
    newton.topLeftCorner(n, n) = dfdx;
    newton.topRightCorner(n, k) = dfdu;
    newton.bottomLeftCorner(k, n) = dhdx;
    const Eigen::FullPivLU<Matrix> lu(newton);
    if (!lu.isInvertible()) {
      throw SolverError("newton-equilibrium", "SINGULAR_JACOBIAN", 0, 0.0, 0.0,
                        "FindEquilibrium: [[df/dx, df/du], [dh/dx, 0]] is singular at iteration " +
                            std::to_string(iteration));
    }
    step = lu.solve(residual);
    // Backtracking: halve the step while |F| does not decrease.
    double factor = 1.0;
    Vector x_trial = point.x;
    Vector u_trial = point.u;
    for (int halving = 0; halving < 30; ++halving) {
      x_trial = point.x - factor * step.head(n);
      u_trial = point.u - factor * step.tail(k);
      Residual(plant, target, x_trial, u_trial, y, trial_residual);
      if (trial_residual.allFinite() && trial_residual.lpNorm<Eigen::Infinity>() < norm) break;
      factor *= 0.5;
    }
    point.x = x_trial;
    point.u = u_trial;
    residual = trial_residual;
  }
  throw SolverError("newton-equilibrium", "NO_CONVERGENCE", 0, 0.0, 0.0,
                    "FindEquilibrium: |[f; h - r]|_inf = " +
                        FormatNumber(residual.lpNorm<Eigen::Infinity>()) + " after " +
                        std::to_string(options.max_iterations) + " Newton iterations");
}

}  // namespace lookahead
