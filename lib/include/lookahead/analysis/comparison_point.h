#pragma once
/// @file
/// Where a lookahead comparison is made. At a rest point of the plant (f(x, u) = 0 with the
/// input held) nothing moves over the horizon: every integrator returns g = h(x) exactly, every
/// error of g is 0 and a work-precision chart is degenerate. ChooseComparisonPoint detects such
/// a point and picks one where the state moves.

#include <string>

#include "lookahead/analysis/lookahead_comparison.h"
#include "lookahead/simulation/simulation_result.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// The motion of the state over the horizon, relative to its size:
/// T |f(t, x, u)|_inf / max(1, |x|_inf). A first-order estimate of how far the lookahead
/// moves the state; 0 at a rest point.
double RelativeMotionOverHorizon(const Plant& plant, const LookaheadPoint& point);

/// The point of a comparison and why it was chosen.
struct ComparisonPointChoice {
  LookaheadPoint point;         ///< the point compared
  /// "initial point", "closed-loop sample" (the first sample of the given run whose state
  /// moves), or "initial state with the input moved" (u0_j + 0.1 max(1, |u0_j|)).
  std::string source;
  bool initial_at_rest = false;  ///< the initial point's motion is at most the tolerance
  double initial_motion = 0.0;   ///< RelativeMotionOverHorizon at the initial point
  double motion = 0.0;           ///< the same at the point compared
  /// Empty when the initial point moves; else one line saying that it is a rest point and
  /// which point is compared instead (or that no moving point was found).
  std::string note;
};

/// The motion below which a point counts as a rest point.
inline constexpr double kRestPointMotion = 1e-6;

/// The initial point when its state moves (RelativeMotionOverHorizon > rest_motion); else
/// the first sample (t_i, x_i, u_i) of `run` (may be null: the case's closed loop) that moves,
/// with the initial horizon; else the initial state with the input moved by 0.1 max(1, |u0_j|)
/// in each component, if that moves; else the initial point, with a note that nothing moves.
ComparisonPointChoice ChooseComparisonPoint(const Plant& plant, const LookaheadPoint& initial,
                                            const SimulationResult* run,
                                            double rest_motion = kRestPointMotion);

/// True when every row that did not diverge has an error of g at most `floor` (and there is
/// such a row): the comparison cannot tell the integrators apart (a rest point, or a horizon
/// too short for any integrator to err).
bool ErrorsOfGAtRoundingLevel(const LookaheadComparison& comparison,
                              double floor = LookaheadComparisonConfig{}.round_off_floor);

}  // namespace lookahead
