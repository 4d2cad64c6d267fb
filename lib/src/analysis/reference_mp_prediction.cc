#include "lookahead/analysis/reference_mp_prediction.h"

#include <cstdio>

#include "lookahead/core/validation.h"
#include "lookahead/integrators/reference_mp_integrator.h"

namespace lookahead {
namespace {

// max_ij |delta_ij| / max_ij |reference_ij| (|delta| itself when the reference is zero).
double RelativeSizeOfDifference(const MatrixConstRef& delta, const MatrixConstRef& reference) {
  if (delta.size() == 0) return 0.0;
  const double scale = reference.size() == 0 ? 0.0 : reference.cwiseAbs().maxCoeff();
  const double size = delta.cwiseAbs().maxCoeff();
  return scale > 0.0 ? size / scale : size;
}

}  // namespace

ReferenceMpPrediction PredictWithReferenceMp(const Plant& plant, double t,
                                             const VectorConstRef& x, const VectorConstRef& u,
                                             double T, double tolerance) {
  constexpr const char* kContext = "PredictWithReferenceMp";
  RequirePositive(kContext, "T", T);
  RequirePositive(kContext, "tolerance", tolerance);
  ReferenceMpIntegrator::Options options;
  options.rtol = tolerance;
  options.atol = tolerance;
  ReferenceMpIntegrator integrator(options);
  const Eigen::Index n = plant.state_dimension();
  const Eigen::Index k = plant.input_dimension();
  const Eigen::Index p = plant.output_dimension();
  Vector state = x;
  Matrix dx_dx0(n, n), dx_du(n, k);
  integrator.AdvanceWithSensitivities(plant, t, t + T, u, state, dx_dx0, dx_du);
  Matrix dh_dx(p, n);
  plant.OutputJacobian(state, dh_dx);
  ReferenceMpPrediction result;
  result.prediction.g.resize(p);
  plant.Output(state, result.prediction.g);
  result.prediction.dg_du = dh_dx * dx_du;
  result.prediction.dg_dx = dh_dx * dx_dx0;
  // The check run's differences through dh/dx (exact for a linear h, first order otherwise).
  const ReferenceMpIntegrator::Difference& difference = integrator.last_difference();
  result.uncertainty_g = RelativeSizeOfDifference(dh_dx * difference.x, result.prediction.g);
  result.uncertainty_dgdu = RelativeSizeOfDifference(dh_dx * difference.dx_du, result.prediction.dg_du);
  result.uncertainty_dgdx = RelativeSizeOfDifference(dh_dx * difference.dx_dx0, result.prediction.dg_dx);
  result.statistics = integrator.statistics();
  return result;
}

std::string ReferenceMpLabel(double tolerance) {
  char text[48];
  std::snprintf(text, sizeof text, "reference-mp %.0e", tolerance);
  return text;
}

ReferenceMpHorizons PredictWithReferenceMpAt(const Plant& plant, double t,
                                             const VectorConstRef& x, const VectorConstRef& u,
                                             const std::vector<double>& horizons,
                                             double tolerance) {
  ReferenceMpHorizons result{tolerance, horizons, {}};
  for (const double T : horizons) {
    result.predictions.push_back(PredictWithReferenceMp(plant, t, x, u, T, tolerance));
  }
  return result;
}

ComparisonReference ReferenceMpReference(const Plant& plant, const LookaheadPoint& point,
                                         const ReferenceMpHorizons& known) {
  const double tolerance = known.tolerance;
  const auto find = [&known](double T) -> const ReferenceMpPrediction* {
    for (std::size_t i = 0; i < known.horizons.size(); ++i) {
      if (known.horizons[i] == T) return &known.predictions[i];
    }
    return nullptr;
  };
  const ReferenceMpPrediction* known_at_point = find(point.T);
  const ReferenceMpPrediction at_point =
      known_at_point ? *known_at_point
                     : PredictWithReferenceMp(plant, point.t, point.x, point.u, point.T, tolerance);
  ComparisonReference reference;
  reference.description = ReferenceMpLabel(tolerance) +
                          " (Fehlberg 7(8) in cpp_bin_float_50, rtol = atol, checked at 100 "
                          "times both)";
  // A copy of the known predictions travels with the callable.
  reference.predict = [&plant, point, known](double t, const Vector& x, const Vector& u,
                                             double T) {
    if (t == point.t && x == point.x && u == point.u) {
      for (std::size_t i = 0; i < known.horizons.size(); ++i) {
        if (known.horizons[i] == T) return known.predictions[i].prediction;
      }
    }
    return PredictWithReferenceMp(plant, t, x, u, T, known.tolerance).prediction;
  };
  reference.uncertainty_g = at_point.uncertainty_g;
  reference.uncertainty_dgdu = at_point.uncertainty_dgdu;
  reference.agreement_label = "reference (" + ReferenceMpLabel(tolerance) + ")";
  return reference;
}

}  // namespace lookahead
