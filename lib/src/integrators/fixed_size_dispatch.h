#pragma once
// Private: runs a kernel with compile-time Eigen sizes for the small systems the studies use
// (n <= 4 states, k <= 2 inputs), so that the fixed-step schemes' inner loops work on
// stack-allocated, unrolled matrices instead of dynamic-size ones.

#include <type_traits>

#include <Eigen/Core>

namespace lookahead::internal {

template <int kValue>
using SizeConstant = std::integral_constant<int, kValue>;

// Calls kernel(SizeConstant<n>{}) for 1 <= n <= 4 and returns true; false for any other n.
template <class Kernel>
bool DispatchStateSize(Eigen::Index n, Kernel&& kernel) {
  switch (n) {
    case 1: kernel(SizeConstant<1>{}); return true;
    case 2: kernel(SizeConstant<2>{}); return true;
    case 3: kernel(SizeConstant<3>{}); return true;
    case 4: kernel(SizeConstant<4>{}); return true;
    default: return false;
  }
}

// Calls kernel(SizeConstant<n>{}, SizeConstant<k>{}) for 1 <= n <= 4, 1 <= k <= min(n, 2) and
// returns true; false otherwise.
template <class Kernel>
bool DispatchStateAndInputSize(Eigen::Index n, Eigen::Index k, Kernel&& kernel) {
  if (k == 1) {
    return DispatchStateSize(n, [&](auto state_size) { kernel(state_size, SizeConstant<1>{}); });
  }
  if (k == 2) {
    switch (n) {
      case 2: kernel(SizeConstant<2>{}, SizeConstant<2>{}); return true;
      case 3: kernel(SizeConstant<3>{}, SizeConstant<2>{}); return true;
      case 4: kernel(SizeConstant<4>{}, SizeConstant<2>{}); return true;
      default: return false;
    }
  }
  return false;
}

}  // namespace lookahead::internal
