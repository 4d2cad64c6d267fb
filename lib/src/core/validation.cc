#include "lookahead/core/validation.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace lookahead {

std::string FormatNumber(double value) {
  std::ostringstream out;
  out << std::setprecision(std::numeric_limits<double>::max_digits10) << value;
  std::string shortest = out.str();
  // Prefer the shortest representation that round-trips (0.1 rather than 0.10000000000000001).
  for (int digits = 1; digits < std::numeric_limits<double>::max_digits10; ++digits) {
    std::ostringstream candidate;
    candidate << std::setprecision(digits) << value;
    if (std::stod(candidate.str()) == value || std::isnan(value)) return candidate.str();
  }
  return shortest;
}

void ThrowInvalidArgument(std::string_view context, std::string_view name, std::string_view value,
                          std::string_view requirement) {
  std::string message = "Invalid ";
  message.append(context).append(": ").append(name).append(" = ").append(value);
  message.append("; must be ").append(requirement);
  throw std::invalid_argument(message);
}

void RequireFinite(std::string_view context, std::string_view name, double value) {
  if (!std::isfinite(value)) ThrowInvalidArgument(context, name, FormatNumber(value), "finite");
}

void RequireFinite(std::string_view context, std::string_view name, const MatrixConstRef& value) {
  for (Eigen::Index j = 0; j < value.cols(); ++j) {
    for (Eigen::Index i = 0; i < value.rows(); ++i) {
      if (!std::isfinite(value(i, j))) {
        std::string indexed(name);
        indexed += value.cols() == 1 ? "[" + std::to_string(i) + "]"
                                     : "(" + std::to_string(i) + "," + std::to_string(j) + ")";
        ThrowInvalidArgument(context, indexed, FormatNumber(value(i, j)), "finite");
      }
    }
  }
}

void RequirePositive(std::string_view context, std::string_view name, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    ThrowInvalidArgument(context, name, FormatNumber(value), "finite and > 0");
  }
}

void RequireNonNegative(std::string_view context, std::string_view name, double value) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    ThrowInvalidArgument(context, name, FormatNumber(value), "finite and >= 0");
  }
}

void RequireDimension(std::string_view context, std::string_view name, Eigen::Index actual,
                      Eigen::Index expected) {
  if (actual != expected) {
    ThrowInvalidArgument(context, std::string(name) + " size", std::to_string(actual),
                         std::to_string(expected));
  }
}

void RequireShape(std::string_view context, std::string_view name, const MatrixConstRef& value,
                  Eigen::Index rows, Eigen::Index cols) {
  if (value.rows() != rows || value.cols() != cols) {
    ThrowInvalidArgument(context, std::string(name) + " shape",
                         std::to_string(value.rows()) + "x" + std::to_string(value.cols()),
                         std::to_string(rows) + "x" + std::to_string(cols));
  }
}

}  // namespace lookahead
