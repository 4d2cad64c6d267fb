#pragma once
/// @file
/// The stability boundary of a tracking run: where, along a non-constant reference, the loop
/// turns from attracting its neighbouring runs to repelling them. The indicator is the largest
/// finite-time Lyapunov exponent of the simulated loop over a window (tracking_lyapunov.h),
/// lambda_1(T, alpha): on a grid of T at fixed alpha and of alpha at fixed T its sign changes
/// are bracketed and refined (FindCrossingsFromSamples, boundary_search.h), and each crossing p*
/// is confirmed by simulating the loop at p* (1 - offset) and p* (1 + offset): twice, from x0
/// and from x0 + perturbation e_1, the growth rate of the envelope of the difference of the two
/// runs' outputs (DeviationGrowthRate, envelope_growth_rate.h) must change sign as lambda_1
/// does. The difference of two runs, not r - y: a stable tracking run keeps a periodic error of
/// its own (the lookahead's lag), whose envelope neither grows nor decays; a perturbation of it
/// does one or the other, at the rate lambda_1.
///
/// On an LTI plant the loop's step Jacobian does not depend on the run, so the tracking
/// boundary is the one at rest (case_boundary.h) up to the window's transient term O(1/(b-a)).

#include <array>
#include <string>
#include <vector>

#include "lookahead/analysis/boundary_search.h"
#include "lookahead/analysis/case_boundary.h"
#include "lookahead/core/types.h"
#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead {

/// The simulations that confirm a tracking crossing.
struct TrackingConfirmation {
  bool enabled = true;            ///< simulate each crossing's two sides
  double relative_offset = 0.02;  ///< the sides p* (1 -+ offset), in (0, 1)
  double perturbation = 1e-7;     ///< added to x0's first entry in the second run, != 0
  /// The envelope is fitted over t >= fit_start (in [0, base.t_final)).
  double fit_start = 5.0;
  int output = 0;  ///< the output whose difference is fitted, in [0, p)
};

/// What is searched.
struct TrackingBoundarySpec {
  /// The tracking case: plant, (non-constant) reference, loop, lookahead, x0, u0, t_final,
  /// preview. Its predictor.horizon and controller.gain are replaced at each point (alpha
  /// constant).
  ClosedLoopCase base;
  /// The exponents' window [a, b], 0 <= a < b <= base.simulation.t_final.
  std::array<double, 2> window{5.0, 35.0};
  double alpha = 1.0;  ///< the speed-up of the search in T, > 0
  double T = 1.0;      ///< the horizon of the search in alpha, > 0
  BoundaryRange T_range{0.05, 3.0, 30, true};       ///< searched at alpha
  BoundaryRange alpha_range{1.0, 20.0, 30, true};   ///< searched at T
  /// The refinement: each evaluation is a run, so the default stops at 1e-4 relative.
  BoundarySearchOptions search{0.0, 1e-4, 60, false};
  /// The confirming simulations (on by default).
  TrackingConfirmation confirmation;
  int threads = 0;  ///< grid points evaluated side by side; 0: hardware_concurrency()
};

/// The two simulations of one crossing p*.
struct TrackingCrossingCheck {
  bool simulated = false;  ///< the two sides were simulated
  /// Below the crossing: the parameter, the simulated growth rate of the runs' difference
  /// (1/s) and the largest exponent there (1/s).
  ///@{
  double below = 0.0, growth_rate_below = 0.0, exponent_below = 0.0;  ///< at p* (1 - offset)
  ///@}
  /// Above the crossing: the parameter, the simulated growth rate and the largest exponent.
  ///@{
  double above = 0.0, growth_rate_above = 0.0, exponent_above = 0.0;  ///< at p* (1 + offset)
  ///@}
  bool confirmed = false;  ///< the simulated rates' signs are those the crossing implies
};

/// The tracking boundary in one parameter.
struct TrackingBoundaryRow {
  BoundaryParameter parameter = BoundaryParameter::kHorizon;  ///< T or alpha searched
  double alpha = 1.0;  ///< fixed in a search in T
  double T = 1.0;      ///< fixed in a search in alpha
  std::vector<double> grid;              ///< the searched grid
  std::vector<double> largest_exponent;  ///< lambda_1 on the grid, 1/s
  std::vector<Crossing> crossings;       ///< increasing; direction +1: tracking lost as p grows
  std::vector<TrackingCrossingCheck> checks;  ///< one per crossing
};

/// base with horizon T and constant speed-up alpha.
/// @param base the case; @param T the horizon, s; @param alpha the speed-up.
ClosedLoopCase TrackingCaseAt(const ClosedLoopCase& base, double T, double alpha);

/// The indicator: lambda_1 of TrackingCaseAt(base, T, alpha) over window [a, b], with the QR
/// started at t = 0 and its sums counted over [a, b] only (the largest sum over [0, b] minus the
/// largest over [0, a]): [0, a] is a warm-up that aligns the basis, so the Q_0 = I transient,
/// which biases short windows upwards on a non-normal loop, is left out. A run that leaves
/// the divergence bound before the window ends gives the exponent of what it ran; one that
/// leaves it before the window starts gives ln(1e12) / (time reached), a lower bound of its
/// growth rate (positive).
/// @param base the case; @param window [a, b], s; @param T the horizon; @param alpha the speed-up.
/// @throws std::invalid_argument as ComputeTrackingLyapunovExponents.
double LargestTrackingExponent(const ClosedLoopCase& base, const std::array<double, 2>& window,
                               double T, double alpha);

/// lambda_1 at every (T[i], alpha[j]) (rows T, columns alpha), the points evaluated on
/// `threads` threads (0: hardware_concurrency()); results do not depend on the thread count.
/// @param base the case; @param window the exponents' window; @param T the horizons;
/// @param alpha the speed-ups; @param threads the threads.
/// @throws std::invalid_argument as LargestTrackingExponent; InterruptedError on a stop.
Matrix LargestTrackingExponentMap(const ClosedLoopCase& base, const std::array<double, 2>& window,
                                  const std::vector<double>& T, const std::vector<double>& alpha,
                                  int threads = 0);

/// The tracking boundary in T at spec.alpha and in alpha at spec.T (the rows in that order),
/// each crossing confirmed when spec.confirmation.enabled.
/// @param spec what is searched.
/// @throws std::invalid_argument naming the field ("T_range.min", "window[1]",
///   "confirmation.fit_start", ...); what the runs throw; InterruptedError on a stop.
std::vector<TrackingBoundaryRow> FindTrackingBoundaries(const TrackingBoundarySpec& spec);

/// One of the two searches of FindTrackingBoundaries.
/// @param spec what is searched; @param parameter kHorizon: in T at spec.alpha, kAlpha: in alpha
///   at spec.T.
/// @throws as FindTrackingBoundaries.
TrackingBoundaryRow FindTrackingBoundary(const TrackingBoundarySpec& spec,
                                         BoundaryParameter parameter);

/// The growth rate (1/s) of the envelope of y_b - y_a (output `output`) over t >= fit_start,
/// where a runs TrackingCaseAt(base, T, alpha) from x0 and b from x0 + perturbation e_1.
/// @param base the case; @param T the horizon; @param alpha the speed-up;
/// @param confirmation perturbation, fit_start and output.
/// @throws std::invalid_argument as RunClosedLoopCase and DeviationGrowthRate.
double TrackingPerturbationGrowthRate(const ClosedLoopCase& base, double T, double alpha,
                                      const TrackingConfirmation& confirmation);

/// The mean target of a tracking case, where its boundary at rest is computed: a sinusoid's
/// offset, otherwise the mean of r(t) over window (trapezoid rule on 1000 intervals).
/// @param base the case (its reference); @param window [a, b], s, a < b.
/// @throws std::invalid_argument when window is not an interval.
Vector TrackingMeanTarget(const ClosedLoopCase& base, const std::array<double, 2>& window);

}  // namespace lookahead
