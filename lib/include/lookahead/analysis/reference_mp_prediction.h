#pragma once
/// @file
/// The reference-mp lookahead as the reference of a comparison: g = h(x(t + T)), dg/du and
/// dg/dx from the extended-precision integrator, each with its own uncertainty, the relative
/// max-norm of the difference between reference-mp's result and its check run (100 times
/// looser tolerances), propagated through dh/dx. The results are rounded to double (relative
/// 1.1e-16); the uncertainty is that of the extended-precision values before the rounding.

#include <string>
#include <vector>

#include "lookahead/analysis/lookahead_comparison.h"
#include "lookahead/integrators/integrator_statistics.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// A reference-mp prediction and its uncertainties (relative max-norm, >= 0).
struct ReferenceMpPrediction {
  /// g, dg/du and dg/dx of the result run, rounded to double.
  Prediction prediction;
  /// The result-minus-check difference of g (dh/dx times that of x), relative max-norm.
  double uncertainty_g = 0.0;
  /// The same for dg/du.
  double uncertainty_dgdu = 0.0;
  /// The same for dg/dx.
  double uncertainty_dgdx = 0.0;
  IntegratorStatistics statistics;  ///< of both runs
};

/// reference-mp at rtol = atol = tolerance from (t, x, u) over the horizon T.
/// @throws std::invalid_argument on a plant without an extended-precision model (named), bad
///   sizes, T <= 0 or tolerance <= 0; SolverError when a run fails.
ReferenceMpPrediction PredictWithReferenceMp(const Plant& plant, double t,
                                             const VectorConstRef& x, const VectorConstRef& u,
                                             double T, double tolerance);

/// "reference-mp 1e-26" (tolerance in %.0e).
std::string ReferenceMpLabel(double tolerance);

/// reference-mp predictions from one (t, x, u) at several horizons, kept for reuse.
struct ReferenceMpHorizons {
  /// rtol = atol of every prediction, > 0.
  double tolerance = 0.0;
  /// The horizons T, each > 0.
  std::vector<double> horizons;
  std::vector<ReferenceMpPrediction> predictions;  ///< one per horizon
};

/// PredictWithReferenceMp at each horizon. @throws as PredictWithReferenceMp.
ReferenceMpHorizons PredictWithReferenceMpAt(const Plant& plant, double t,
                                             const VectorConstRef& x, const VectorConstRef& u,
                                             const std::vector<double>& horizons,
                                             double tolerance);

/// reference-mp as a ComparisonReference at `point`: its uncertainties those at point.T, in the
/// agreement table as "reference (reference-mp <tolerance>)". The predictions of `known` (made
/// from point.t, point.x, point.u) are reused when asked for again; any other is computed.
/// @param plant referenced: must outlive the returned reference.
/// @throws as PredictWithReferenceMp.
/// @param point the point compared (t, x, u and the horizon T).
/// @param known predictions already made from point's (t, x, u), reused.
ComparisonReference ReferenceMpReference(const Plant& plant, const LookaheadPoint& point,
                                         const ReferenceMpHorizons& known);

}  // namespace lookahead
