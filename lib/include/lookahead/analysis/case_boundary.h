#pragma once
/// @file
/// The stability boundary of a case: every horizon T* (or speed-up alpha*) at which the closed
/// loop of any plant, at an equilibrium for a constant target, turns stable or unstable, for
/// the continuous loop and for simulated loops (loop integrator and step), with a given
/// lookahead (integrator, steps or tolerance, derivative method). One call searches a grid of
/// the parameter for sign changes of the loop's stability indicator (max Re lambda(J) for the
/// continuous loop, rho(R(dt J)) - 1 for a fixed-step one; closed_loop_stability.h), refines
/// each with TOMS 748 (boundary_search.h) and, when asked, confirms each crossing by simulating
/// the closed loop just below and just above it: the fitted growth rates of the deviation's
/// envelope (envelope_growth_rate.h) must have opposite signs, the unstable side growing.
///
/// Rows and their JSON (reporting/case_boundary_report.h) are the `boundaries` rows of the
/// stability_boundary study.

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lookahead/analysis/boundary_search.h"
#include "lookahead/analysis/closed_loop_stability.h"
#include "lookahead/analysis/discrete_step_jacobian.h"
#include "lookahead/analysis/equilibrium.h"
#include "lookahead/core/types.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// One loop whose boundary is searched.
struct BoundaryLoop {
  /// The paper's loop: euler, dt = 0.01, not sampled.
  BoundaryLoop() = default;
  /// A loop of integrator and step dt, sampled-data when sample_period is set.
  BoundaryLoop(std::string integrator_name, double step,
               std::optional<double> sample = std::nullopt)
      : integrator(std::move(integrator_name)), dt(step), sample_period(sample) {}

  /// "continuous" (the exact flow of z' = F(z), the dt -> 0 limit) or a loop integrator name
  /// (IntegratorNames()): euler is analysed as forward Euler, rk4 and odeint-rk4 as RK4, both
  /// with step dt; an adaptive integrator is analysed as the continuous loop.
  std::string integrator = "euler";
  double dt = 0.01;  ///< the loop step, > 0 for a fixed-step integrator; ignored otherwise
  /// The sampled-data loop when set (> 0): the controller updates every sample_period h with
  /// u held in between, and `integrator` moves the plant over each sample ("continuous": its
  /// exact flow; a fixed-step name: that scheme with step dt, a whole number of steps per
  /// sample). Analysed by the one-sample map's exact Jacobian at rest (sampled_loop_rest.h):
  /// indicator rho(M) - 1, growth rate ln(rho(M)) / h.
  std::optional<double> sample_period;
};

/// The most points of a BoundaryRange: each is one closed-loop stability evaluation, and
/// 100,000 resolve crossings 10^-5 of the range apart (a case file's limit too).
inline constexpr int kMaxBoundaryRangePoints = 100000;

/// An interval of the searched parameter and its grid. Crossings closer together than the
/// grid spacing are not seen (FindCrossings): choose points accordingly.
struct BoundaryRange {
  double min = 0.02;        ///< > 0
  double max = 10.0;        ///< > min
  int points = 240;         ///< >= 2, <= kMaxBoundaryRangePoints
  bool logarithmic = true;  ///< LogGrid, else LinearGrid (parameter_grid.h)
};

/// The simulations that confirm each crossing p*: the closed loop at p* (1 - relative_offset)
/// and p* (1 + relative_offset), started from the equilibrium with x_1 moved by perturbation,
/// recorded every max(dt, output_step) and fitted over t >= fit_start (DeviationGrowthRate of
/// output `output`).
struct BoundaryConfirmation {
  /// Simulate each crossing's two sides (off by default: the rows then carry the analysis alone).
  bool enabled = false;
  double relative_offset = 0.02;  ///< in (0, 1)
  double t_final = 60.0;          ///< > 0
  double fit_start = 20.0;        ///< in [0, t_final)
  double perturbation = 1e-6;     ///< finite and != 0
  double output_step = 0.01;      ///< > 0
  int output = 0;                 ///< in [0, k)
  /// A row is not simulated when its estimated cost, t_final / dt x loop stages x lookahead
  /// steps x lookahead stages (right-hand sides of the plant), exceeds this; an adaptive
  /// lookahead's cost is unknown in advance and counts as infinite. > 0.
  double max_cost = std::numeric_limits<double>::infinity();
  /// The exact (analytic, LTI-only) lookahead is an analysis device; its rows are simulated
  /// only when this is set.
  bool simulate_exact_lookahead = false;
  int threads = 0;  ///< simulations run side by side; 0: std::thread::hardware_concurrency()
};

/// What is searched: a plant at an operating point, a controller, the loops and the lookahead.
struct CaseBoundarySpec {
  std::string label;                   ///< the rows' "plant"; empty: plant->name()
  std::shared_ptr<const Plant> plant;  ///< required; shared with the confirming simulations
  Vector target;                       ///< the constant reference r, size k
  /// The operating point (x*, u*); empty: FindEquilibrium(*plant, target).
  std::optional<Equilibrium> equilibrium;
  double alpha = 1.0;  ///< the speed-up of a search in T, > 0
  double T = 1.0;      ///< the horizon of a search in alpha, > 0
  /// One row per loop, in this order.
  std::vector<BoundaryLoop> loops = {{"continuous", 0.0}, {"euler", 0.01}};
  /// The controller's lookahead (default the paper's: Euler, 100 steps, exact discrete
  /// derivative); derivative_method "analytic" is the exact LTI lookahead.
  LookaheadSettings lookahead{ClosedLoopCase::PaperLookaheadIntegratorConfig(), "integrator"};
  BoundaryRange T_range;                          ///< searched by FindCaseBoundaries
  BoundaryRange alpha_range{0.1, 100.0, 240, true};  ///< searched by FindCaseBoundariesInAlpha
  BoundarySearchOptions search;  ///< the refinement (default: 1e-12 absolute)
  /// A known value of the boundary (e.g. a closed form) reported beside the rows.
  std::optional<double> analytic;
  /// The simulations that confirm each crossing (off by default).
  BoundaryConfirmation confirmation;
};

/// The parameter a row's crossings are in.
enum class BoundaryParameter { kHorizon, kAlpha };

/// "T" or "alpha".
std::string BoundaryParameterName(BoundaryParameter parameter);

/// The confirming simulations of one crossing p*.
struct CrossingCheck {
  /// The two sides were simulated (false: see note).
  bool simulated = false;
  std::string note;  ///< why not, when not simulated
  /// Below the crossing: the parameter p* (1 - relative_offset), the envelope growth rate simulated
  /// there (DeviationGrowthRate, 1/s) and the one the linearisation predicts
  /// (ClosedLoopStabilityAnalyzer::GrowthRate).
  ///@{
  double below = 0.0, growth_rate_below = 0.0, predicted_below = 0.0;  ///< at p* (1 - offset)
  ///@}
  /// Above the crossing: the parameter p* (1 + relative_offset), the envelope growth rate simulated
  /// there (1/s) and the one the linearisation predicts.
  ///@{
  double above = 0.0, growth_rate_above = 0.0, predicted_above = 0.0;  ///< at p* (1 + offset)
  ///@}
  /// The simulated rates have the signs the crossing's direction implies (unstable side > 0).
  bool confirmed = false;
};

/// The boundary of one loop.
struct CaseBoundaryRow {
  std::string plant;  ///< CaseBoundarySpec::label or the plant's name
  /// The parameter searched: the horizon T or the gain alpha.
  BoundaryParameter parameter = BoundaryParameter::kHorizon;
  double alpha = 1.0;  ///< fixed in a search in T
  double T = 1.0;      ///< fixed in a search in alpha
  /// The loop of CaseBoundarySpec::loops this row is for.
  BoundaryLoop loop;
  LoopDiscretization discretization;  ///< how the loop is analysed
  /// The controller's lookahead (CaseBoundarySpec::lookahead).
  LookaheadSettings lookahead;
  std::vector<Crossing> crossings;   ///< increasing
  std::optional<double> analytic;    ///< CaseBoundarySpec::analytic
  std::vector<CrossingCheck> checks;  ///< one per crossing
};

/// Every crossing in T over spec.T_range at alpha = spec.alpha, one row per loop of spec.loops,
/// each crossing confirmed by simulation when spec.confirmation.enabled. The eigenvalues of J on
/// the grid are computed once for all loops. The grid, the refinement and the confirming
/// simulations poll the interruption check installed on the calling thread (interruption.h;
/// the confirmation's worker threads see its stop, the calling thread calls it).
/// @throws std::invalid_argument naming the field (e.g. "T_range.min", "loops[1].integrator",
///   "lookahead.integrator.name") on a bad spec; what FindEquilibrium, the analysis or the
///   simulations throw; InterruptedError when the installed interruption check asks to stop.
std::vector<CaseBoundaryRow> FindCaseBoundaries(const CaseBoundarySpec& spec);

/// As FindCaseBoundaries, in alpha over spec.alpha_range at T = spec.T.
std::vector<CaseBoundaryRow> FindCaseBoundariesInAlpha(const CaseBoundarySpec& spec);

/// True when the lookahead is the exact LTI one (derivative_method "analytic"), not simulated.
bool IsExactLookahead(const LookaheadSettings& lookahead);

/// The tracking case a confirming simulation runs at (T, alpha) with `loop`: spec's plant,
/// constant reference spec.target, lookahead and confirmation settings (x0 = x* + perturbation
/// e_1, u0 = u*, t_final, output step max(dt, output_step), error window [0, t_final]). A
/// sampled loop runs in sampled-data mode, its output step the nearest whole number (>= 1) of
/// samples to that.
/// @throws std::invalid_argument as FindCaseBoundaries.
ClosedLoopCase BoundaryCheckCase(const CaseBoundarySpec& spec, const BoundaryLoop& loop,
                                 double T, double alpha);

}  // namespace lookahead
