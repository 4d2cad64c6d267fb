#include "lookahead/analysis/tracking_boundary.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "lookahead/analysis/envelope_growth_rate.h"
#include "lookahead/analysis/parameter_grid.h"
#include "lookahead/analysis/tracking_lyapunov.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/core/interruption.h"
#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

constexpr const char* kTrackingBoundaryContext = "FindTrackingBoundaries";
// The divergence bound of ComputeTrackingLyapunovExponents (|z|_inf).
constexpr double kTrackingDivergenceBound = 1e12;

void ValidateTrackingRange(const std::string& field, const BoundaryRange& range) {
  RequirePositive(kTrackingBoundaryContext, field + ".min", range.min);
  RequireFinite(kTrackingBoundaryContext, field + ".max", range.max);
  if (!(range.max > range.min)) {
    ThrowInvalidArgument(kTrackingBoundaryContext, field + ".max", FormatNumber(range.max),
                         "> " + field + ".min = " + FormatNumber(range.min));
  }
  if (range.points < 2 || range.points > kMaxBoundaryRangePoints) {
    ThrowInvalidArgument(kTrackingBoundaryContext, field + ".points",
                         std::to_string(range.points),
                         ">= 2 and <= " + std::to_string(kMaxBoundaryRangePoints));
  }
}

void ValidateTrackingSpec(const TrackingBoundarySpec& spec) {
  RequirePositive(kTrackingBoundaryContext, "alpha", spec.alpha);
  RequirePositive(kTrackingBoundaryContext, "T", spec.T);
  ValidateTrackingRange("T_range", spec.T_range);
  ValidateTrackingRange("alpha_range", spec.alpha_range);
  if (spec.threads < 0) {
    ThrowInvalidArgument(kTrackingBoundaryContext, "threads", std::to_string(spec.threads),
                         ">= 0");
  }
  const TrackingConfirmation& c = spec.confirmation;
  if (!c.enabled) return;
  if (!(c.relative_offset > 0.0 && c.relative_offset < 1.0)) {
    ThrowInvalidArgument(kTrackingBoundaryContext, "confirmation.relative_offset",
                         FormatNumber(c.relative_offset), "in (0, 1)");
  }
  if (!std::isfinite(c.perturbation) || c.perturbation == 0.0) {
    ThrowInvalidArgument(kTrackingBoundaryContext, "confirmation.perturbation",
                         FormatNumber(c.perturbation), "finite and != 0");
  }
  if (!(c.fit_start >= 0.0 && c.fit_start < spec.base.simulation.t_final)) {
    ThrowInvalidArgument(kTrackingBoundaryContext, "confirmation.fit_start",
                         FormatNumber(c.fit_start),
                         "in [0, t_final = " + FormatNumber(spec.base.simulation.t_final) + ")");
  }
}

std::vector<double> TrackingGrid(const BoundaryRange& range) {
  return range.logarithmic ? LogGrid(range.min, range.max, range.points)
                           : LinearGrid(range.min, range.max, range.points);
}

// Calls task(i) for i in [0, count) on `threads` threads, the caller's interruption forwarded.
void ForEachIndexInParallel(std::size_t count, int threads, const std::function<void(std::size_t)>& task) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex mutex;
  const auto interruption = CurrentInterruption();
  auto worker = [&]() {
    const ForwardedInterruption forwarded(interruption);
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        task(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        next = count;
      }
    }
  };
  const unsigned wanted = threads > 0 ? static_cast<unsigned>(threads)
                                      : std::max(1u, std::thread::hardware_concurrency());
  const unsigned used = std::max(1u, std::min<unsigned>(wanted, static_cast<unsigned>(count)));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < used; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool) thread.join();
  if (error) std::rethrow_exception(error);
}

TrackingCrossingCheck ConfirmTrackingCrossing(const TrackingBoundarySpec& spec, const TrackingBoundaryRow& row,
                              const Crossing& crossing) {
  TrackingCrossingCheck check;
  const TrackingConfirmation& c = spec.confirmation;
  check.below = crossing.location * (1.0 - c.relative_offset);
  check.above = crossing.location * (1.0 + c.relative_offset);
  const bool in_T = row.parameter == BoundaryParameter::kHorizon;
  auto T_at = [&](double p) { return in_T ? p : row.T; };
  auto alpha_at = [&](double p) { return in_T ? row.alpha : p; };
  check.growth_rate_below =
      TrackingPerturbationGrowthRate(spec.base, T_at(check.below), alpha_at(check.below), c);
  check.growth_rate_above =
      TrackingPerturbationGrowthRate(spec.base, T_at(check.above), alpha_at(check.above), c);
  check.exponent_below =
      LargestTrackingExponent(spec.base, spec.window, T_at(check.below), alpha_at(check.below));
  check.exponent_above =
      LargestTrackingExponent(spec.base, spec.window, T_at(check.above), alpha_at(check.above));
  const bool below_unstable = crossing.direction < 0;
  check.confirmed = (check.growth_rate_below > 0.0) == below_unstable &&
                    (check.growth_rate_above > 0.0) == !below_unstable;
  check.simulated = true;
  return check;
}

}  // namespace

ClosedLoopCase TrackingCaseAt(const ClosedLoopCase& base, double T, double alpha) {
  ClosedLoopCase c = base;
  c.predictor.horizon = T;
  c.controller.gain = GainSchedule(alpha);
  return c;
}

double LargestTrackingExponent(const ClosedLoopCase& base, const std::array<double, 2>& window,
                               double T, double alpha) {
  const ClosedLoopCase c = TrackingCaseAt(base, T, alpha);
  // The QR over [0, b] and over [0, a]: their difference is lambda_1 over [a, b] with the
  // orthonormal basis already aligned at a (the warm-up), free of Q_0 = I's transient.
  const TrackingLyapunovExponents full = ComputeTrackingLyapunovExponents(c, {0.0, window[1]});
  if (full.exponents.size() == 0) {
    return std::log(kTrackingDivergenceBound) / std::max(full.window_end, full.step);
  }
  auto sum = [](const TrackingLyapunovExponents& e) {
    return e.exponents[0] * (e.window_end - e.window_start);
  };
  if (full.diverged || window[0] < full.step) return full.exponents[0];
  const TrackingLyapunovExponents head = ComputeTrackingLyapunovExponents(c, {0.0, window[0]});
  const double length = full.window_end - head.window_end;
  if (head.exponents.size() == 0 || !(length > 0.0)) return full.exponents[0];
  return (sum(full) - sum(head)) / length;
}

Matrix LargestTrackingExponentMap(const ClosedLoopCase& base, const std::array<double, 2>& window,
                                  const std::vector<double>& T, const std::vector<double>& alpha,
                                  int threads) {
  Matrix values(static_cast<Eigen::Index>(T.size()), static_cast<Eigen::Index>(alpha.size()));
  const std::size_t columns = alpha.size();
  ForEachIndexInParallel(T.size() * columns, threads, [&](std::size_t index) {
    const std::size_t i = index / columns, j = index % columns;
    values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
        LargestTrackingExponent(base, window, T[i], alpha[j]);
  });
  return values;
}

double TrackingPerturbationGrowthRate(const ClosedLoopCase& base, double T, double alpha,
                                      const TrackingConfirmation& confirmation) {
  ClosedLoopCase nominal = TrackingCaseAt(base, T, alpha);
  const int n = nominal.plant->state_dimension();
  if (nominal.x0.size() == 0) nominal.x0 = Vector::Zero(n);
  ClosedLoopCase perturbed = nominal;
  perturbed.x0[0] += confirmation.perturbation;
  const SimulationResult a = RunClosedLoopCase(nominal).result;
  SimulationResult difference = RunClosedLoopCase(perturbed).result;
  const auto samples = std::min(a.outputs.rows(), difference.outputs.rows());
  difference.time.resize(static_cast<std::size_t>(samples));
  difference.outputs = (difference.outputs.topRows(samples) - a.outputs.topRows(samples)).eval();
  return DeviationGrowthRate(difference, 0.0, confirmation.fit_start, confirmation.output);
}

TrackingBoundaryRow FindTrackingBoundary(const TrackingBoundarySpec& spec,
                                         BoundaryParameter parameter) {
  ValidateTrackingSpec(spec);
  TrackingBoundaryRow row;
  row.parameter = parameter;
  row.alpha = spec.alpha;
  row.T = spec.T;
  const bool in_T = parameter == BoundaryParameter::kHorizon;
  row.grid = TrackingGrid(in_T ? spec.T_range : spec.alpha_range);
  auto indicator = [&](double p) {
    return LargestTrackingExponent(spec.base, spec.window, in_T ? p : spec.T,
                                   in_T ? spec.alpha : p);
  };
  row.largest_exponent.assign(row.grid.size(), 0.0);
  ForEachIndexInParallel(row.grid.size(), spec.threads,
                  [&](std::size_t i) { row.largest_exponent[i] = indicator(row.grid[i]); });
  row.crossings = FindCrossingsFromSamples(indicator, row.grid, row.largest_exponent, spec.search);
  row.checks.assign(row.crossings.size(), TrackingCrossingCheck{});
  if (spec.confirmation.enabled) {
    ForEachIndexInParallel(row.crossings.size(), spec.threads, [&](std::size_t i) {
      row.checks[i] = ConfirmTrackingCrossing(spec, row, row.crossings[i]);
    });
  }
  return row;
}

Vector TrackingMeanTarget(const ClosedLoopCase& base, const std::array<double, 2>& window) {
  if (const auto* sine = dynamic_cast<const SinusoidReference*>(base.reference.get())) {
    return sine->offset();
  }
  if (!(window[1] > window[0])) {
    ThrowInvalidArgument("TrackingMeanTarget", "window[1]", FormatNumber(window[1]),
                         "> window[0] = " + FormatNumber(window[0]));
  }
  constexpr int kIntervals = 1000;
  const int k = base.reference->dimension();
  Vector sum = Vector::Zero(k), r(k);
  for (int i = 0; i <= kIntervals; ++i) {
    base.reference->Value(window[0] + (window[1] - window[0]) * i / kIntervals, r);
    sum += (i == 0 || i == kIntervals ? 0.5 : 1.0) * r;
  }
  return sum / kIntervals;
}

std::vector<TrackingBoundaryRow> FindTrackingBoundaries(const TrackingBoundarySpec& spec) {
  return {FindTrackingBoundary(spec, BoundaryParameter::kHorizon),
          FindTrackingBoundary(spec, BoundaryParameter::kAlpha)};
}

}  // namespace lookahead
