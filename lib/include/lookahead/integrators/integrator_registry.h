#pragma once
/// @file
/// The integrators by name, one entry each: whether the scheme steps fixed or adaptively, its
/// order, the scheme of a loop step it makes, its forward sensitivities, what its plant must
/// provide and its factory. Every property a front-end or an analysis needs is read from here
/// (IntegratorNames, IsFixedStepIntegratorName, the fitted-order expectations, the loop
/// Jacobian's scheme), never decided by comparing names: a new scheme is one new entry.

#include <memory>
#include <string>
#include <vector>

namespace lookahead {

class Integrator;
struct IntegratorConfig;

/// How a loop step is discretised (the one-step map whose stability is analysed).
enum class LoopScheme {
  kContinuous,   ///< the exact flow of z' = F(z) (the dt -> 0 limit; adaptive loop integrators)
  kEuler,        ///< forward Euler with step dt (the paper's loop)
  kRungeKutta4,  ///< classical RK4 with step dt (rk4, odeint-rk4)
};

/// One integrator of the toolkit.
struct IntegratorEntry {
  std::string name;  ///< its IntegratorConfig::name, e.g. "rk4"
  /// True for a fixed-step scheme (reads step_size or step_count); false for an adaptive one
  /// (reads rtol, atol, max_steps, sensitivity_error_control).
  bool fixed_step = true;
  /// The order of accuracy: for a fixed-step scheme its global order p (error O(h^p), the
  /// order step halving must fit); for an adaptive one the highest order of its formulas
  /// (CVODES BDF 5, Adams 12; 0: unbounded, Bulirsch-Stoer's extrapolation).
  int order = 1;
  /// Right-hand-side evaluations per step of a fixed-step scheme (0 for an adaptive one).
  int stages_per_step = 0;
  /// The one-step map of a loop step it makes: its own for a fixed-step scheme, kContinuous for
  /// an adaptive one (its step follows a tolerance, so the continuous analysis applies).
  LoopScheme loop_scheme = LoopScheme::kContinuous;
  /// True when it integrates the forward sensitivities dx/dx0 and dx/du with the state.
  bool forward_sensitivities = true;
  /// True when it needs the plant's model in extended precision (reference-mp).
  bool needs_extended_precision_model = false;
  /// Makes the integrator of a config of this name (validated by MakeIntegrator).
  std::unique_ptr<Integrator> (*make)(const IntegratorConfig& config) = nullptr;
};

/// Every integrator, in the order IntegratorNames() lists them.
const std::vector<IntegratorEntry>& IntegratorRegistry();

/// The entry named `name`, or nullptr when there is none.
const IntegratorEntry* FindIntegratorEntry(const std::string& name);

/// The entry named `name`.
/// @throws std::invalid_argument "Invalid IntegratorConfig: name = \"x\"; must be one of ...".
const IntegratorEntry& IntegratorEntryOf(const std::string& name);

/// "continuous", "euler" or "rk4".
std::string LoopSchemeName(LoopScheme scheme);

}  // namespace lookahead
