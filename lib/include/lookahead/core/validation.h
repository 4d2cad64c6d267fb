#pragma once
/// @file
/// Argument checks that throw std::invalid_argument in one shape:
/// "Invalid <context>: <name> = <value>; must be <requirement>".

#include <string>
#include <string_view>

#include "lookahead/core/types.h"

namespace lookahead {

/// Formats a double so that it round-trips (up to 17 significant digits, "-1" stays "-1").
std::string FormatNumber(double value);

/// Throws std::invalid_argument("Invalid <context>: <name> = <value>; must be <requirement>").
[[noreturn]] void ThrowInvalidArgument(std::string_view context, std::string_view name,
                                       std::string_view value, std::string_view requirement);

/// @throws std::invalid_argument unless value is finite.
void RequireFinite(std::string_view context, std::string_view name, double value);
/// @throws std::invalid_argument unless every entry is finite (names the first bad index).
void RequireFinite(std::string_view context, std::string_view name, const MatrixConstRef& value);
/// @throws std::invalid_argument unless value is finite and > 0.
void RequirePositive(std::string_view context, std::string_view name, double value);
/// @throws std::invalid_argument unless value is finite and >= 0.
void RequireNonNegative(std::string_view context, std::string_view name, double value);
/// @throws std::invalid_argument unless actual == expected ("size = 3; must be 2").
void RequireDimension(std::string_view context, std::string_view name, Eigen::Index actual,
                      Eigen::Index expected);
/// @throws std::invalid_argument unless the matrix is rows x cols.
void RequireShape(std::string_view context, std::string_view name, const MatrixConstRef& value,
                  Eigen::Index rows, Eigen::Index cols);

}  // namespace lookahead
