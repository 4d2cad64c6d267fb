// The stability boundary of a case (FindCaseBoundaries) and the lookahead comparison
// (CompareLookaheads). Rows come back as dicts in the shapes the studies' summary.json use.
#include <pybind11/stl.h>

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "conversions.h"
#include "interruption.h"
#include "lookahead/analysis/case_boundary.h"
#include "lookahead/analysis/lookahead_comparison.h"
#include "lookahead/core/validation.h"
#include "lookahead/reporting/case_boundary_report.h"
#include "lookahead/reporting/lookahead_comparison_report.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead::python {

namespace {

py::object JsonToPython(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

// Everything a boundary search takes beside the searched range.
struct BoundaryArguments {
  std::shared_ptr<Plant> plant;
  py::handle target;
  std::vector<std::pair<std::string, double>> loops;
  py::handle lookahead;
  std::string sensitivity;
  py::handle equilibrium;  ///< None or (x*, u*)
  std::optional<double> analytic;
  std::optional<BoundaryConfirmation> confirmation;
  std::string label;
  double search_tolerance = 1e-12;
};

// loops[i] = (integrator, dt), each dt converted by name.
std::vector<std::pair<std::string, double>> LoopArguments(
    const std::vector<std::pair<std::string, Real>>& loops) {
  std::vector<std::pair<std::string, double>> result;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    result.emplace_back(loops[i].first,
                        RealArgument(loops[i].second, "loops[" + std::to_string(i) + "].dt"));
  }
  return result;
}

CaseBoundarySpec MakeBoundarySpec(const BoundaryArguments& arguments) {
  CaseBoundarySpec spec;
  spec.label = arguments.label;
  spec.plant = arguments.plant;
  spec.target = VectorArgument(arguments.target, "target").copy();
  spec.loops.clear();
  for (const auto& [integrator, dt] : arguments.loops) spec.loops.push_back({integrator, dt});
  spec.lookahead.integrator =
      IntegratorArgument(arguments.lookahead, "lookahead", spec.lookahead.integrator);
  spec.lookahead.derivative_method = DerivativeMethodArgument(arguments.sensitivity, "sensitivity");
  if (!arguments.equilibrium.is_none()) {
    const auto pair = arguments.equilibrium.cast<std::pair<py::object, py::object>>();
    spec.equilibrium = Equilibrium{VectorArgument(pair.first, "equilibrium[0] (x*)").copy(),
                                   VectorArgument(pair.second, "equilibrium[1] (u*)").copy()};
  }
  spec.analytic = arguments.analytic;
  if (arguments.confirmation) spec.confirmation = *arguments.confirmation;
  spec.search.absolute_tolerance = arguments.search_tolerance;
  return spec;
}

py::list RowsToPython(const std::vector<CaseBoundaryRow>& rows) {
  py::list result;
  for (const CaseBoundaryRow& row : rows) result.append(JsonToPython(CaseBoundaryRowToJson(row)));
  return result;
}

constexpr const char* kBoundaryDoc = R"doc(
Every horizon T* at which the closed loop of the plant, at the equilibrium for the constant
target, turns stable or unstable, over T_range at the given alpha: one row per loop of `loops`,
each a dict in the shape of the stability_boundary study's `boundaries` rows (plant, alpha,
loop_integrator, dt, lookahead_integrator, lookahead_steps, derivative_method, T_star,
crossing_directions, T_star_analytic, T_star_minus_analytic, simulation_checks).

A grid of T is searched for sign changes of the loop's stability indicator (max Re lambda(J)
for the continuous loop, rho(R(dt J)) - 1 for a fixed-step one), each refined by TOMS 748 to
search_tolerance. loops: (name, dt) pairs, name "continuous" or a loop integrator (euler; rk4
and odeint-rk4 as RK4; an adaptive one as the continuous loop). lookahead and sensitivity: the
controller's (default the paper's Euler, 100 steps, exact discrete derivative; "analytic" is the
exact LTI lookahead). equilibrium: (x*, u*), default found by Newton's method. analytic: a known
value reported beside the rows. confirmation: a BoundaryConfirmation (enabled=True) simulates
each crossing at T*(1 -+ offset): confirmed when the fitted envelope growth rates have opposite
signs. The GIL is released while it runs; Ctrl-C stops it within a fraction of a second
(KeyboardInterrupt). ValueError naming the field (T_range.min,
loops[1].integrator, lookahead.integrator.name, ...) on a bad spec.
)doc";

void BindBoundaryTypes(py::module_& module) {
  py::class_<BoundaryRange> range(module, "BoundaryRange",
                                  "An interval of the searched parameter and its grid (crossings "
                                  "closer together than the grid spacing are not seen).");
  range
      .def(py::init([](Real min, Real max, Integer points, bool logarithmic) {
             return BoundaryRange{RealArgument(min, "min"), RealArgument(max, "max"),
                                  IntArgument(points, "points", 2), logarithmic};
           }),
           py::arg("min") = 0.02, py::arg("max") = 10.0, py::arg("points") = 240,
           py::arg("logarithmic") = true)
      .def_readwrite("logarithmic", &BoundaryRange::logarithmic, "Log grid, else linear.");
  DefNumberField(range, "min", &BoundaryRange::min, "> 0.");
  DefNumberField(range, "max", &BoundaryRange::max, "> min.");
  DefNumberField(range, "points", &BoundaryRange::points, ">= 2, <= 100000.");
  py::class_<BoundaryConfirmation> confirmation(
      module, "BoundaryConfirmation",
      "The simulations that confirm each crossing p*: the closed loop at p* (1 -+\n"
      "relative_offset) from the equilibrium with x_1 moved by perturbation, recorded every\n"
      "max(dt, output_step), the deviation's envelope fitted over t >= fit_start.");
  confirmation
      .def(py::init([](bool enabled, Real relative_offset, Real t_final, Real fit_start,
                       Real perturbation, Real output_step, Integer output, Real max_cost,
                       bool simulate_exact_lookahead, Integer threads) {
             return BoundaryConfirmation{enabled,
                                         RealArgument(relative_offset, "relative_offset"),
                                         RealArgument(t_final, "t_final"),
                                         RealArgument(fit_start, "fit_start"),
                                         RealArgument(perturbation, "perturbation"),
                                         RealArgument(output_step, "output_step"),
                                         IntArgument(output, "output", 0),
                                         RealArgument(max_cost, "max_cost"),
                                         simulate_exact_lookahead,
                                         IntArgument(threads, "threads", 0)};
           }),
           py::arg("enabled") = true, py::arg("relative_offset") = 0.02, py::arg("t_final") = 60.0,
           py::arg("fit_start") = 20.0, py::arg("perturbation") = 1e-6,
           py::arg("output_step") = 0.01, py::arg("output") = 0,
           py::arg("max_cost") = std::numeric_limits<double>::infinity(),
           py::arg("simulate_exact_lookahead") = false, py::arg("threads") = 0,
           "threads: simulations side by side (0: all cores).")
      .def_readwrite("enabled", &BoundaryConfirmation::enabled);
  DefNumberField(confirmation, "relative_offset", &BoundaryConfirmation::relative_offset);
  DefNumberField(confirmation, "t_final", &BoundaryConfirmation::t_final);
  DefNumberField(confirmation, "fit_start", &BoundaryConfirmation::fit_start);
  DefNumberField(confirmation, "threads", &BoundaryConfirmation::threads);
}

// Runs a boundary search with the GIL released (it may run for seconds, on threads of its
// own) and Ctrl-C polled, then converts its rows.
py::list SearchWithoutGil(const CaseBoundarySpec& spec,
                          std::vector<CaseBoundaryRow> (*search)(const CaseBoundarySpec&)) {
  return RowsToPython(RunInterruptible([&] { return search(spec); }));
}

void BindBoundaries(py::module_& module) {
  BindBoundaryTypes(module);
  const std::vector<std::pair<std::string, double>> default_loops = {{"continuous", 0.0},
                                                                     {"euler", 0.01}};
  module.def(
      "find_case_boundaries",
      [](std::shared_ptr<Plant> plant, py::object target, Real alpha, BoundaryRange T_range,
         const std::vector<std::pair<std::string, Real>>& loops, py::object lookahead,
         std::string sensitivity, py::object equilibrium, std::optional<Real> analytic,
         std::optional<BoundaryConfirmation> confirmation, std::string label,
         Real search_tolerance) {
        CaseBoundarySpec spec = MakeBoundarySpec(
            {std::move(plant), target, LoopArguments(loops), lookahead, std::move(sensitivity),
             equilibrium, OptionalRealArgument(analytic, "analytic"), confirmation,
             std::move(label), RealArgument(search_tolerance, "search_tolerance")});
        spec.alpha = RealArgument(alpha, "alpha");
        spec.T_range = T_range;
        return SearchWithoutGil(spec, FindCaseBoundaries);
      },
      py::arg("plant"), py::arg("target"), py::kw_only(), py::arg("alpha") = 1.0,
      py::arg("T_range") = BoundaryRange{}, py::arg("loops") = default_loops,
      py::arg("lookahead") = py::none(), py::arg("sensitivity") = "integrator",
      py::arg("equilibrium") = py::none(), py::arg("analytic") = py::none(),
      py::arg("confirmation") = py::none(), py::arg("label") = "",
      py::arg("search_tolerance") = 1e-12, kBoundaryDoc);
  module.def(
      "find_case_boundaries_in_alpha",
      [](std::shared_ptr<Plant> plant, py::object target, Real T, BoundaryRange alpha_range,
         const std::vector<std::pair<std::string, Real>>& loops, py::object lookahead,
         std::string sensitivity, py::object equilibrium, std::optional<Real> analytic,
         std::optional<BoundaryConfirmation> confirmation, std::string label,
         Real search_tolerance) {
        CaseBoundarySpec spec = MakeBoundarySpec(
            {std::move(plant), target, LoopArguments(loops), lookahead, std::move(sensitivity),
             equilibrium, OptionalRealArgument(analytic, "analytic"), confirmation,
             std::move(label), RealArgument(search_tolerance, "search_tolerance")});
        spec.T = RealArgument(T, "T");
        spec.alpha_range = alpha_range;
        return SearchWithoutGil(spec, FindCaseBoundariesInAlpha);
      },
      py::arg("plant"), py::arg("target"), py::kw_only(), py::arg("T") = 1.0,
      py::arg("alpha_range") = BoundaryRange{0.1, 100.0, 240, true},
      py::arg("loops") = default_loops, py::arg("lookahead") = py::none(),
      py::arg("sensitivity") = "integrator", py::arg("equilibrium") = py::none(),
      py::arg("analytic") = py::none(), py::arg("confirmation") = py::none(), py::arg("label") = "",
      py::arg("search_tolerance") = 1e-12,
      "As find_case_boundaries, in alpha over alpha_range at the horizon T (rows with "
      "alpha_star).");
}

// settings[i] = (name, steps) for a fixed-step scheme, (name, rtol) for an adaptive one.
std::vector<ComparisonSetting> ComparisonSettings(const py::sequence& settings) {
  std::vector<ComparisonSetting> result;
  for (std::size_t i = 0; i < settings.size(); ++i) {
    const std::string field = "settings[" + std::to_string(i) + "]";
    const auto pair = py::cast<std::pair<std::string, py::object>>(settings[i]);
    if (IsFixedStepIntegratorName(pair.first)) {
      if (!py::isinstance<py::int_>(pair.second)) {
        throw py::value_error(field + ": the fixed-step scheme " + pair.first +
                              " takes a whole step count, e.g. (\"" + pair.first + "\", 100)");
      }
      result.push_back(FixedStepSetting(
          pair.first, static_cast<int>(IntegerArgument(pair.second, field + ".step_count", 1,
                                                       std::numeric_limits<int>::max()))));
    } else {
      result.push_back(ToleranceSetting(pair.first, RealArgument(pair.second, field + ".tolerance")));
    }
  }
  return result;
}

ComparisonReference MakeComparisonReference(const std::shared_ptr<Plant>& plant,
                                            py::handle reference) {
  if (reference.is_none()) {
    if (const auto lti = std::dynamic_pointer_cast<LtiPlant>(plant)) {
      return LtiClosedFormReference(*lti);
    }
    throw py::value_error(
        "reference: required for a plant that is not an LtiPlant (the closed form is the "
        "default only there); give an IntegratorConfig, e.g. IntegratorConfig('cvodes-bdf', "
        "rtol=1e-12, atol=1e-14)");
  }
  return IntegratorReference(*plant, IntegratorArgument(reference, "reference", {}));
}

py::dict ComparisonToPython(const LookaheadComparison& comparison, const std::string& description) {
  py::dict result;
  result["reference"] = PredictionTuple(comparison.reference);
  result["reference_description"] = description;
  py::list work_precision, orders, agreement;
  for (const WorkPrecisionRow& row : comparison.work_precision) {
    py::dict entry(JsonToPython(WorkPrecisionRowToJson(row)));
    entry["prediction"] = PredictionTuple(row.prediction);
    work_precision.append(entry);
  }
  for (const OrderRow& row : comparison.orders) orders.append(JsonToPython(OrderRowToJson(row)));
  for (const AgreementRow& row : comparison.agreement) {
    agreement.append(JsonToPython(AgreementRowToJson(row)));
  }
  result["work_precision"] = work_precision;
  result["orders"] = orders;
  result["agreement"] = agreement;
  return result;
}

constexpr const char* kCompareDoc = R"doc(
How accurate and how costly are g(u) = h(x(t + T)) and dg/du for a list of integrator settings
at one point (t, x, u) of any plant, measured against a reference. settings: (name, steps) for a
fixed-step scheme, (name, rtol) for an adaptive one (atol = rtol). reference: None for the LTI
closed form (LtiPlant only) or an IntegratorConfig (required for other plants). agreement: True
compares dg/du between the default derivative methods (rk4 1000 steps, cvodes-bdf 1e-10, finite
differences and, for an LtiPlant, the analytic closed form) at agreement_horizons (default T).
Wall time per evaluation: median over timing_batches batches (odd, or 0 for none) of at least
batch_seconds each.

Returns a dict: reference (a Prediction), reference_description, work_precision (rows of
problem, integrator, setting, step_count, tolerance, error_g, error_dgdu, error_dgdx,
seconds_per_eval, rhs_evals, ..., and prediction), orders (observed order of each fixed-step
scheme: least-squares slope of log error against log h over N >= 10, up to the error floor),
agreement (problem, T, method_a, method_b, max_rel_diff_dgdu): the integrator_comparison
study's shapes. The GIL is released while it runs; Ctrl-C stops it within a fraction of a
second (KeyboardInterrupt). ValueError naming the field
(settings[0].step_count, ...) on a bad setting; SolverError when an integrator fails.
)doc";

void BindComparison(py::module_& module) {
  module.def(
      "compare_lookaheads",
      [](std::shared_ptr<Plant> plant, Real t, py::object x, py::object u, Real T,
         py::sequence settings, py::object reference, bool agreement,
         const std::vector<Real>& agreement_horizons, Integer timing_batches, Real batch_seconds,
         std::string problem) {
        LookaheadPoint point{std::move(problem), RealArgument(t, "t"),
                             VectorArgument(x, "x").copy(), VectorArgument(u, "u").copy(),
                             RealArgument(T, "T")};
        LookaheadComparisonConfig config;
        config.settings = ComparisonSettings(settings);
        config.timing_batches = IntArgument(timing_batches, "timing_batches", 0);
        config.batch_seconds = RealArgument(batch_seconds, "batch_seconds");
        if (agreement) config.agreement_methods = DefaultAgreementMethods(*plant);
        for (std::size_t i = 0; i < agreement_horizons.size(); ++i) {
          config.agreement_horizons.push_back(RealArgument(
              agreement_horizons[i], "agreement_horizons[" + std::to_string(i) + "]"));
        }
        const ComparisonReference comparison_reference = MakeComparisonReference(plant, reference);
        const LookaheadComparison comparison = RunInterruptible(
            [&] { return CompareLookaheads(*plant, point, comparison_reference, config); });
        return ComparisonToPython(comparison, comparison_reference.description);
      },
      py::arg("plant"), py::arg("t"), py::arg("x"), py::arg("u"), py::arg("T"), py::arg("settings"),
      py::kw_only(), py::arg("reference") = py::none(), py::arg("agreement") = false,
      py::arg("agreement_horizons") = std::vector<double>{}, py::arg("timing_batches") = 5,
      py::arg("batch_seconds") = 0.020, py::arg("problem") = "problem", kCompareDoc);
}

}  // namespace

void BindAnalysis(py::module_& module) {
  BindBoundaries(module);
  BindComparison(module);
}

}  // namespace lookahead::python
