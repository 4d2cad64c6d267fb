#include "lookahead/control/input_limits.h"

#include <algorithm>
#include <cmath>

#include <limits>
#include "lookahead/core/validation.h"

namespace lookahead {

InputLimits SymmetricBox(const Vector& bound, double gamma) {
  InputLimits limits;
  limits.lower = -bound;
  limits.upper = bound;
  limits.gamma = gamma;
  return limits;
}

void ValidateInputLimits(const InputLimits& limits, int input_dimension) {
  constexpr const char* kContext = "InputLimits";
  if (limits.has_box() || limits.upper.size() > 0) {
    RequireDimension(kContext, "lower", limits.lower.size(), input_dimension);
    RequireDimension(kContext, "upper", limits.upper.size(), input_dimension);
    for (Eigen::Index i = 0; i < limits.lower.size(); ++i) {
      const double lo = limits.lower(i);
      const double hi = limits.upper(i);
      // Comparisons fail on NaN, so a NaN bound is refused here too.
      if (!(lo < hi) || lo == std::numeric_limits<double>::infinity() ||
          hi == -std::numeric_limits<double>::infinity()) {
        ThrowInvalidArgument(kContext, "[lower, upper][" + std::to_string(i) + "]",
                             "[" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]",
                             "lower < upper, lower < +inf, upper > -inf");
      }
    }
  }
  for (std::size_t j = 0; j < limits.constraints.size(); ++j) {
    if (!limits.constraints[j]) {
      ThrowInvalidArgument(kContext, "constraints[" + std::to_string(j) + "]", "null",
                           "non-null");
    }
  }
  RequirePositive(kContext, "gamma", limits.gamma);
}

std::string DescribeInputLimits(const InputLimits& limits) {
  if (!limits.active()) return "none";
  std::string text;
  if (limits.has_box()) {
    text = "box ";
    for (Eigen::Index i = 0; i < limits.lower.size(); ++i) {
      if (i > 0) text += " x ";
      text += "[" + FormatNumber(limits.lower(i)) + ", " + FormatNumber(limits.upper(i)) + "]";
    }
  }
  for (const auto& constraint : limits.constraints) {
    if (!text.empty()) text += ", ";
    text += constraint->Describe();
  }
  return text + ", gamma = " + FormatNumber(limits.gamma);
}

double MaxLimitViolation(const InputLimits& limits, const Matrix& states, const Matrix& inputs) {
  double worst = 0.0;
  for (Eigen::Index row = 0; row < inputs.rows(); ++row) {
    if (!inputs.row(row).allFinite() || !states.row(row).allFinite()) continue;
    if (limits.has_box()) {
      for (Eigen::Index i = 0; i < inputs.cols(); ++i) {
        const double u = inputs(row, i);
        worst = std::max({worst, u - limits.upper(i), limits.lower(i) - u});
      }
    }
    if (limits.constraints.empty()) continue;
    const Vector x = states.row(row).transpose();
    const Vector u = inputs.row(row).transpose();
    for (const auto& constraint : limits.constraints) {
      worst = std::max(worst, -constraint->Value(x, u));
    }
  }
  return worst;
}

}  // namespace lookahead
