#pragma once
/// @file
/// Tolerance proportionality of adaptive lookaheads: the error of g and of dg/du against the
/// tolerance (rtol, atol = atol_ratio rtol) for each integrator, with the sensitivities under
/// error control and without, against a reference prediction; and the log-log slope of error
/// against rtol (1 for an integrator whose error is proportional to its tolerance). The
/// `tolerance_proportionality` rows of integrator_comparison.

#include <optional>
#include <string>
#include <vector>

#include "lookahead/analysis/lookahead_comparison.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// What to measure. Defaults: CVODES BDF and Adams at rtol 1e-4 ... 1e-12, atol = rtol.
struct ToleranceProportionalitySpec {
  std::vector<std::string> integrators{"cvodes-bdf", "cvodes-adams"};  ///< adaptive names
  std::vector<double> rtols{1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};  ///< > 0
  double atol_ratio = 1.0;  ///< > 0
};

/// One prediction: its setting and its relative max-norm errors against the reference.
struct ToleranceRow {
  /// The problem's name (LookaheadPoint::problem).
  std::string problem;
  /// The adaptive integrator's name.
  std::string integrator;
  /// The sensitivities were under error control.
  bool sensitivity_error_control = true;
  /// The relative tolerance, > 0.
  double rtol = 0.0;
  /// The absolute tolerance, atol_ratio rtol.
  double atol = 0.0;
  /// The relative max-norm error of g.
  double error_g = 0.0;
  /// The relative max-norm error of dg/du.
  double error_dgdu = 0.0;
  IntegratorStatistics statistics;  ///< of the one Predict call (g, dg/du, dg/dx)
};

/// The slope of log error against log rtol over one integrator, error control and quantity
/// ("g" or "dg/du"); empty with fewer than 2 positive errors.
struct ToleranceFit {
  /// The problem's name (LookaheadPoint::problem).
  std::string problem;
  /// The adaptive integrator's name.
  std::string integrator;
  /// The sensitivities were under error control.
  bool sensitivity_error_control = true;
  /// "g" or "dg/du".
  std::string quantity;
  /// The least-squares slope of log error against log rtol.
  std::optional<double> slope;
  /// The rows the fit used (positive errors).
  int points = 0;
};

/// Everything MeasureToleranceProportionality returns.
struct ToleranceProportionality {
  std::vector<ToleranceRow> rows;  ///< per integrator, error control (true, false), rtol
  std::vector<ToleranceFit> fits;  ///< per integrator, error control, g then dg/du
};

/// @throws std::invalid_argument naming the field (integrators[i] not adaptive, rtols[i] or
///   atol_ratio <= 0, empty lists, the point's sizes); SolverError when an integrator fails.
ToleranceProportionality MeasureToleranceProportionality(const Plant& plant,
                                                         const LookaheadPoint& point,
                                                         const Prediction& reference,
                                                         const ToleranceProportionalitySpec& spec);

}  // namespace lookahead
