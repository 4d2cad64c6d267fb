#pragma once
/// @file
/// GoogleTest parameter names from integrator names ("cvodes-bdf" -> "cvodes_bdf").

#include <string>

namespace lookahead::test {

/// A name GoogleTest accepts for a parameterised instance: '-' becomes '_'.
inline std::string GoogleTestName(std::string name) {
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}

}  // namespace lookahead::test
