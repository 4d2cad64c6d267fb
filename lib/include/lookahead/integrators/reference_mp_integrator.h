#pragma once
/// @file
/// The reference integrator `reference-mp`: Boost.Odeint's runge_kutta_fehlberg78 (Fehlberg
/// 7(8), 13 stages, error estimate of order 7) under step-size control, on Boost.Multiprecision's
/// cpp_bin_float_50 (50 digits), integrating the state and the sensitivities dx/dx0 and dx/du
/// together (the augmented variational system). Every Advance runs twice: at rtol, atol (the
/// result) and at check_factor times both (the check); the difference of the two, rounded to
/// double, is the result's error estimate (statistics().error_estimate, last_difference()).
///
/// The system must provide its model in extended precision
/// (OdeSystem::extended_precision_model(): InvertedPendulumPlant, LtiPlant, an ExpressionPlant
/// of lookahead::expression, a FixedSizePlant that returns MakeFixedSizeExtendedPrecisionModel);
/// a system written for double only is refused by name (std::invalid_argument). Results are
/// rounded to double on return; the extended-precision values are available from
/// AdvanceReferenceMp (integrators/extended_precision_flow.h). For a reference use
/// rtol = atol <= 1e-26 (the check's difference is then about 1e-24 or below); cost grows like
/// tolerance^(-1/8).

#include "lookahead/integrators/integrator.h"

namespace lookahead {

/// The 50-digit Fehlberg 7(8) reference integrator `reference-mp`, checked against a looser run on
/// every call (see the file's description).
class ReferenceMpIntegrator final : public Integrator {
 public:
  /// The settings of reference-mp; each is checked by the constructor.
  struct Options {
    double rtol = 1e-30;  ///< > 0, relative tolerance of the result
    double atol = 1e-30;  ///< > 0, absolute tolerance of the result
    long max_steps = 1000000;  ///< accepted plus rejected steps per run, >= 1
    bool sensitivity_error_control = true;  ///< sensitivities in the error norm
    double check_factor = 100.0;  ///< > 1: the check run's tolerances are this times looser
  };

  /// The result minus the check run of the last Advance call, computed in extended precision
  /// and rounded to double: x (n), dx/dx0 (n x n) and dx/du (n x k), the sensitivities empty
  /// when the call did not ask for them.
  struct Difference {
    /// The difference in x(t1), n entries.
    Vector x;
    /// The difference in dx(t1)/dx(t0), n x n (empty when not asked for).
    Matrix dx_dx0;
    /// The difference in dx(t1)/du, n x k (empty when not asked for).
    Matrix dx_du;
  };

  /// @throws std::invalid_argument on rtol, atol <= 0, max_steps < 1 or check_factor <= 1.
  explicit ReferenceMpIntegrator(const Options& options);

  std::unique_ptr<Integrator> Clone() const override;
  bool is_fixed_step() const override { return false; }
  /// The settings it was created with.
  const Options& options() const { return options_; }
  /// The result minus the check of the last Advance call (its error, rounded to double).
  const Difference& last_difference() const { return difference_; }

 protected:
  void DoAdvance(const OdeSystem& system, double t0, double t1, const VectorConstRef& u,
                 VectorRef x) override;
  void DoAdvanceWithSensitivities(const OdeSystem& system, double t0, double t1,
                                  const VectorConstRef& u, VectorRef x, MatrixRef dx_dx0,
                                  MatrixRef dx_du) override;
  void DoAdvanceWithInputSensitivity(const OdeSystem& system, double t0, double t1,
                                     const VectorConstRef& u, VectorRef x,
                                     MatrixRef dx_du) override;

 private:
  Options options_;
  Difference difference_;
};

}  // namespace lookahead
