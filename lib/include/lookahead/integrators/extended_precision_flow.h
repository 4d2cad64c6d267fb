#pragma once
/// @file
/// The extended-precision flow behind reference-mp: one controlled Fehlberg 7(8) run of
/// x' = f(t, x, u) with the chosen sensitivities in cpp_bin_float_50, and the pair of runs
/// (result and check) the integrator makes. For tests and for code that needs the values before
/// they are rounded to double.
///
/// A heavy header (Boost.Multiprecision): include it only in .cc files that compute in
/// extended precision.

#include "lookahead/core/extended_precision.h"
#include "lookahead/integrators/integrator_statistics.h"
#include "lookahead/integrators/reference_mp_integrator.h"
#include "lookahead/systems/extended_precision_model.h"

namespace lookahead {

/// Which sensitivities a run carries: none, dx/du alone, or dx/dx0 and dx/du.
enum class FlowSensitivities { kNone, kInputOnly, kFull };

/// The state and sensitivities at t1 of one run (dx_dx0, dx_du empty when not carried) and its
/// counters (calls = 1).
struct ExtendedPrecisionFlow {
  /// x(t1), n entries.
  ExtendedVector x;
  /// dx(t1)/dx(t0), n x n (empty unless kFull).
  ExtendedMatrix dx_dx0;
  /// dx(t1)/du, n x k (empty for kNone).
  ExtendedMatrix dx_du;
  /// The run's work: steps, rejected steps, evaluations (calls = 1).
  IntegratorStatistics statistics;
};

/// One run from t0 to t1 > t0 at options.rtol, options.atol (check_factor is not used): the
/// starting step by the rule of Hairer, Norsett and Wanner (I, II.4) for order 8, then
/// controlled steps, the last one clipped onto t1.
/// @throws SolverError (scheme reference-mp) MAX_STEPS_EXCEEDED, STEP_SIZE_UNDERFLOW,
///   NON_FINITE_STATE.
ExtendedPrecisionFlow IntegrateExtendedPrecision(const ExtendedPrecisionModel& model,
                                                 const ExtendedReal& t0, const ExtendedReal& t1,
                                                 const ExtendedVector& x0,
                                                 const ExtendedVector& u,
                                                 FlowSensitivities sensitivities,
                                                 const ReferenceMpIntegrator::Options& options);

/// What one reference-mp Advance computes: the result at rtol, atol, the check at check_factor
/// times both, and the relative max-norm difference of (x, dx/dx0, dx/du) between them.
struct ReferenceMpRuns {
  /// The run at rtol, atol: the values returned.
  ExtendedPrecisionFlow result;
  /// The run at check_factor times rtol and atol.
  ExtendedPrecisionFlow check;
  /// Max-norm of result minus check over (x, dx/dx0, dx/du), relative to the result's; the error
  /// estimate.
  double relative_difference = 0.0;
};

/// Both runs. @throws as IntegrateExtendedPrecision.
ReferenceMpRuns AdvanceReferenceMp(const ExtendedPrecisionModel& model, const ExtendedReal& t0,
                                   const ExtendedReal& t1, const ExtendedVector& x0,
                                   const ExtendedVector& u, FlowSensitivities sensitivities,
                                   const ReferenceMpIntegrator::Options& options);

}  // namespace lookahead
