// compare CASE.toml: which lookahead integrator for this case, at what cost.
//
// At the case's initial point (t = 0, x0, u0, horizon T), or where the state moves when that
// is a rest point of the plant (ChooseComparisonPoint: the first moving sample of the case's
// closed loop, else u0 moved; recorded as comparison_point): g and dg/du of every integrator
// (euler, rk4, odeint-rk4 at 5..2000 steps; cvodes-bdf, cvodes-adams, odeint-dopri5,
// odeint-rk78, odeint-bulirsch-stoer at rtol = atol = 1e-3..1e-10) against a reference (the
// closed form for an LTI plant; reference-mp at 1e-26, 50 digits, for a plant with an
// extended-precision model, its uncertainty the difference from its check run; else cvodes-bdf
// at rtol 1e-12, atol 1e-14, whose uncertainty is its difference from odeint-dopri5 at the same
// tolerance), their cost per evaluation, the fitted orders of the fixed-step schemes, the
// agreement of the derivative methods at T (CompareLookaheads); and the closed-loop effect of
// the lookahead integrator: the case run with its own lookahead and with euler 100 steps, rk4
// 100 steps, cvodes-bdf and odeint-dopri5 at 1e-8 / 1e-10, its error integral each time. A
// setting whose lookahead goes non-finite is a diverged row; a figure that cannot be drawn is
// listed in figures_not_drawn, the results written all the same.
// Run:    compare CASE.toml [--out DIR] [--quick] [shared flags, see --help]
//         (--quick: step counts 10..160, tolerances 1e-4 and 1e-8, 2 ms timing batches)
// Writes: DIR/summary.json (reference, comparison_point, work_precision, orders,
//         sensitivity_agreement, closed_loop cases, figures_not_drawn), DIR/work_precision.csv, DIR/orders.csv,
//         DIR/sensitivity_agreement.csv, DIR/<closed-loop case>.csv,
//         DIR/work_precision_g.{png,svg}, DIR/work_precision_dgdu.{png,svg},
//         DIR/closed_loop_error.{png,svg}; tables on stdout.
#include <cmath>
#include <cstdio>
#include <map>

#include "programs/common/case_program.h"
#include "common/closed_loop_case.h"
#include "common/closed_loop_study.h"
#include "programs/common/figure_outputs.h"
#include "common/progress_reporter.h"
#include "common/study_options.h"
#include "lookahead/analysis/comparison_point.h"
#include "lookahead/analysis/lookahead_comparison.h"
#include "lookahead/analysis/reference_mp_prediction.h"
#include "lookahead/core/validation.h"
#include "lookahead/integrators/integrator_registry.h"
#include "lookahead/io/gnuplot_figure.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/reporting/lookahead_comparison_report.h"

namespace {

using namespace lookahead;

// Every fixed-step scheme of the registry, in its order (a new one joins with its declared order).
const std::vector<std::string> kFixedStepNames = [] {
  std::vector<std::string> names;
  for (const lookahead::IntegratorEntry& entry : lookahead::IntegratorRegistry()) {
    if (entry.fixed_step) names.push_back(entry.name);
  }
  return names;
}();
const std::vector<std::string> kAdaptiveNames{"cvodes-bdf", "cvodes-adams", "odeint-dopri5",
                                              "odeint-rk78", "odeint-bulirsch-stoer"};
// reference-mp's tolerance: its own uncertainty is then below 1e-20 (integrator_comparison).
constexpr double kReferenceMpTolerance = 1e-26;

LookaheadComparisonConfig MakeConfig(const Plant& plant, double T, bool quick) {
  LookaheadComparisonConfig config;
  const std::vector<int> steps = quick ? std::vector<int>{10, 20, 40, 80, 160}
                                       : std::vector<int>{5, 10, 20, 50, 100, 200, 500, 1000, 2000};
  const std::vector<double> tolerances =
      quick ? std::vector<double>{1e-4, 1e-8}
            : std::vector<double>{1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
  for (const std::string& name : kFixedStepNames) {
    for (int n : steps) config.settings.push_back(FixedStepSetting(name, n));
  }
  for (const std::string& name : kAdaptiveNames) {
    for (double tol : tolerances) config.settings.push_back(ToleranceSetting(name, tol));
  }
  config.batch_seconds = quick ? 0.002 : 0.020;
  config.agreement_methods = DefaultAgreementMethods(plant);
  config.agreement_horizons = {T};
  return config;
}

// The closed form for an LTI plant; reference-mp for a plant with an extended-precision
// model; else cvodes-bdf at 1e-12 / 1e-14, its uncertainty the difference from odeint-dopri5 at
// the same tolerances.
ComparisonReference MakeReference(const Plant& plant, const LookaheadPoint& point) {
  if (const auto* lti = dynamic_cast<const LtiPlant*>(&plant)) return LtiClosedFormReference(*lti);
  if (plant.extended_precision_model()) {
    const ReferenceMpHorizons known = PredictWithReferenceMpAt(
        plant, point.t, point.x, point.u, {point.T}, kReferenceMpTolerance);
    return ReferenceMpReference(plant, point, known);
  }
  const IntegratorConfig bdf = ToleranceSetting("cvodes-bdf", 1e-12, 1e-14).config;
  const IntegratorConfig dopri = ToleranceSetting("odeint-dopri5", 1e-12, 1e-14).config;
  ComparisonReference reference = IntegratorReference(plant, bdf);
  const PredictionDifference difference =
      DifferenceOfPredictions(PredictOnce(plant, point.t, point.x, point.u, point.T, bdf),
                              PredictOnce(plant, point.t, point.x, point.u, point.T, dopri));
  reference.uncertainty_g = difference.g;
  reference.uncertainty_dgdu = difference.dg_du;
  reference.description += " (cross-checked by odeint-dopri5 rtol=1e-12 atol=1e-14)";
  return reference;
}

// MakeReference with a progress line on stderr first, naming the reference: on a long horizon
// (--T 1e12) it may take long, reference-mp above all.
ComparisonReference MakeReferenceShowingProgress(const Plant& plant, const LookaheadPoint& point,
                                                 const std::string& study) {
  const std::string kind = dynamic_cast<const LtiPlant*>(&plant) ? "closed form"
                           : plant.extended_precision_model()
                               ? "reference-mp tol=" + FormatNumber(kReferenceMpTolerance) +
                                     ", 50 digits"
                               : "cvodes-bdf rtol=1e-12 and odeint-dopri5";
  ProgressReporter progress(study, "reference (" + kind + ", T = " + FormatNumber(point.T) + ")",
                            1);
  progress.Update(0);
  ComparisonReference reference = MakeReference(plant, point);
  progress.Advance();
  progress.Finish();
  return reference;
}

// The case's own lookahead first, then the others of the list that differ from it.
std::vector<IntegratorConfig> ClosedLoopLookaheads(const ClosedLoopCase& c) {
  std::vector<IntegratorConfig> configs{c.predictor.lookahead};
  for (const IntegratorConfig& config :
       {FixedStepSetting("euler", 100).config, FixedStepSetting("rk4", 100).config,
        ToleranceSetting("cvodes-bdf", 1e-8, 1e-10).config,
        ToleranceSetting("odeint-dopri5", 1e-8, 1e-10).config}) {
    if (DescribeIntegrator(config) != DescribeIntegrator(c.predictor.lookahead))
      configs.push_back(config);
  }
  return configs;
}

std::vector<ClosedLoopCaseRun> RunClosedLoops(const ClosedLoopCase& base,
                                              const std::string& study) {
  std::vector<ClosedLoopCase> cases;
  for (const IntegratorConfig& lookahead : ClosedLoopLookaheads(base)) {
    ClosedLoopCase c = base;
    c.predictor.lookahead = lookahead;
    c.label = base.label + " | lookahead " + DescribeIntegrator(lookahead);
    cases.push_back(c);
  }
  return RunCases(study, cases);
}

// Where the comparison was made, for the figures' titles: "" at the case's initial point.
std::string PointNote(const ComparisonPointChoice& choice, bool rounding_level) {
  std::string note;
  if (choice.initial_at_rest) {
    note += "\nthe initial point is a rest point (nothing moves): compared at t = " +
            FormatNumber(choice.point.t) + ", x = " + VectorToJson(choice.point.x).dump() +
            ", u = " + VectorToJson(choice.point.u).dump() + " (" + choice.source + ")";
  }
  if (rounding_level) note += "\nevery error of g is at rounding level: nothing tells the integrators apart";
  return note;
}

// Error against seconds per evaluation, one series per integrator (log-log); a diverged
// setting (NaN) is left out, an error of 0 drawn at the 1e-17 floor.
Figure WorkPrecisionFigure(const std::vector<WorkPrecisionRow>& rows, bool sensitivity,
                           const std::string& label, const std::string& note) {
  std::map<std::string, Series> by_integrator;
  std::vector<std::string> order;
  for (const WorkPrecisionRow& row : rows) {
    const std::string& name = row.setting.config.name;
    if (!by_integrator.count(name)) {
      order.push_back(name);
      by_integrator[name].label = name;
      by_integrator[name].style = "linespoints";
    }
    const double error = sensitivity ? row.error_dgdu : row.error_g;
    by_integrator[name].x.push_back(row.seconds_per_eval);
    by_integrator[name].y.push_back(std::isnan(error) ? error : std::max(error, 1e-17));
  }
  Figure figure;
  figure.title = label + ": work-precision of " + (sensitivity ? "dg/du" : "g") +
                 " (errors below 1e-17 drawn at 1e-17)" + note;
  figure.x_label = "seconds per evaluation of g and dg/du";
  figure.y_label = std::string("relative max-norm error of ") + (sensitivity ? "dg/du" : "g");
  figure.log_x = figure.log_y = true;
  figure.legend = LegendPosition::kOutsideRight;
  for (const std::string& name : order) figure.series.push_back(by_integrator[name]);
  return figure;
}

// |r - y| per lookahead integrator; the legend names the lookahead (what differs), the case's
// own first.
Figure ClosedLoopErrorFigure(const std::string& label, const std::vector<ClosedLoopCaseRun>& runs) {
  Figure figure = TrackingErrorFigure(label + ": tracking error per lookahead integrator", runs);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    figure.series[i].label = "lookahead " + DescribeIntegrator(runs[i].spec.predictor.lookahead) +
                             (i == 0 ? " (the case's)" : "");
  }
  figure.legend = LegendPosition::kBelow;
  return figure;
}

nlohmann::json ComparisonPointJson(const ComparisonPointChoice& choice, bool rounding_level) {
  return {{"t", choice.point.t},
          {"x", VectorToJson(choice.point.x)},
          {"u", VectorToJson(choice.point.u)},
          {"T", choice.point.T},
          {"source", choice.source},
          {"initial_point_at_rest", choice.initial_at_rest},
          {"initial_relative_motion", choice.initial_motion},
          {"relative_motion", choice.motion},
          {"rest_motion_threshold", kRestPointMotion},
          {"errors_of_g_at_rounding_level", rounding_level},
          {"note", choice.note}};
}

// One stderr line per setting whose lookahead diverged.
void ReportDivergedSettings(const std::string& study, const std::vector<WorkPrecisionRow>& rows) {
  for (const WorkPrecisionRow& row : rows) {
    if (!row.diverged) continue;
    std::fprintf(stderr, "%s: %s %s diverged (non-finite; row marked diverged): %s\n",
                 study.c_str(), row.setting.config.name.c_str(), row.setting.label.c_str(),
                 row.reason.c_str());
  }
}

void AddComparison(JsonSummary& summary, const LookaheadComparison& c,
                   const ComparisonReference& reference) {
  nlohmann::json& root = summary.root();
  root["reference"] = {{"description", reference.description},
                       {"g", VectorToJson(c.reference.g)},
                       {"dg_du", MatrixToJson(c.reference.dg_du)},
                       {"uncertainty_g", reference.uncertainty_g},
                       {"uncertainty_dgdu", reference.uncertainty_dgdu}};
  for (const char* key : {"work_precision", "orders", "sensitivity_agreement"}) {
    root[key] = nlohmann::json::array();
  }
  for (const WorkPrecisionRow& row : c.work_precision) {
    root["work_precision"].push_back(WorkPrecisionRowToJson(row));
  }
  for (const OrderRow& row : c.orders) root["orders"].push_back(OrderRowToJson(row));
  for (const AgreementRow& row : c.agreement) {
    root["sensitivity_agreement"].push_back(AgreementRowToJson(row));
  }
}

void PrintOrders(const LookaheadComparison& c) {
  std::printf("%-12s %-8s %10s %10s\n", "integrator", "quantity", "order", "expected");
  for (const OrderRow& row : c.orders) {
    std::printf("%-12s %-8s %10.3f %10d\n", row.integrator.c_str(), row.quantity.c_str(),
                row.order.value_or(NAN), row.expected);
  }
  for (const AgreementRow& row : c.agreement) {
    std::printf("dg/du %s vs %s: %.3g\n", row.method_a.c_str(), row.method_b.c_str(),
                row.difference);
  }
}

int Run(const StudyOptions& options, const CaseProgram& program) {
  const ClosedLoopCase& c = program.file().closed_loop;
  const LookaheadPoint initial{c.plant->name(), 0.0,
                               c.x0.size() ? c.x0 : Vector::Zero(c.plant->state_dimension()),
                               c.u0.size() ? c.u0 : Vector::Zero(c.plant->input_dimension()),
                               c.predictor.horizon};
  // The closed loops first: a rest point is compared at the first moving sample of the case's.
  const std::vector<ClosedLoopCaseRun> runs = RunClosedLoops(c, options.study);
  const ComparisonPointChoice choice =
      ChooseComparisonPoint(*c.plant, initial, &runs.front().result);
  if (!choice.note.empty()) std::fprintf(stderr, "%s: %s\n", options.study.c_str(), choice.note.c_str());
  const LookaheadPoint& point = choice.point;
  LookaheadComparisonConfig config = MakeConfig(*c.plant, c.predictor.horizon, options.quick);
  const ComparisonReference reference = MakeReferenceShowingProgress(*c.plant, point, options.study);
  ProgressReporter progress(options.study, "settings",
                            static_cast<long long>(config.settings.size()));
  progress.Update(0);
  config.on_setting_measured = [&progress] { progress.Advance(); };
  const LookaheadComparison comparison = CompareLookaheads(*c.plant, point, reference, config);
  progress.Finish();
  ReportDivergedSettings(options.study, comparison.work_precision);
  const bool rounding_level = ErrorsOfGAtRoundingLevel(comparison);
  if (rounding_level) {
    std::fprintf(stderr, "%s: every error of g is at rounding level (<= %g): the comparison "
                         "cannot tell the integrators apart\n",
                 options.study.c_str(), LookaheadComparisonConfig{}.round_off_floor);
  }

  JsonSummary summary(options.study, options.command_line);
  program.Describe(summary, options);
  AddComparison(summary, comparison, reference);
  summary.root()["comparison_point"] = ComparisonPointJson(choice, rounding_level);
  for (const ClosedLoopCaseRun& run : runs) summary.AddCase(ClosedLoopCaseToJson(run));
  PrintOrders(comparison);
  PrintClosedLoopTable(options.study, runs);
  WorkPrecisionTable(comparison.work_precision).WriteCsv(options.out / "work_precision.csv");
  OrdersTable(comparison.orders).WriteCsv(options.out / "orders.csv");
  AgreementTable(comparison.agreement).WriteCsv(options.out / "sensitivity_agreement.csv");
  std::vector<std::string> csv = WriteCaseCsvFiles(runs, options.out);
  for (const char* name : {"work_precision.csv", "orders.csv", "sensitivity_agreement.csv"}) {
    csv.push_back(name);
  }
  std::string note = PointNote(choice, rounding_level);
  std::size_t diverged = 0;
  for (const WorkPrecisionRow& row : comparison.work_precision) diverged += row.diverged;
  if (diverged > 0) {
    note += "\n" + std::to_string(diverged) + " setting(s) diverged (non-finite): left out, "
            "marked diverged in work_precision.csv";
  }
  FigureOutputs figures(options.study, options.out);
  figures.Render(WorkPrecisionFigure(comparison.work_precision, false, c.label, note),
                 "work_precision_g", WideFigureOptions());
  figures.Render(WorkPrecisionFigure(comparison.work_precision, true, c.label, note),
                 "work_precision_dgdu", WideFigureOptions());
  figures.Render(ClosedLoopErrorFigure(c.label, runs), "closed_loop_error", WideFigureOptions());
  summary.root()["outputs"] = OutputFilesJson(figures.drawn(), csv);
  summary.root()["figures_not_drawn"] = figures.NotDrawnJson();
  summary.Write(options.out / "summary.json");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CaseProgram program(std::vector<RefusedFlag>{{"--seed", "nothing in compare is random"}});
  auto validate = [&](const StudyOptions& options) {
    program.Load(options);
    if (program.file().memoryless_plant) {
      program.file().Fail("plant.type", "compare needs a plant with state and a lookahead");
    }
  };
  return RunStudy(
      argc, argv,
      program.Description(
          "compare",
          "compare CASE.toml: work-precision of g and dg/du at the case's initial point for "
          "every integrator, fitted orders, derivative-method agreement, and the closed-loop "
          "effect of the lookahead integrator on the case's error integral (the "
          "closed loops run with the case's controller variants).",
          validate),
      [&](const StudyOptions& options) { return Run(options, program); });
}
