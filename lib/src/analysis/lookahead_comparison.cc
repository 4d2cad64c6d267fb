#include "lookahead/analysis/lookahead_comparison.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "lookahead/analysis/leading_order_fit.h"
#include "lookahead/analysis/line_fit.h"
#include "lookahead/analysis/lti_closed_form.h"
#include "lookahead/core/errors.h"
#include "lookahead/core/interruption.h"
#include "lookahead/core/validation.h"
#include "lookahead/integrators/integrator_registry.h"
#include "lookahead/prediction/derivative_method.h"
#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead {

namespace {

constexpr char kComparisonContext[] = "LookaheadComparisonConfig";
constexpr char kCompareLookaheads[] = "CompareLookaheads";
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

void RequireSameShape(const char* context, const MatrixConstRef& a, const MatrixConstRef& b) {
  RequireShape(context, "second matrix", b, a.rows(), a.cols());
}

// Median over `batches` batches of the wall time per Predict call (g and dg/du); a batch repeats
// the call until batch_seconds have passed and at least 3 times. One warm-up call first.
double SecondsPerEvaluation(Predictor& predictor, const LookaheadPoint& point, int batches,
                            double batch_seconds) {
  if (batches == 0) return kNan;
  using Clock = std::chrono::steady_clock;
  predictor.Predict(point.t, point.x, point.u, false);
  std::vector<double> per_call;
  for (int batch = 0; batch < batches; ++batch) {
    const auto start = Clock::now();
    long reps = 0;
    double elapsed = 0.0;
    do {
      PollInterruption(kCompareLookaheads);
      predictor.Predict(point.t, point.x, point.u, false);
      ++reps;
      elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    } while (reps < 3 || elapsed < batch_seconds);
    per_call.push_back(elapsed / static_cast<double>(reps));
  }
  std::sort(per_call.begin(), per_call.end());
  return per_call[per_call.size() / 2];
}

// A setting whose lookahead left the floating-point range (a coarse step on a long horizon):
// its errors and cost are NaN, the comparison goes on.
WorkPrecisionRow DivergedRow(WorkPrecisionRow row, const Predictor& predictor,
                             const std::string& reason) {
  row.diverged = true;
  row.reason = reason;
  row.statistics = predictor.lookahead_statistics();
  row.error_g = row.error_dgdu = row.error_dgdx = row.seconds_per_eval = kNan;
  return row;
}

WorkPrecisionRow Measure(const Plant& plant, const LookaheadPoint& point,
                         const Prediction& reference, const ComparisonSetting& setting,
                         const LookaheadComparisonConfig& config) {
  PredictorConfig predictor_config;
  predictor_config.horizon = point.T;
  predictor_config.lookahead = setting.config;
  Predictor predictor(plant, predictor_config);
  WorkPrecisionRow row;
  row.problem = point.problem;
  row.setting = setting;
  predictor.ResetLookaheadStatistics();
  try {
    row.prediction = predictor.Predict(point.t, point.x, point.u, true);
  } catch (const SolverError& error) {
    return DivergedRow(std::move(row), predictor, error.what());
  }
  row.statistics = predictor.lookahead_statistics();
  if (!row.prediction.g.allFinite() || !row.prediction.dg_du.allFinite()) {
    return DivergedRow(std::move(row), predictor, "the prediction is not finite");
  }
  row.error_g = RelativeMaxNormError(row.prediction.g, reference.g);
  row.error_dgdu = RelativeMaxNormError(row.prediction.dg_du, reference.dg_du);
  row.error_dgdx = RelativeMaxNormError(row.prediction.dg_dx, reference.dg_dx);
  row.seconds_per_eval =
      SecondsPerEvaluation(predictor, point, config.timing_batches, config.batch_seconds);
  return row;
}

// The fixed-step scheme names of the settings, in order of first appearance.
std::vector<std::string> FixedStepNames(const std::vector<ComparisonSetting>& settings) {
  std::vector<std::string> names;
  for (const ComparisonSetting& s : settings) {
    if (IsFixedStepIntegratorName(s.config.name) &&
        std::find(names.begin(), names.end(), s.config.name) == names.end()) {
      names.push_back(s.config.name);
    }
  }
  return names;
}

std::vector<OrderRow> FitOrders(const std::vector<WorkPrecisionRow>& rows,
                                const LookaheadPoint& point,
                                const ComparisonReference& reference,
                                const LookaheadComparisonConfig& config) {
  std::vector<OrderRow> orders;
  std::vector<ComparisonSetting> settings;
  for (const WorkPrecisionRow& row : rows) settings.push_back(row.setting);
  for (const std::string& name : FixedStepNames(settings)) {
    std::vector<const WorkPrecisionRow*> selected;
    for (const WorkPrecisionRow& row : rows) {
      if (row.setting.config.name == name) selected.push_back(&row);
    }
    for (bool sensitivity : {false, true}) {
      const double uncertainty = sensitivity ? reference.uncertainty_dgdu : reference.uncertainty_g;
      const double floor =
          std::max(config.round_off_floor, config.reference_uncertainty_factor * uncertainty);
      OrderRow fit =
          FitObservedOrder(selected, point.T, sensitivity, config.min_asymptotic_steps, floor);
      fit.problem = point.problem;
      orders.push_back(std::move(fit));
    }
  }
  return orders;
}

std::vector<AgreementRow> Agreement(const Plant& plant, const LookaheadPoint& point,
                                    const ComparisonReference& reference,
                                    const LookaheadComparisonConfig& config) {
  std::vector<double> horizons = config.agreement_horizons;
  if (horizons.empty()) horizons = {point.T};
  std::vector<AgreementRow> rows;
  for (double T : horizons) {
    std::vector<std::pair<std::string, Matrix>> methods;
    for (const DerivativeMethodSetting& m : config.agreement_methods) {
      PollInterruption(kCompareLookaheads);
      methods.emplace_back(m.label, PredictOnce(plant, point.t, point.x, point.u, T, m.lookahead,
                                                m.derivative_method)
                                        .dg_du);
    }
    if (reference.agreement_label) {
      methods.emplace_back(*reference.agreement_label,
                           reference.predict(point.t, point.x, point.u, T).dg_du);
    }
    for (std::size_t i = 0; i < methods.size(); ++i) {
      for (std::size_t j = i + 1; j < methods.size(); ++j) {
        rows.push_back({point.problem, T, methods[i].first, methods[j].first,
                        RelativeMaxNormDifference(methods[i].second, methods[j].second)});
      }
    }
  }
  return rows;
}

// ValidateIntegratorConfig, its message prefixed with the field that holds the config.
void ValidateIntegratorConfigAt(const std::string& field, const IntegratorConfig& config) {
  try {
    ValidateIntegratorConfig(config);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string(kComparisonContext) + " " + field + ": " +
                                error.what());
  }
}

void ParseDerivativeMethodAt(const std::string& field, const std::string& name) {
  try {
    ParseDerivativeMethod(name);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string(kComparisonContext) + " " + field + ": " +
                                error.what());
  }
}

void ValidatePoint(const Plant& plant, const LookaheadPoint& point) {
  constexpr char kPoint[] = "LookaheadPoint";
  RequireFinite(kPoint, "t", point.t);
  RequirePositive(kPoint, "T", point.T);
  RequireDimension(kPoint, "x", point.x.size(), plant.state_dimension());
  RequireDimension(kPoint, "u", point.u.size(), plant.input_dimension());
  RequireFinite(kPoint, "x", point.x);
  RequireFinite(kPoint, "u", point.u);
}

void ValidateReference(const ComparisonReference& reference) {
  constexpr char kReference[] = "ComparisonReference";
  if (!reference.predict) ThrowInvalidArgument(kReference, "predict", "empty", "a callable");
  RequireNonNegative(kReference, "uncertainty_g", reference.uncertainty_g);
  RequireNonNegative(kReference, "uncertainty_dgdu", reference.uncertainty_dgdu);
}

}  // namespace

double RelativeMaxNormError(const MatrixConstRef& value, const MatrixConstRef& reference) {
  RequireSameShape("RelativeMaxNormError", reference, value);
  const double scale = reference.cwiseAbs().maxCoeff();
  const double difference = (value - reference).cwiseAbs().maxCoeff();
  return scale > 0.0 ? difference / scale : difference;
}

double RelativeMaxNormDifference(const MatrixConstRef& a, const MatrixConstRef& b) {
  RequireSameShape("RelativeMaxNormDifference", a, b);
  const double scale = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
  const double difference = (a - b).cwiseAbs().maxCoeff();
  return scale > 0.0 ? difference / scale : difference;
}

double PredictionDifference::max() const { return std::max({g, dg_du, dg_dx}); }

PredictionDifference DifferenceOfPredictions(const Prediction& a, const Prediction& b) {
  return {RelativeMaxNormDifference(a.g, b.g), RelativeMaxNormDifference(a.dg_du, b.dg_du),
          RelativeMaxNormDifference(a.dg_dx, b.dg_dx)};
}

Prediction PredictOnce(const Plant& plant, double t, const VectorConstRef& x,
                       const VectorConstRef& u, double T, const IntegratorConfig& lookahead,
                       const std::string& derivative_method) {
  PredictorConfig config;
  config.horizon = T;
  config.lookahead = lookahead;
  config.derivative_method = derivative_method;
  Predictor predictor(plant, config);
  return predictor.Predict(t, x, u, true);
}

ComparisonSetting FixedStepSetting(const std::string& name, int steps) {
  IntegratorConfig config;
  config.name = name;
  config.step_count = steps;
  return {config, steps, std::nullopt, std::to_string(steps) + " steps"};
}

ComparisonSetting ToleranceSetting(const std::string& name, double tolerance,
                                   std::optional<double> atol) {
  IntegratorConfig config;
  config.name = name;
  config.rtol = tolerance;
  config.atol = atol.value_or(tolerance);
  return {config, std::nullopt, tolerance, "tol=" + FormatNumber(tolerance)};
}

std::string ShortIntegratorLabel(const IntegratorConfig& config) {
  if (IsFixedStepIntegratorName(config.name)) {
    if (config.step_size) return config.name + " h=" + FormatNumber(*config.step_size);
    return config.name + " " + std::to_string(config.step_count.value_or(100)) + " steps";
  }
  char tolerance[32];
  std::snprintf(tolerance, sizeof tolerance, "%.0e", config.rtol);
  return config.name + " " + tolerance;
}

ComparisonReference LtiClosedFormReference(const LtiPlant& plant) {
  ComparisonReference reference;
  reference.description = "closed form (PredictLti)";
  reference.predict = [plant](double /*t*/, const Vector& x, const Vector& u, double T) {
    const LtiPrediction exact = PredictLti(plant, x, u, T);
    return Prediction{exact.g, exact.dg_du, exact.dg_dx};
  };
  return reference;
}

ComparisonReference IntegratorReference(const Plant& plant, const IntegratorConfig& config) {
  ValidateIntegratorConfig(config);
  ComparisonReference reference;
  reference.description = DescribeIntegrator(config);
  reference.predict = [&plant, config](double t, const Vector& x, const Vector& u, double T) {
    return PredictOnce(plant, t, x, u, T, config);
  };
  reference.agreement_label = "reference (" + ShortIntegratorLabel(config) + ")";
  return reference;
}

DerivativeMethodSetting MakeDerivativeMethodSetting(const std::string& derivative_method,
                                                    const IntegratorConfig& lookahead) {
  if (derivative_method == "analytic") return {"analytic", derivative_method, lookahead};
  return {derivative_method + " (" + ShortIntegratorLabel(lookahead) + ")", derivative_method,
          lookahead};
}

std::vector<DerivativeMethodSetting> DefaultAgreementMethods(const Plant& plant) {
  const IntegratorConfig rk4 = FixedStepSetting("rk4", 1000).config;
  const IntegratorConfig bdf = ToleranceSetting("cvodes-bdf", 1e-10).config;
  std::vector<DerivativeMethodSetting> methods{
      MakeDerivativeMethodSetting("integrator", rk4),
      MakeDerivativeMethodSetting("integrator", bdf),
      MakeDerivativeMethodSetting("finite-difference", rk4)};
  if (dynamic_cast<const LtiPlant*>(&plant) != nullptr) {
    methods.push_back(MakeDerivativeMethodSetting("analytic", rk4));
  }
  return methods;
}

void ValidateLookaheadComparisonConfig(const LookaheadComparisonConfig& config) {
  if (config.settings.empty())
    ThrowInvalidArgument(kComparisonContext, "settings", "empty", "non-empty");
  for (std::size_t i = 0; i < config.settings.size(); ++i) {
    const ComparisonSetting& s = config.settings[i];
    const std::string field = "settings[" + std::to_string(i) + "]";
    ValidateIntegratorConfigAt(field + ".config", s.config);
    if (IsFixedStepIntegratorName(s.config.name) && !s.step_count) {
      ThrowInvalidArgument(kComparisonContext, field + ".step_count", "absent",
                           "given for the fixed-step scheme " + s.config.name);
    }
    if (s.step_count && *s.step_count < 1) {
      ThrowInvalidArgument(kComparisonContext, field + ".step_count", std::to_string(*s.step_count),
                           ">= 1");
    }
    // The order fit reads step_count as the scheme's N: it must be the config's.
    if (IsFixedStepIntegratorName(s.config.name) && s.config.step_count != s.step_count) {
      ThrowInvalidArgument(kComparisonContext, field + ".step_count", std::to_string(*s.step_count),
                           "equal to config.step_count (use FixedStepSetting)");
    }
  }
  if (config.timing_batches < 0 ||
      (config.timing_batches > 0 && config.timing_batches % 2 == 0)) {
    ThrowInvalidArgument(kComparisonContext, "timing_batches",
                         std::to_string(config.timing_batches), "odd and >= 1, or 0 (no timing)");
  }
  RequireNonNegative(kComparisonContext, "batch_seconds", config.batch_seconds);
  if (config.min_asymptotic_steps < 1) {
    ThrowInvalidArgument(kComparisonContext, "min_asymptotic_steps",
                         std::to_string(config.min_asymptotic_steps), ">= 1");
  }
  RequireNonNegative(kComparisonContext, "round_off_floor", config.round_off_floor);
  RequireNonNegative(kComparisonContext, "reference_uncertainty_factor",
                     config.reference_uncertainty_factor);
  for (std::size_t i = 0; i < config.agreement_methods.size(); ++i) {
    const DerivativeMethodSetting& m = config.agreement_methods[i];
    const std::string field = "agreement_methods[" + std::to_string(i) + "]";
    ParseDerivativeMethodAt(field + ".derivative_method", m.derivative_method);
    ValidateIntegratorConfigAt(field + ".lookahead", m.lookahead);
  }
  for (std::size_t i = 0; i < config.agreement_horizons.size(); ++i) {
    RequirePositive(kComparisonContext, "agreement_horizons[" + std::to_string(i) + "]",
                    config.agreement_horizons[i]);
  }
}

int NominalOrder(const std::string& fixed_step_name) {
  const IntegratorEntry* entry = FindIntegratorEntry(fixed_step_name);
  if (!entry || !entry->fixed_step) {
    std::string fixed;
    for (const IntegratorEntry& e : IntegratorRegistry()) {
      if (e.fixed_step) fixed += (fixed.empty() ? "" : ", ") + e.name;
    }
    ThrowInvalidArgument("NominalOrder", "name", fixed_step_name,
                         "a fixed-step scheme (" + fixed + ")");
  }
  return entry->order;
}

OrderRow FitObservedOrder(const std::vector<const WorkPrecisionRow*>& rows, double T,
                          bool sensitivity, int min_asymptotic_steps, double floor) {
  OrderRow fit;
  if (!rows.empty()) {
    fit.problem = rows.front()->problem;
    fit.integrator = rows.front()->setting.config.name;
    fit.expected = NominalOrder(fit.integrator);
  }
  fit.quantity = sensitivity ? "dg/du" : "g";
  fit.floor = floor;
  std::vector<const WorkPrecisionRow*> sorted = rows;
  for (const WorkPrecisionRow* row : sorted) {
    if (!row->setting.step_count) {
      ThrowInvalidArgument("FitObservedOrder", "step_count", "absent",
                           "given for every row (" + row->setting.label + ")");
    }
  }
  std::stable_sort(sorted.begin(), sorted.end(), [](const auto* a, const auto* b) {
    return *a->setting.step_count < *b->setting.step_count;
  });
  std::vector<double> steps, errors;
  double previous = std::numeric_limits<double>::infinity();
  for (const WorkPrecisionRow* row : sorted) {
    const int n = *row->setting.step_count;
    const double error = sensitivity ? row->error_dgdu : row->error_g;
    if (row->diverged) {
      // Coarser steps than a diverged one are not in the asymptotic range either.
      steps.clear();
      errors.clear();
      fit.step_counts.clear();
      previous = std::numeric_limits<double>::infinity();
      continue;
    }
    if (n < min_asymptotic_steps) {
      previous = error;
      continue;
    }
    if (!(error >= floor) || !(error > 0.0) || !(error < previous)) break;
    previous = error;
    steps.push_back(T / n);
    errors.push_back(error);
    fit.step_counts.push_back(n);
  }
  // Every error kept is > 0 and finite, so FitLogLogLine (floor 0) keeps every point.
  if (const std::optional<LineFit> line = FitLogLogLine(steps, errors)) fit.order = line->slope;
  if (const std::optional<LeadingOrderFit> two_term = FitLeadingOrderWithNextTerm(steps, errors)) {
    fit.order_with_next_term = two_term->order;
    fit.next_term_coefficient = two_term->next_term_coefficient;
  }
  return fit;
}

LookaheadComparison CompareLookaheads(const Plant& plant, const LookaheadPoint& point,
                                      const ComparisonReference& reference,
                                      const LookaheadComparisonConfig& config) {
  ValidateLookaheadComparisonConfig(config);
  ValidatePoint(plant, point);
  ValidateReference(reference);
  LookaheadComparison comparison;
  comparison.reference = reference.predict(point.t, point.x, point.u, point.T);
  for (const ComparisonSetting& setting : config.settings) {
    PollInterruption(kCompareLookaheads);
    comparison.work_precision.push_back(
        Measure(plant, point, comparison.reference, setting, config));
    if (config.on_setting_measured) config.on_setting_measured();
  }
  comparison.orders = FitOrders(comparison.work_precision, point, reference, config);
  comparison.agreement = Agreement(plant, point, reference, config);
  return comparison;
}

}  // namespace lookahead
