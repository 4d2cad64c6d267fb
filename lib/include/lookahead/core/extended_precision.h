#pragma once
/// @file
/// The extended-precision number of the reference integrator and its Eigen types:
/// Boost.Multiprecision's cpp_bin_float_50 (50 decimal digits, a 168-bit significand, unit
/// round-off about 5e-51; header-only, no expression templates). float128 (113 bits, unit
/// round-off 9.6e-35) would leave too little margin below the 1e-30 the references are checked
/// to, after the round-off of thousands of steps.
///
/// A heavy header (Boost.Multiprecision): include it only in the few .cc files that compute in
/// extended precision, never in a widely included header.

#include <algorithm>

#include <Eigen/Core>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <boost/multiprecision/eigen.hpp>

#include "lookahead/core/types.h"

namespace lookahead {

/// cpp_bin_float_50, spelled out with expression templates off (the default of this backend),
/// so that `auto` always holds a number, never an expression.
using ExtendedReal = boost::multiprecision::number<boost::multiprecision::cpp_bin_float<50>,
                                                   boost::multiprecision::et_off>;
/// A dynamic-size vector of ExtendedReal.
using ExtendedVector = Eigen::Matrix<ExtendedReal, Eigen::Dynamic, 1>;
/// A dynamic-size matrix of ExtendedReal.
using ExtendedMatrix = Eigen::Matrix<ExtendedReal, Eigen::Dynamic, Eigen::Dynamic>;

/// Exact conversions from double (every double is a cpp_bin_float_50).
inline ExtendedVector ToExtendedVector(const VectorConstRef& v) { return v.cast<ExtendedReal>(); }
/// The same for a matrix.
inline ExtendedMatrix ToExtendedMatrix(const MatrixConstRef& m) { return m.cast<ExtendedReal>(); }

/// Rounding to the nearest double.
inline Vector ToDoubleVector(const ExtendedVector& v) {
  Vector out(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) out[i] = static_cast<double>(v[i]);
  return out;
}
/// The same for a matrix.
inline Matrix ToDoubleMatrix(const ExtendedMatrix& m) {
  Matrix out(m.rows(), m.cols());
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) out(i, j) = static_cast<double>(m(i, j));
  }
  return out;
}

/// max_ij |a - b| / max(max_ij |a|, max_ij |b|) in extended precision (absolute when both are
/// zero; 0 for empty matrices), rounded to double. @pre equal shapes.
inline double ExtendedRelativeDifference(const ExtendedMatrix& a, const ExtendedMatrix& b) {
  ExtendedReal difference = 0, scale = 0;
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      difference = std::max(difference, ExtendedReal(abs(a(i, j) - b(i, j))));
      scale = std::max({scale, ExtendedReal(abs(a(i, j))), ExtendedReal(abs(b(i, j)))});
    }
  }
  return static_cast<double>(scale > 0 ? ExtendedReal(difference / scale) : difference);
}

}  // namespace lookahead
