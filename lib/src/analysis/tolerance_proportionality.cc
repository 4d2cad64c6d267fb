#include "lookahead/analysis/tolerance_proportionality.h"

#include <cmath>

#include "lookahead/analysis/line_fit.h"
#include "lookahead/core/validation.h"
#include "lookahead/integrators/integrator_config.h"

namespace lookahead {
namespace {

void ValidateToleranceSpec(const ToleranceProportionalitySpec& spec) {
  constexpr const char* kContext = "ToleranceProportionalitySpec";
  if (spec.integrators.empty()) ThrowInvalidArgument(kContext, "integrators", "empty", "non-empty");
  if (spec.rtols.empty()) ThrowInvalidArgument(kContext, "rtols", "empty", "non-empty");
  for (std::size_t i = 0; i < spec.integrators.size(); ++i) {
    IntegratorConfig config;
    config.name = spec.integrators[i];
    ValidateIntegratorConfig(config);
    if (IsFixedStepIntegratorName(config.name)) {
      ThrowInvalidArgument(kContext, "integrators[" + std::to_string(i) + "]", config.name,
                           "an adaptive integrator");
    }
  }
  for (std::size_t i = 0; i < spec.rtols.size(); ++i) {
    RequirePositive(kContext, "rtols[" + std::to_string(i) + "]", spec.rtols[i]);
  }
  RequirePositive(kContext, "atol_ratio", spec.atol_ratio);
}

ToleranceFit FitTolerance(const std::vector<const ToleranceRow*>& rows, bool sensitivity) {
  const ToleranceRow& first = *rows.front();
  ToleranceFit fit{first.problem, first.integrator, first.sensitivity_error_control,
                   sensitivity ? "dg/du" : "g", std::nullopt, 0};
  std::vector<double> rtols, errors;
  for (const ToleranceRow* row : rows) {
    rtols.push_back(row->rtol);
    errors.push_back(sensitivity ? row->error_dgdu : row->error_g);
  }
  if (const std::optional<LineFit> line = FitLogLogLine(rtols, errors)) {
    fit.slope = line->slope;
    fit.points = line->points;
  }
  return fit;
}

}  // namespace

ToleranceProportionality MeasureToleranceProportionality(const Plant& plant,
                                                         const LookaheadPoint& point,
                                                         const Prediction& reference,
                                                         const ToleranceProportionalitySpec& spec) {
  ValidateToleranceSpec(spec);
  ToleranceProportionality result;
  for (const std::string& name : spec.integrators) {
    for (const bool control : {true, false}) {
      std::vector<const ToleranceRow*> group;
      const std::size_t begin = result.rows.size();
      for (const double rtol : spec.rtols) {
        ComparisonSetting setting = ToleranceSetting(name, rtol, spec.atol_ratio * rtol);
        setting.config.sensitivity_error_control = control;
        PredictorConfig config;
        config.horizon = point.T;
        config.lookahead = setting.config;
        Predictor predictor(plant, config);
        const Prediction& p = predictor.Predict(point.t, point.x, point.u, true);
        result.rows.push_back({point.problem, name, control, rtol, setting.config.atol,
                               RelativeMaxNormError(p.g, reference.g),
                               RelativeMaxNormError(p.dg_du, reference.dg_du),
                               predictor.lookahead_statistics()});
      }
      for (std::size_t i = begin; i < result.rows.size(); ++i) group.push_back(&result.rows[i]);
      result.fits.push_back(FitTolerance(group, false));
      result.fits.push_back(FitTolerance(group, true));
    }
  }
  return result;
}

}  // namespace lookahead
