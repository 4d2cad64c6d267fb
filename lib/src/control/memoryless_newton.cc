#include "lookahead/control/memoryless_newton.h"

#include "lookahead/core/validation.h"
#include "newton_direction_solver.h"

namespace lookahead {

std::vector<Vector> NewtonRaphsonIterates(const MemorylessPlant& plant, const VectorConstRef& r,
                                          const VectorConstRef& u0, int iterations,
                                          double min_reciprocal_condition) {
  constexpr const char* kContext = "NewtonRaphsonIterates";
  const int k = plant.dimension();
  RequireDimension(kContext, "r", r.size(), k);
  RequireDimension(kContext, "u0", u0.size(), k);
  RequireFinite(kContext, "r", r);
  RequireFinite(kContext, "u0", u0);
  if (iterations < 0) {
    ThrowInvalidArgument(kContext, "iterations", std::to_string(iterations), ">= 0");
  }
  RequireNonNegative(kContext, "min_reciprocal_condition", min_reciprocal_condition);
  internal::NewtonDirectionSolver solver(k, min_reciprocal_condition);
  Vector y(k);
  Vector error(k);
  Vector step(k);
  Matrix jacobian(k, k);
  std::vector<Vector> iterates;
  iterates.reserve(static_cast<std::size_t>(iterations) + 1);
  iterates.emplace_back(u0);
  for (int n = 1; n <= iterations; ++n) {
    const Vector& previous = iterates.back();
    // e_{n-1} = r - g(u_{n-1}); u_n = u_{n-1} + (dg/du(u_{n-1}))^{-1} e_{n-1}.
    plant.Evaluate(previous, y);
    error = r - y;
    plant.Jacobian(previous, jacobian);
    solver.Solve(static_cast<double>(n), jacobian, error, step);
    iterates.emplace_back(previous + step);
  }
  return iterates;
}

MemorylessNewtonFlow::MemorylessNewtonFlow(const MemorylessPlant& plant,
                                           const Reference& reference, GainSchedule gain,
                                           double min_reciprocal_condition)
    : plant_(plant), reference_(reference), gain_(gain) {
  constexpr const char* kContext = "MemorylessNewtonFlow";
  const int k = plant_.dimension();
  RequireDimension(kContext, "reference dimension", reference_.dimension(), k);
  RequireNonNegative(kContext, "min_reciprocal_condition", min_reciprocal_condition);
  output_.resize(k);
  reference_value_.resize(k);
  jacobian_.resize(k, k);
  solver_ = std::make_unique<internal::NewtonDirectionSolver>(k, min_reciprocal_condition);
}

MemorylessNewtonFlow::~MemorylessNewtonFlow() = default;

void MemorylessNewtonFlow::Dynamics(double t, const VectorConstRef& u,
                                    const VectorConstRef& /*input*/, VectorRef u_dot) const {
  plant_.Evaluate(u, output_);
  plant_.Jacobian(u, jacobian_);
  reference_.Value(t, reference_value_);
  // Eq. 9: u' = alpha (dg/du)^{-1} (r(t) - g(u)); reference_value_ becomes the error.
  reference_value_ -= output_;
  solver_->Solve(t, jacobian_, reference_value_, u_dot);
  u_dot *= gain_.Value(t);
}

}  // namespace lookahead
