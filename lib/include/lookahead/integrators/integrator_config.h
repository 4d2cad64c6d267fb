#pragma once
/// @file
/// Plain configuration of an integrator, with in-class defaults, and the factory by name.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lookahead/integrators/integrator.h"

namespace lookahead {

/// Settings for MakeIntegrator. Fixed-step schemes read step_size or step_count (at most one
/// may be set; neither means step_count = 100, the paper's step count); adaptive schemes read
/// rtol, atol, max_steps, sensitivity_error_control (odeint-bulirsch-stoer takes only true;
/// reference-mp runs at rtol, atol and checks itself at 100 times both: give it 1e-26 or less
/// for a reference).
struct IntegratorConfig {
  /// The scheme, one of IntegratorNames() (default euler: the paper's lookahead with 100 steps).
  std::string name = "euler";
  /// Fixed step h > 0: steps at t0 + i h, the last one shortened to land on t1.
  std::optional<double> step_size;
  /// Fixed step count N >= 1 per Advance call: h = (t1 - t0) / N.
  std::optional<int> step_count;
  double rtol = 1e-8;  ///< relative tolerance, > 0
  double atol = 1e-10;  ///< absolute tolerance, > 0
  long max_steps = 100000;  ///< internal step limit per Advance call, >= 1
  bool sensitivity_error_control = true;  ///< sensitivities under error control (CVODES, odeint)
};

/// The valid names: euler, rk4, cvodes-bdf, cvodes-adams, odeint-rk4, odeint-dopri5,
/// odeint-rk78, odeint-bulirsch-stoer, reference-mp.
const std::vector<std::string>& IntegratorNames();

/// True for the fixed-step names (euler, rk4, odeint-rk4).
bool IsFixedStepIntegratorName(const std::string& name);

/// True when the scheme reads rtol and atol: the adaptive ones. A fixed-step scheme reads
/// step_size or step_count instead; every front-end refuses a tolerance given for one.
bool IntegratorReadsTolerances(const std::string& name);

/// Checks the config; @throws std::invalid_argument naming the bad field and its value (an
/// unknown name lists the valid ones). A setting the scheme does not read is refused, not
/// ignored: step_size or step_count on an adaptive scheme; rtol, atol, max_steps or
/// sensitivity_error_control other than the defaults on a fixed-step scheme
/// (IntegratorReadsTolerances, the registry's fixed_step); sensitivity_error_control = false on
/// odeint-bulirsch-stoer.
void ValidateIntegratorConfig(const IntegratorConfig& config);

/// Creates the integrator named by config.name.
/// @throws std::invalid_argument as ValidateIntegratorConfig.
std::unique_ptr<Integrator> MakeIntegrator(const IntegratorConfig& config);

}  // namespace lookahead
