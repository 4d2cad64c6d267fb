#pragma once
/// @file
/// The Newton-Raphson regulators for memoryless plants y = g(u) (paper Sec. II.A): the discrete
/// variable-gain integrator (Eqs. 1-2) and the continuous flow (Eqs. 4, 9).

#include <memory>
#include <vector>

#include "lookahead/control/gain_schedule.h"
#include "lookahead/control/reference.h"
#include "lookahead/core/types.h"
#include "lookahead/systems/memoryless_plant.h"
#include "lookahead/systems/ode_system.h"

namespace lookahead {

namespace internal {
class NewtonDirectionSolver;
}  // namespace internal

/// The discrete variable-gain integrator u_n = u_{n-1} + A_n e_{n-1}, e_{n-1} = r - g(u_{n-1}),
/// with the gain A_n = (dg/du(u_{n-1}))^{-1}: Newton-Raphson on g(u) = r. (Eq. 2 as printed
/// multiplies the inverse Jacobian by e_{n-1} inside A_n as well; with the gain alone the
/// recursion is the Newton-Raphson method the paper names, which is what is implemented.)
/// @param iterations the number N >= 0 of updates.
/// @return u_0, u_1, ..., u_N (N + 1 vectors).
/// @throws std::invalid_argument on sizes of r or u0 other than k, non-finite entries,
///   iterations < 0; SingularJacobianError (time = the iteration index n) when dg/du(u_{n-1})
///   has reciprocal condition below min_reciprocal_condition.
/// @param plant g and dg/du.
/// @param r the target r, size k.
/// @param u0 the start u_0, size k.
/// @param min_reciprocal_condition the least reciprocal condition number of dg/du accepted, >= 0.
std::vector<Vector> NewtonRaphsonIterates(const MemorylessPlant& plant, const VectorConstRef& r,
                                          const VectorConstRef& u0, int iterations,
                                          double min_reciprocal_condition = 1e-12);

/// The continuous Newton-Raphson flow u' = alpha(t) (dg/du(u))^{-1} (r(t) - g(u)) (Eq. 9; Eq. 4
/// at alpha = 1) as an OdeSystem with state u (size k) and input dimension 0, so any loop
/// integrator can integrate it. Along it e = r - y obeys e' = r' - alpha e, whence
/// Proposition 1: limsup |r - y| <= sup |r'| / alpha.
///
/// Holds scratch (mutable), so Dynamics is not thread-safe, unlike the OdeSystem default.
class MemorylessNewtonFlow final : public OdeSystem {
 public:
  /// @param plant, reference referenced: must outlive the flow.
  /// @throws std::invalid_argument when the dimensions differ or min_reciprocal_condition < 0.
  /// @param gain alpha(t) (constant 1 by default).
  /// @param min_reciprocal_condition the least reciprocal condition number of dg/du accepted, >= 0
  /// (SingularJacobianError below it).
  MemorylessNewtonFlow(const MemorylessPlant& plant, const Reference& reference,
                       GainSchedule gain = {}, double min_reciprocal_condition = 1e-12);
  ~MemorylessNewtonFlow() override;
  MemorylessNewtonFlow(const MemorylessNewtonFlow&) = delete;
  MemorylessNewtonFlow& operator=(const MemorylessNewtonFlow&) = delete;

  int state_dimension() const override { return plant_.dimension(); }
  int input_dimension() const override { return 0; }
  /// u_dot = alpha(t) (dg/du(u))^{-1} (r(t) - g(u)); the input (size 0) is ignored.
  /// @throws SingularJacobianError when dg/du(u) is singular to the threshold.
  void Dynamics(double t, const VectorConstRef& u, const VectorConstRef& input,
                VectorRef u_dot) const override;

 private:
  const MemorylessPlant& plant_;
  const Reference& reference_;
  GainSchedule gain_;
  mutable Vector output_;     // k
  mutable Vector reference_value_;  // k
  mutable Matrix jacobian_;   // k x k
  std::unique_ptr<internal::NewtonDirectionSolver> solver_;
};

}  // namespace lookahead
