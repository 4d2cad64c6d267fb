#pragma once
/// @file
/// The lookahead comparison: how accurate and how costly are g(u) = h(x(t + T)) and dg/du for
/// a list of integrator settings at one point (t, x, u) of any Plant, measured against a
/// reference (an integrator setting or a closed form supplied by the caller); observed orders
/// of convergence of the fixed-step schemes; agreement of the derivative methods. Rows and
/// their JSON / CSV shapes (reporting/lookahead_comparison_report.h) are those of the
/// integrator_comparison study (`work_precision`, `orders`, `sensitivity_agreement`).

#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "lookahead/core/types.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/integrators/integrator_statistics.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/systems/lti_plant.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// max_ij |value - reference| / max_ij |reference| (absolute when the reference is zero).
/// @throws std::invalid_argument when the shapes differ.
double RelativeMaxNormError(const MatrixConstRef& value, const MatrixConstRef& reference);
/// Symmetric: max_ij |a - b| / max(max_ij |a|, max_ij |b|) (absolute when both are zero).
/// @throws std::invalid_argument when the shapes differ.
double RelativeMaxNormDifference(const MatrixConstRef& a, const MatrixConstRef& b);

/// RelativeMaxNormDifference of g, dg/du and dg/dx of two predictions.
struct PredictionDifference {
  /// The relative max-norm difference of g.
  double g = 0.0;
  /// The relative max-norm difference of dg/du.
  double dg_du = 0.0;
  /// The relative max-norm difference of dg/dx.
  double dg_dx = 0.0;
  /// The largest of the three.
  double max() const;
};
/// @throws std::invalid_argument when the shapes differ.
PredictionDifference DifferenceOfPredictions(const Prediction& a, const Prediction& b);

/// g, dg/du and dg/dx of one Predictor call at (t, x, u) with horizon T (a copy).
/// @throws as Predictor (std::invalid_argument on a bad config or sizes, SolverError).
Prediction PredictOnce(const Plant& plant, double t, const VectorConstRef& x,
                       const VectorConstRef& u, double T, const IntegratorConfig& lookahead,
                       const std::string& derivative_method = "integrator");

/// One integrator setting of a comparison: a fixed-step scheme with a step count, or an
/// adaptive one with a tolerance.
struct ComparisonSetting {
  /// The integrator and its settings (step count or tolerances).
  IntegratorConfig config;
  std::optional<int> step_count;   ///< fixed-step schemes (required for them)
  std::optional<double> tolerance; ///< adaptive schemes: the rtol reported
  std::string label;               ///< "100 steps" / "tol=1e-08"
};
/// A fixed-step setting with `steps` steps, labelled "<steps> steps".
ComparisonSetting FixedStepSetting(const std::string& name, int steps);
/// An adaptive setting rtol = tolerance, atol = atol (default: the same), labelled
/// "tol=<tolerance>".
ComparisonSetting ToleranceSetting(const std::string& name, double tolerance,
                                   std::optional<double> atol = std::nullopt);
/// "rk4 1000 steps" / "cvodes-bdf 1e-10" (rtol in %.0e): the labels of the agreement table.
std::string ShortIntegratorLabel(const IntegratorConfig& config);

/// What the errors are measured against.
struct ComparisonReference {
  /// e.g. "closed form (PredictLti)" or "cvodes-bdf rtol=1e-12 atol=1e-14".
  std::string description;
  /// g, dg/du, dg/dx at (t, x, u) with horizon T. Called once at the comparison's horizon and
  /// once per agreement horizon. Required.
  std::function<Prediction(double t, const Vector& x, const Vector& u, double T)> predict;
  /// The reference's own uncertainty (relative max-norm) of g and of dg/du at the comparison's
  /// horizon, >= 0: an error must exceed reference_uncertainty_factor times it to enter an
  /// order fit. 0 for a closed form.
  double uncertainty_g = 0.0;
  /// The same for dg/du, >= 0.
  double uncertainty_dgdu = 0.0;
  /// When set, the reference's dg/du takes part in the agreement table under this label.
  std::optional<std::string> agreement_label;
};

/// The LTI closed form (PredictLti, block matrix exponential) as the reference; the plant is
/// copied. Not in the agreement table (the "analytic" method is the same closed form).
ComparisonReference LtiClosedFormReference(const LtiPlant& plant);
/// An integrator setting as the reference, in the agreement table as "reference (<short
/// label>)". @param plant referenced: must outlive the returned reference.
/// @param config the reference's integrator setting (tight tolerances or many steps).
ComparisonReference IntegratorReference(const Plant& plant, const IntegratorConfig& config);

/// One derivative method of the agreement table.
struct DerivativeMethodSetting {
  std::string label;               ///< e.g. "finite-difference (rk4 1000 steps)"
  std::string derivative_method;   ///< integrator | finite-difference | analytic
  IntegratorConfig lookahead;      ///< the lookahead integrator (ignored by analytic)
};
/// "<method> (<ShortIntegratorLabel>)", or "analytic".
DerivativeMethodSetting MakeDerivativeMethodSetting(const std::string& derivative_method,
                                                    const IntegratorConfig& lookahead);
/// integrator (rk4 1000 steps), integrator (cvodes-bdf 1e-10), finite-difference (rk4 1000
/// steps), and analytic when the plant is an LtiPlant.
std::vector<DerivativeMethodSetting> DefaultAgreementMethods(const Plant& plant);

/// Settings of CompareLookaheads. Defaults are the integrator_comparison study's.
struct LookaheadComparisonConfig {
  std::vector<ComparisonSetting> settings;  ///< required, non-empty
  /// Wall time per Predict call: the median over timing_batches batches (odd >= 1, or 0 for no
  /// timing: seconds_per_eval is NaN); a batch repeats the call until batch_seconds (>= 0) have
  /// passed and at least 3 times; one warm-up call first.
  int timing_batches = 5;
  /// The least wall time of a timing batch, s, >= 0.
  double batch_seconds = 0.020;
  /// Order fits: step counts N >= min_asymptotic_steps (>= 1) up to, excluding, the first
  /// error below max(round_off_floor, reference_uncertainty_factor * the reference's
  /// uncertainty) or not below the previous error.
  int min_asymptotic_steps = 10;
  /// Errors below this are round-off and end an order fit's range (relative).
  double round_off_floor = 1e4 * std::numeric_limits<double>::epsilon();
  /// An error must exceed this times the reference's uncertainty to enter an order fit.
  double reference_uncertainty_factor = 10.0;
  /// The agreement table: every pair of these methods (and the reference, when it has an
  /// agreement_label), at each horizon (> 0; empty: the comparison's horizon alone).
  std::vector<DerivativeMethodSetting> agreement_methods;
  /// The horizons T of the agreement table, each > 0 (empty: the comparison's horizon).
  std::vector<double> agreement_horizons;
  /// Called after each setting is measured (progress display); may be empty.
  std::function<void()> on_setting_measured;
};

/// @throws std::invalid_argument naming the field (settings, settings[i].step_count, ...).
void ValidateLookaheadComparisonConfig(const LookaheadComparisonConfig& config);

/// The point compared: the prediction from (t, x, u) over the horizon T.
struct LookaheadPoint {
  std::string problem = "problem";  ///< row identity in the tables
  /// The time the prediction starts at.
  double t = 0.0;
  /// The state, size n.
  Vector x;
  /// The held input, size k.
  Vector u;
  /// The horizon, > 0.
  double T = 1.0;
};

/// One setting's prediction, errors and cost (a `work_precision` row).
struct WorkPrecisionRow {
  /// The problem's name (LookaheadPoint::problem).
  std::string problem;
  /// The integrator setting measured.
  ComparisonSetting setting;
  Prediction prediction;        ///< g, dg/du, dg/dx of this setting
  double error_g = 0.0;         ///< relative max-norm errors against the reference
  /// The relative max-norm error of dg/du.
  double error_dgdu = 0.0;
  /// The relative max-norm error of dg/dx.
  double error_dgdx = 0.0;
  double seconds_per_eval = 0.0;  ///< wall time of Predict(g, dg/du) without dg/dx
  IntegratorStatistics statistics;  ///< of one Predict call with dg/dx
  /// The lookahead left the floating-point range (SolverError, or a non-finite g or dg/du):
  /// the errors and seconds_per_eval are NaN, `reason` says why; the comparison goes on.
  bool diverged = false;
  /// Why it diverged: the SolverError's message, or "the prediction is not finite"; empty when
  /// it did not.
  std::string reason;
};

/// The observed order of one fixed-step scheme and quantity (an `orders` row).
struct OrderRow {
  /// The problem's name (LookaheadPoint::problem).
  std::string problem;
  /// The fixed-step scheme's name (euler, rk4, odeint-rk4).
  std::string integrator;
  std::string quantity;            ///< "g" or "dg/du"
  int expected = 0;                ///< nominal order (euler 1, rk4 and odeint-rk4 4)
  std::optional<double> order;     ///< least-squares slope; empty with fewer than 2 points
  /// p of |e| ~ |C| h^p (1 + d h) over the same points (FitLeadingOrderWithNextTerm): the
  /// order with the first pre-asymptotic term taken out; empty with fewer than 4 points.
  std::optional<double> order_with_next_term;
  std::optional<double> next_term_coefficient;  ///< that fit's d, in 1 / seconds (h = T / N)
  std::vector<int> step_counts;    ///< the points used
  double floor = 0.0;              ///< errors below it were not used
};

/// Max relative difference of dg/du between two derivative methods (a `sensitivity_agreement`
/// row).
struct AgreementRow {
  /// The problem's name (LookaheadPoint::problem).
  std::string problem;
  /// The horizon compared at.
  double T = 0.0;
  /// The first method's label (DerivativeMethodSetting::label).
  std::string method_a;
  /// The second method's label.
  std::string method_b;
  /// RelativeMaxNormDifference of their dg/du.
  double difference = 0.0;
};

/// Everything CompareLookaheads returns.
struct LookaheadComparison {
  Prediction reference;                     ///< at the comparison's horizon
  std::vector<WorkPrecisionRow> work_precision;  ///< in the order of config.settings
  std::vector<OrderRow> orders;             ///< per fixed-step scheme (first appearance), g then dg/du
  std::vector<AgreementRow> agreement;      ///< per horizon, every pair in list order
};

/// Nominal order of a fixed-step scheme: euler 1, rk4 and odeint-rk4 4.
/// @throws std::invalid_argument for another name.
int NominalOrder(const std::string& fixed_step_name);

/// The fit of OrderRow over work-precision rows of one fixed-step scheme, in increasing step
/// count (see LookaheadComparisonConfig for the rule; an error that is not finite and > 0 ends
/// the range too): FitLogLogLine of the errors against h = T / N, and
/// FitLeadingOrderWithNextTerm over the same points. A diverged row drops the points of
/// coarser steps (they are not in the asymptotic range either).
/// @param floor the error floor used. @throws std::invalid_argument on a row without step count.
/// @param rows the work-precision rows of one fixed-step scheme, each with a step count.
/// @param T the horizon, for the steps h = T / N.
/// @param sensitivity fit the errors of dg/du (true) or of g (false).
/// @param min_asymptotic_steps the least step count N used.
OrderRow FitObservedOrder(const std::vector<const WorkPrecisionRow*>& rows, double T,
                          bool sensitivity, int min_asymptotic_steps, double floor);

/// Runs the comparison at `point` for every setting of `config` against `reference`. Polls the
/// interruption check installed on the calling thread before each setting, timing repetition
/// and agreement method (interruption.h). A setting whose lookahead goes non-finite is a
/// diverged row (WorkPrecisionRow::diverged).
/// @throws std::invalid_argument naming the field on a bad config, point (x, u sizes, T) or
///   reference; SolverError when the reference or an agreement method fails; InterruptedError
///   when the installed interruption check asks to stop.
LookaheadComparison CompareLookaheads(const Plant& plant, const LookaheadPoint& point,
                                      const ComparisonReference& reference,
                                      const LookaheadComparisonConfig& config);

}  // namespace lookahead
