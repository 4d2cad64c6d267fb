#pragma once
/// @file
/// The one integrator interface: advance x' = f(t, x, u) with u held over [t0, t1], optionally
/// with the sensitivities dx(t1)/dx(t0) and dx(t1)/du. Serves both the lookahead (g and dg/du)
/// and the closed loop.

#include <memory>
#include <string>
#include <utility>

#include "lookahead/core/types.h"
#include "lookahead/integrators/integrator_statistics.h"
#include "lookahead/systems/ode_system.h"

namespace lookahead {

/// Non-virtual public face that validates arguments and counts; schemes implement the
/// protected hooks. An integrator owns scratch sized for the last system it advanced and
/// resizes it when a system of another size arrives, so it is not thread-safe: use one
/// integrator per thread (Clone()).
class Integrator {
 public:
  virtual ~Integrator() = default;
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// The name it was created with, e.g. "rk4" or "cvodes-bdf".
  const std::string& name() const { return name_; }

  /// Advances x (size n, in and out) from t0 to t1 >= t0 with the input u (size k) held.
  /// Lands on t1 exactly; t1 == t0 leaves x unchanged.
  /// @throws std::invalid_argument on sizes that do not match the system, non-finite t0, t1,
  ///   x or u, or t1 < t0.
  /// @throws SolverError when an adaptive scheme fails, and from every scheme with flag name
  ///   NON_FINITE_STATE when the state at t1 is not finite.
  void Advance(const OdeSystem& system, double t0, double t1, const VectorConstRef& u,
               VectorRef x);

  /// As Advance, and also writes dx_dx0 = dx(t1)/dx(t0) (n x n) and dx_du = dx(t1)/du (n x k).
  /// Fixed-step schemes return the exact derivative of their discrete map; adaptive schemes
  /// integrate the variational equation S' = df/dx S (+ df/du) alongside x.
  /// @throws as Advance, and std::invalid_argument when dx_dx0 or dx_du has the wrong shape.
  void AdvanceWithSensitivities(const OdeSystem& system, double t0, double t1,
                                const VectorConstRef& u, VectorRef x, MatrixRef dx_dx0,
                                MatrixRef dx_du);

  /// As AdvanceWithSensitivities without dx/dx0: writes dx_du = dx(t1)/du (n x k) only, all a
  /// lookahead needs when dg/dx is not asked for. The fixed-step schemes then carry n x k
  /// sensitivities instead of n x (n + k); others may compute dx/dx0 and drop it.
  /// @throws as Advance, and std::invalid_argument when dx_du has the wrong shape.
  void AdvanceWithInputSensitivity(const OdeSystem& system, double t0, double t1,
                                   const VectorConstRef& u, VectorRef x, MatrixRef dx_du);

  /// Counters accumulated since construction or the last ResetStatistics().
  const IntegratorStatistics& statistics() const { return statistics_; }
  /// Sets every counter of statistics() back to zero.
  void ResetStatistics() { statistics_ = IntegratorStatistics{}; }

  /// A fresh integrator with the same settings (own scratch, zero statistics).
  virtual std::unique_ptr<Integrator> Clone() const = 0;

  /// True for fixed-step schemes (euler, rk4, odeint-rk4).
  virtual bool is_fixed_step() const = 0;

 protected:
  /// For a scheme: name is the one name() returns, e.g. "rk4".
  explicit Integrator(std::string name) : name_(std::move(name)) {}
  /// Move-only schemes (e.g. CvodesIntegrator) move the name and the counters along; protected
  /// so that an Integrator is never moved out of a derived object (slicing).
  Integrator(Integrator&&) noexcept = default;
  /// Moves the name and the counters, as the move constructor.
  Integrator& operator=(Integrator&&) noexcept = default;

  /// Hooks called with validated arguments and t1 > t0.
  virtual void DoAdvance(const OdeSystem& system, double t0, double t1, const VectorConstRef& u,
                         VectorRef x) = 0;
  /// AdvanceWithSensitivities' hook: x, dx_dx0 (n x n) and dx_du (n x k) at t1, with validated
  /// arguments and t1 > t0.
  virtual void DoAdvanceWithSensitivities(const OdeSystem& system, double t0, double t1,
                                          const VectorConstRef& u, VectorRef x,
                                          MatrixRef dx_dx0, MatrixRef dx_du) = 0;
  /// Default: DoAdvanceWithSensitivities, dx/dx0 into scratch that is sized on first use.
  virtual void DoAdvanceWithInputSensitivity(const OdeSystem& system, double t0, double t1,
                                             const VectorConstRef& u, VectorRef x,
                                             MatrixRef dx_du);

  /// The counters, for a scheme to add its work to (calls, steps, evaluations).
  IntegratorStatistics& mutable_statistics() { return statistics_; }

 private:
  void Validate(const OdeSystem& system, double t0, double t1, const VectorConstRef& u,
                const VectorRef& x) const;

  std::string name_;
  IntegratorStatistics statistics_;
  Matrix dx_dx0_scratch_;  // for the default DoAdvanceWithInputSensitivity
};

}  // namespace lookahead
