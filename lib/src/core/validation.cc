#include "lookahead/core/validation.h"

#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace lookahead {

std::string FormatNumber(double value) {
  // Shortest representation that round-trips: 100 -> "100", 0.1 -> "0.1", 1e-10 -> "1e-10".
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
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
