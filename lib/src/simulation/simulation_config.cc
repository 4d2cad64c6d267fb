#include "lookahead/simulation/simulation_config.h"

#include <cmath>
#include <limits>

#include "lookahead/core/validation.h"

namespace lookahead {

void ValidateSimulationConfig(const SimulationConfig& config) {
  constexpr const char* kContext = "SimulationConfig";
  RequireFinite(kContext, "t_initial", config.t_initial);
  RequireFinite(kContext, "t_final", config.t_final);
  if (!(config.t_final > config.t_initial)) {
    ThrowInvalidArgument(kContext, "t_final", FormatNumber(config.t_final),
                         "> t_initial = " + FormatNumber(config.t_initial));
  }
  RequirePositive(kContext, "output_step", config.output_step);
  ValidateIntegratorConfig(config.loop);
  if (config.sample_period) {
    const double h = *config.sample_period;
    RequirePositive(kContext, "sample_period", h);
    // output_step = m h for an integer m >= 1, up to the rounding of the quotient (64 eps, the
    // slack FixedStepGrid allows).
    const double quotient = config.output_step / h;
    const double nearest = std::round(quotient);
    if (nearest < 1.0 ||
        std::abs(quotient - nearest) > 64.0 * std::numeric_limits<double>::epsilon() * quotient) {
      ThrowInvalidArgument(kContext, "output_step", FormatNumber(config.output_step),
                           "an integer multiple of sample_period = " + FormatNumber(h));
    }
  }
  if (!(config.divergence_bound > 0.0)) {
    ThrowInvalidArgument(kContext, "divergence_bound", FormatNumber(config.divergence_bound),
                         "> 0");
  }
}

}  // namespace lookahead
