#pragma once
/// @file
/// The time grid of a fixed-step scheme: t_i = t0 + i h, ending exactly on t1.

#include <cstdint>
#include <optional>

namespace lookahead {

/// How a fixed-step scheme divides an interval: a step size or a step count per call (at most
/// one set; neither means 100 steps, the paper's lookahead of 0.01 T).
struct FixedStepSettings {
  std::optional<double> step_size;  ///< h > 0
  std::optional<int> step_count;    ///< N >= 1
};

/// Checks the settings; @throws std::invalid_argument naming step_size or step_count and the
/// value (h <= 0 or non-finite, N < 1, or both set).
void ValidateFixedStepSettings(const FixedStepSettings& settings);

/// Fixed-step grid over [t0, t1]. With a step count N: h = (t1 - t0) / N. With a step size h:
/// N = ceil((t1 - t0) / h), except that a quotient within rounding of an integer counts as that
/// integer (so [0, 35] with h = 0.01 is 3500 steps, not 3501 with a sliver, and so is
/// [255, 290]: the slack is 64 eps (N + max(1, |t0|, |t1|) / h)). Time i is computed
/// as t0 + i h, never accumulated, and time N is t1 exactly.
class FixedStepGrid {
 public:
  /// @pre t1 > t0 and ValidateFixedStepSettings(settings) passes.
  FixedStepGrid(double t0, double t1, const FixedStepSettings& settings);

  /// N, the number of steps, >= 1.
  std::int64_t step_count() const { return count_; }
  /// h: the step size given, or (t1 - t0) / N for a step count (the last step ends on t1).
  double step_size() const { return h_; }
  /// t_i for 0 <= i <= N (t_N == t1 exactly).
  double time(std::int64_t i) const { return i >= count_ ? t1_ : t0_ + static_cast<double>(i) * h_; }

 private:
  double t0_;
  double t1_;
  double h_;
  std::int64_t count_;
};

}  // namespace lookahead
