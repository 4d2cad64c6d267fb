#pragma once
/// @file
/// A parameter grid for sweeps: axes parsed from `FIELD=VALUES` specs, combined as a full
/// product or zipped, and the point of every index. The fields are the case's dotted paths
/// (`controller.T`, `simulation.x0[1]`, `lookahead.integrator`, `simulation.noise_seed`); what
/// a field means is the evaluator's business, the grid only keeps names and values.
///
/// Value syntax (after `FIELD=`):
///   a,b,c               a list of numbers or names (`0.1,0.2`, `euler,rk4`)
///   lin:FIRST:LAST:N    N linearly spaced numbers, both ends included (N >= 1)
///   log:FIRST:LAST:N    N logarithmically spaced numbers, 0 < FIRST, 0 < LAST, ends included
///   seq:FIRST:LAST      the integers FIRST, FIRST + 1, ..., LAST (seeds, step counts)
///   seq:FIRST:LAST:STEP the integers FIRST, FIRST + STEP, ... up to LAST (STEP >= 1)
/// Numbers are decimal (no hex, nan, inf); names are letters, digits and `_ - + .`.

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lookahead {

/// One value of an axis: a number or a name.
struct SweepValue {
  /// As written in the CSV: the shortest decimal that reads back as the number
  /// (FormatSweepNumber), or the name.
  std::string text;
  std::optional<double> number;  ///< set for a number

  /// True for a number, false for a name.
  bool is_number() const { return number.has_value(); }
};

/// The shortest decimal text that reads back as exactly `value` (std::to_chars): 0.1, 1e-05,
/// 2; "nan", "inf", "-inf" for the non-finite values.
std::string FormatSweepNumber(double value);

/// One swept field and its values, in order.
struct SweepAxis {
  std::string field;                ///< e.g. "controller.T"
  std::string spec;                 ///< the values as given, e.g. "lin:0.1:1:10"
  std::vector<SweepValue> values;   ///< at least one
};

/// The largest number of values of one axis (10^6).
inline constexpr std::size_t kMaxSweepAxisValues = 1000000;
/// The largest number of points of a grid (10^7). A sweep holds about 120 bytes per point before
/// it starts (10^7 points: 1.2 GB; 10^8 took 10 GB and was still growing), and computes at most
/// a few thousand points per second and core.
inline constexpr std::size_t kMaxSweepPoints = 10000000;

/// Parses "FIELD=VALUES" (syntax in this file's header).
/// @throws std::invalid_argument naming the field (or the spec when it has none), e.g.
///   "Invalid grid field controller.T: \"lin:1:2\": a linear range is lin:FIRST:LAST:COUNT".
SweepAxis ParseSweepAxis(const std::string& spec);

/// How the axes combine.
enum class SweepCombination {
  kProduct,  ///< every combination; the first axis varies slowest (row-major)
  kZip,      ///< the i-th values of all axes together; every axis has the same length
};

/// One point of a grid.
struct SweepPoint {
  std::size_t index = 0;                   ///< 0 .. size() - 1, the row's place in the output
  std::vector<std::size_t> coordinates;    ///< per axis, the index of its value
  std::vector<std::pair<std::string, SweepValue>> values;  ///< per axis: field, value

  /// The value of `field`, or nullptr when the grid does not sweep it.
  const SweepValue* Find(const std::string& field) const;
};

/// The axes and their combination.
class SweepGrid {
 public:
  /// @throws std::invalid_argument when there is no axis, a field appears twice, zipped axes
  ///   differ in length (naming the field), or the product exceeds kMaxSweepPoints.
  SweepGrid(std::vector<SweepAxis> axes, SweepCombination combination);

  /// The axes, in the order given.
  const std::vector<SweepAxis>& axes() const { return axes_; }
  /// How the axes combine: product or zip.
  SweepCombination combination() const { return combination_; }
  /// The number of points.
  std::size_t size() const { return size_; }
  /// The point of `index` (< size()). @throws std::out_of_range otherwise.
  SweepPoint Point(std::size_t index) const;
  /// The number of independent directions: the number of axes for a product, 1 for a zip.
  std::size_t dimension() const;
  /// A one-line canonical description, "product controller.T=lin:0.1:1:10 x ..." (for the
  /// checkpoint's fingerprint and summary.json).
  std::string Describe() const;

 private:
  std::vector<SweepAxis> axes_;
  SweepCombination combination_;
  std::size_t size_ = 0;
};

}  // namespace lookahead
