#pragma once
/// @file
/// Settings of the adaptive Boost.Odeint schemes (odeint-dopri5, odeint-rk78,
/// odeint-bulirsch-stoer) and their check.

#include <string>

#include "lookahead/core/validation.h"

namespace lookahead {

/// The settings of odeint-dopri5, odeint-rk78 and odeint-bulirsch-stoer (checked by
/// ValidateOdeintAdaptiveOptions).
struct OdeintAdaptiveOptions {
  double rtol = 1e-8;   ///< > 0
  double atol = 1e-10;  ///< > 0
  long max_steps = 100000;  ///< accepted plus rejected steps per call, >= 1
  /// The sensitivities in the error norm (false: the state alone; not offered by
  /// odeint-bulirsch-stoer, whose error checker is odeint's own).
  bool sensitivity_error_control = true;
};

/// @throws std::invalid_argument naming the field when rtol, atol <= 0 or max_steps < 1.
inline void ValidateOdeintAdaptiveOptions(const std::string& context,
                                          const OdeintAdaptiveOptions& options) {
  RequirePositive(context, "rtol", options.rtol);
  RequirePositive(context, "atol", options.atol);
  if (options.max_steps < 1) {
    ThrowInvalidArgument(context, "max_steps", std::to_string(options.max_steps), ">= 1");
  }
}

}  // namespace lookahead
