#pragma once
/// @file
/// Basic linear-algebra types of the toolkit: dynamic-size Eigen vectors and matrices.

#include <Eigen/Dense>

/// The toolkit: plants, integrators, the predictor, the Newton-flow controller, closed-loop runs,
/// analyses, input and output, sweeps (the main page lists the concepts).
namespace lookahead {

/// A dynamic-size column vector of doubles (states x, inputs u, outputs y).
using Vector = Eigen::VectorXd;
/// A dynamic-size matrix of doubles (Jacobians, sensitivities).
using Matrix = Eigen::MatrixXd;

/// Read-only view of a vector or a contiguous vector block (no copy).
using VectorConstRef = Eigen::Ref<const Vector>;
/// Writable view of a vector or a contiguous vector block (no copy, no resize).
using VectorRef = Eigen::Ref<Vector>;
/// Read-only view of a matrix or a column-major matrix block.
using MatrixConstRef = Eigen::Ref<const Matrix>;
/// Writable view of a matrix or a column-major matrix block (no resize).
using MatrixRef = Eigen::Ref<Matrix>;

}  // namespace lookahead
