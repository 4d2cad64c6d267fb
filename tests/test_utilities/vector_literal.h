#pragma once
/// @file
/// V({1, 2, 3}): a dynamic-size Vector from a list of numbers, for short test data.

#include <initializer_list>

#include "lookahead/core/types.h"

namespace lookahead::test {

inline Vector V(std::initializer_list<double> values) {
  Vector v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double value : values) v(i++) = value;
  return v;
}

}  // namespace lookahead::test
