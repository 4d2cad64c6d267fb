#include "lookahead/analysis/case_boundary.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "lookahead/analysis/envelope_growth_rate.h"
#include "lookahead/analysis/parameter_grid.h"
#include "lookahead/analysis/sampled_loop_rest.h"
#include "lookahead/analysis/spectral.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/core/interruption.h"
#include "lookahead/core/validation.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/integrators/integrator_registry.h"

namespace lookahead {
namespace {

constexpr const char* kCaseBoundaryContext = "CaseBoundarySpec";

bool IsIntegratorName(const std::string& name) {
  const auto& names = IntegratorNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string JoinedIntegratorNames() {
  std::string joined;
  for (const std::string& name : IntegratorNames()) joined += (joined.empty() ? "" : ", ") + name;
  return joined;
}

LoopDiscretization Discretize(const BoundaryLoop& loop) {
  if (loop.integrator == "continuous") return {LoopScheme::kContinuous, 0.0};
  return {LoopSchemeForIntegrator(loop.integrator), loop.dt};
}

void ValidateRange(const std::string& field, const BoundaryRange& range) {
  RequirePositive(kCaseBoundaryContext, field + ".min", range.min);
  RequireFinite(kCaseBoundaryContext, field + ".max", range.max);
  if (!(range.max > range.min)) {
    ThrowInvalidArgument(kCaseBoundaryContext, field + ".max", FormatNumber(range.max),
                         "> " + field + ".min = " + FormatNumber(range.min) + " (a range)");
  }
  if (range.points < 2 || range.points > kMaxBoundaryRangePoints) {
    ThrowInvalidArgument(kCaseBoundaryContext, field + ".points", std::to_string(range.points),
                         ">= 2 and <= " + std::to_string(kMaxBoundaryRangePoints));
  }
}

void ValidateConfirmation(const BoundaryConfirmation& c, int k) {
  if (!c.enabled) return;
  const std::string p = "confirmation.";
  RequirePositive(kCaseBoundaryContext, p + "relative_offset", c.relative_offset);
  if (!(c.relative_offset < 1.0)) {
    ThrowInvalidArgument(kCaseBoundaryContext, p + "relative_offset",
                         FormatNumber(c.relative_offset), "< 1");
  }
  RequirePositive(kCaseBoundaryContext, p + "t_final", c.t_final);
  RequireNonNegative(kCaseBoundaryContext, p + "fit_start", c.fit_start);
  if (!(c.fit_start < c.t_final)) {
    ThrowInvalidArgument(kCaseBoundaryContext, p + "fit_start", FormatNumber(c.fit_start),
                         "< t_final");
  }
  RequireFinite(kCaseBoundaryContext, p + "perturbation", c.perturbation);
  if (c.perturbation == 0.0)
    ThrowInvalidArgument(kCaseBoundaryContext, p + "perturbation", "0", "!= 0");
  RequirePositive(kCaseBoundaryContext, p + "output_step", c.output_step);
  if (c.output < 0 || c.output >= k) {
    ThrowInvalidArgument(kCaseBoundaryContext, p + "output", std::to_string(c.output),
                         "in [0, " + std::to_string(k) + ")");
  }
  if (!(c.max_cost > 0.0)) {
    ThrowInvalidArgument(kCaseBoundaryContext, p + "max_cost", FormatNumber(c.max_cost), "> 0");
  }
  if (c.threads < 0) {
    ThrowInvalidArgument(kCaseBoundaryContext, p + "threads", std::to_string(c.threads), ">= 0");
  }
}

// What a confirming simulation needs: plant, target, lookahead, confirmation settings.
void ValidateCase(const CaseBoundarySpec& spec) {
  if (!spec.plant) ThrowInvalidArgument(kCaseBoundaryContext, "plant", "null", "set");
  const int k = spec.plant->input_dimension();
  RequireDimension(kCaseBoundaryContext, "target", spec.target.size(), k);
  RequireFinite(kCaseBoundaryContext, "target", spec.target);
  if (!IsIntegratorName(spec.lookahead.integrator.name)) {
    ThrowInvalidArgument(kCaseBoundaryContext, "lookahead.integrator.name",
                         "\"" + spec.lookahead.integrator.name + "\"",
                         "one of " + JoinedIntegratorNames());
  }
  ValidateConfirmation(spec.confirmation, k);
}

void ValidateSpec(const CaseBoundarySpec& spec, BoundaryParameter parameter) {
  ValidateCase(spec);
  if (parameter == BoundaryParameter::kHorizon) {
    RequirePositive(kCaseBoundaryContext, "alpha", spec.alpha);
    ValidateRange("T_range", spec.T_range);
  } else {
    RequirePositive(kCaseBoundaryContext, "T", spec.T);
    ValidateRange("alpha_range", spec.alpha_range);
  }
  if (spec.loops.empty())
    ThrowInvalidArgument(kCaseBoundaryContext, "loops", "empty", "at least one loop");
  for (std::size_t i = 0; i < spec.loops.size(); ++i) {
    const std::string field = "loops[" + std::to_string(i) + "]";
    const BoundaryLoop& loop = spec.loops[i];
    if (loop.integrator != "continuous" && !IsIntegratorName(loop.integrator)) {
      ThrowInvalidArgument(kCaseBoundaryContext, field + ".integrator",
                           "\"" + loop.integrator + "\"",
                           "continuous or one of " + JoinedIntegratorNames());
    }
    if (IsFixedStepIntegratorName(loop.integrator)) {
      RequirePositive(kCaseBoundaryContext, field + ".dt", loop.dt);
    }
    if (loop.sample_period) {
      RequirePositive(kCaseBoundaryContext, field + ".sample_period", *loop.sample_period);
    }
  }
}

// The indicator of a sampled row (sampled_loop_rest.h).
SampledLoopIndicator MakeSampledIndicator(const Plant& plant, const Equilibrium& point,
                                          const BoundaryLoop& loop) {
  return SampledLoopIndicator(plant, point, loop.integrator, loop.dt, *loop.sample_period);
}

std::vector<double> Grid(const BoundaryRange& range) {
  return range.logarithmic ? LogGrid(range.min, range.max, range.points)
                           : LinearGrid(range.min, range.max, range.points);
}

// Stages (right-hand sides) per step of a fixed-step scheme.
double StagesPerFixedStep(const std::string& fixed_step_name) {
  return IntegratorEntryOf(fixed_step_name).stages_per_step;
}

double EstimatedCost(const CaseBoundaryRow& row, double T, double t_final) {
  const IntegratorConfig& lookahead = row.lookahead.integrator;
  if (!IsFixedStepIntegratorName(lookahead.name)) return std::numeric_limits<double>::infinity();
  const double steps = lookahead.step_size
                           ? std::ceil(T / *lookahead.step_size)
                           : static_cast<double>(lookahead.step_count.value_or(100));
  const double lookahead_cost = steps * StagesPerFixedStep(lookahead.name);
  if (row.loop.sample_period) {  // one lookahead per sample, the plant between samples
    const double h = *row.loop.sample_period;
    return t_final / h *
           (lookahead_cost + std::ceil(h / row.loop.dt) * StagesPerFixedStep(row.loop.integrator));
  }
  return t_final / row.loop.dt * StagesPerFixedStep(row.loop.integrator) * lookahead_cost;
}

// The (T, alpha) of a row at parameter value p.
std::pair<double, double> At(const CaseBoundaryRow& row, double p) {
  return row.parameter == BoundaryParameter::kHorizon ? std::pair{p, row.alpha}
                                                      : std::pair{row.T, p};
}

// Why a row's crossings are not simulated, or empty when they are.
std::string SkipReason(const CaseBoundarySpec& spec, const CaseBoundaryRow& row, double p) {
  const BoundaryConfirmation& c = spec.confirmation;
  if (row.loop.sample_period && row.loop.integrator == "continuous") {
    return "not simulated: the exact plant flow between samples is an analysis device";
  }
  if (!row.loop.sample_period && row.discretization.scheme == LoopScheme::kContinuous) {
    return "not simulated: the continuous loop has no step";
  }
  if (IsExactLookahead(row.lookahead) && !c.simulate_exact_lookahead) {
    return "not simulated: the exact lookahead is an analysis device";
  }
  if (EstimatedCost(row, At(row, p * (1.0 + c.relative_offset)).first, c.t_final) > c.max_cost) {
    return "not simulated: above the cost budget";
  }
  return "";
}

CrossingCheck Confirm(const CaseBoundarySpec& spec, const CaseBoundaryRow& row,
                      const Crossing& crossing, ClosedLoopStabilityAnalyzer& analyzer) {
  CrossingCheck check;
  check.note = SkipReason(spec, row, crossing.location);
  if (!check.note.empty()) return check;
  const BoundaryConfirmation& c = spec.confirmation;
  check.below = crossing.location * (1.0 - c.relative_offset);
  check.above = crossing.location * (1.0 + c.relative_offset);
  auto simulated_rate = [&](double p) {
    const auto [T, alpha] = At(row, p);
    const ClosedLoopCaseRun run = RunClosedLoopCase(BoundaryCheckCase(spec, row.loop, T, alpha));
    return DeviationGrowthRate(run.result, spec.target(c.output), c.fit_start, c.output);
  };
  std::optional<SampledLoopIndicator> sampled;
  if (row.loop.sample_period) {
    sampled.emplace(MakeSampledIndicator(analyzer.plant(), analyzer.equilibrium(), row.loop));
  }
  auto predicted_rate = [&](double p) {
    const auto [T, alpha] = At(row, p);
    return sampled ? sampled->GrowthRate(analyzer, T, alpha)
                   : analyzer.GrowthRate(row.discretization, T, alpha);
  };
  check.growth_rate_below = simulated_rate(check.below);
  check.growth_rate_above = simulated_rate(check.above);
  check.predicted_below = predicted_rate(check.below);
  check.predicted_above = predicted_rate(check.above);
  // The envelope's sign must change as the indicator's does across the crossing.
  const bool below_unstable = crossing.direction < 0;
  check.confirmed = (check.growth_rate_below > 0.0) == below_unstable &&
                    (check.growth_rate_above > 0.0) == !below_unstable;
  check.simulated = true;
  return check;
}

// Fills every row's checks, the simulations spread over threads (each with its own analyzer).
void ConfirmAll(const CaseBoundarySpec& spec, const ClosedLoopStabilityAnalyzer& prototype,
                std::vector<CaseBoundaryRow>& rows) {
  if (!spec.confirmation.enabled) {
    for (CaseBoundaryRow& row : rows) {
      row.checks.assign(row.crossings.size(), CrossingCheck{});
      for (CrossingCheck& check : row.checks) {
        check.note = "not simulated: confirmation not requested";
      }
    }
    return;
  }
  std::vector<std::pair<std::size_t, std::size_t>> tasks;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    rows[r].checks.assign(rows[r].crossings.size(), CrossingCheck{});
    for (std::size_t c = 0; c < rows[r].crossings.size(); ++c) tasks.emplace_back(r, c);
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex mutex;
  const auto interruption = CurrentInterruption();  // the workers see the caller's stop
  auto worker = [&]() {
    const ForwardedInterruption forwarded(interruption);
    const std::unique_ptr<ClosedLoopStabilityAnalyzer> analyzer = prototype.Clone();
    for (std::size_t i = next++; i < tasks.size(); i = next++) {
      try {
        CaseBoundaryRow& row = rows[tasks[i].first];
        row.checks[tasks[i].second] = Confirm(spec, row, row.crossings[tasks[i].second], *analyzer);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  const unsigned wanted = spec.confirmation.threads > 0
                              ? static_cast<unsigned>(spec.confirmation.threads)
                              : std::max(1u, std::thread::hardware_concurrency());
  const unsigned threads = std::max(1u, std::min<unsigned>(wanted, tasks.size()));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool) thread.join();
  if (error) std::rethrow_exception(error);
}

std::vector<CaseBoundaryRow> Search(const CaseBoundarySpec& spec, BoundaryParameter parameter) {
  ValidateSpec(spec, parameter);
  const Equilibrium point =
      spec.equilibrium ? *spec.equilibrium : FindEquilibrium(*spec.plant, spec.target);
  ClosedLoopStabilityAnalyzer analyzer(*spec.plant, point, spec.lookahead);
  const bool in_T = parameter == BoundaryParameter::kHorizon;
  const std::vector<double> grid = Grid(in_T ? spec.T_range : spec.alpha_range);
  auto at = [&](double p) { return in_T ? std::pair{p, spec.alpha} : std::pair{spec.T, p}; };
  // The eigenvalues of J on the grid once; every loop's indicator follows from them.
  std::vector<ComplexVector> eigenvalues(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) {
    PollInterruption(kCaseBoundaryContext);
    const auto [T, alpha] = at(grid[i]);
    eigenvalues[i] = analyzer.JacobianEigenvalues(T, alpha);
  }
  std::vector<CaseBoundaryRow> rows;
  for (const BoundaryLoop& loop : spec.loops) {
    CaseBoundaryRow row;
    row.plant = spec.label.empty() ? spec.plant->name() : spec.label;
    row.parameter = parameter;
    row.alpha = spec.alpha;
    row.T = spec.T;
    row.loop = loop;
    row.discretization = Discretize(loop);
    row.lookahead = spec.lookahead;
    row.analytic = spec.analytic;
    std::optional<SampledLoopIndicator> sampled;
    if (loop.sample_period) sampled.emplace(MakeSampledIndicator(*spec.plant, point, loop));
    auto indicator = [&](double p) {
      PollInterruption(kCaseBoundaryContext);
      const auto [T, alpha] = at(p);
      return sampled ? sampled->SpectralRadius(analyzer, T, alpha) - 1.0
                     : analyzer.Indicator(row.discretization, T, alpha);
    };
    std::vector<double> values(grid.size());
    for (std::size_t i = 0; i < grid.size(); ++i) {
      values[i] = sampled ? indicator(grid[i])
                          : StabilityIndicator(row.discretization, eigenvalues[i]);
    }
    row.crossings = FindCrossingsFromSamples(indicator, grid, values, spec.search);
    rows.push_back(std::move(row));
  }
  ConfirmAll(spec, analyzer, rows);
  return rows;
}

}  // namespace

bool IsExactLookahead(const LookaheadSettings& lookahead) {
  return lookahead.derivative_method == "analytic";
}

std::string BoundaryParameterName(BoundaryParameter parameter) {
  return parameter == BoundaryParameter::kHorizon ? "T" : "alpha";
}

std::vector<CaseBoundaryRow> FindCaseBoundaries(const CaseBoundarySpec& spec) {
  return Search(spec, BoundaryParameter::kHorizon);
}

std::vector<CaseBoundaryRow> FindCaseBoundariesInAlpha(const CaseBoundarySpec& spec) {
  return Search(spec, BoundaryParameter::kAlpha);
}

ClosedLoopCase BoundaryCheckCase(const CaseBoundarySpec& spec, const BoundaryLoop& loop,
                                 double T, double alpha) {
  ValidateCase(spec);
  if (!IsFixedStepIntegratorName(loop.integrator)) {
    ThrowInvalidArgument(kCaseBoundaryContext, "loop.integrator", "\"" + loop.integrator + "\"",
                         "a fixed-step loop integrator (euler, rk4, odeint-rk4)");
  }
  RequirePositive(kCaseBoundaryContext, "loop.dt", loop.dt);
  const BoundaryConfirmation& c = spec.confirmation;
  const Equilibrium point =
      spec.equilibrium ? *spec.equilibrium : FindEquilibrium(*spec.plant, spec.target);
  ClosedLoopCase check;
  check.label = (spec.label.empty() ? spec.plant->name() : spec.label) + " check";
  check.plant = spec.plant;
  check.reference = std::make_shared<const ConstantReference>(spec.target);
  check.predictor.horizon = T;
  check.controller.gain = GainSchedule(alpha);
  check.simulation.loop = PaperLoopIntegratorConfig();
  check.simulation.loop.name = loop.integrator;
  check.simulation.loop.step_size = loop.dt;
  check.predictor.lookahead = spec.lookahead.integrator;
  check.predictor.derivative_method = spec.lookahead.derivative_method;
  check.x0 = point.x;
  check.x0(0) += c.perturbation;
  check.u0 = point.u;
  check.simulation.t_final = c.t_final;
  check.simulation.output_step = std::max(loop.dt, c.output_step);
  if (loop.sample_period) {
    RequirePositive(kCaseBoundaryContext, "loop.sample_period", *loop.sample_period);
    const double h = *loop.sample_period;
    check.simulation.sample_period = h;
    check.simulation.output_step = h * std::max(1.0, std::round(check.simulation.output_step / h));
  }
  return check;
}

}  // namespace lookahead
