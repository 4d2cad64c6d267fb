#pragma once
/// @file
/// An expression plant as C99 source: f, its Jacobians, h and dh/dx as functions that need
/// only <math.h>, for a controller that leaves the process (the generated controllers) or for
/// the evaluator "compiled" of expression plants. In the library target lookahead::codegen
/// (built with lookahead::expression, so bound by GiNaC's GPL as that one is).

#include <string>

#include "lookahead/expression/expression_plant.h"

namespace lookahead {

/// The scalar type of the emitted functions.
enum class CScalarType {
  kDouble,  ///< double, sin, 1.5
  kFloat,   ///< float, sinf, 1.5f (constants rounded to float; for targets without doubles)
};

/// The storage order of the emitted Jacobians.
enum class CMatrixLayout {
  kColumnMajor,  ///< dfdx[i + j*n] = d f_i / d x_j (Eigen's and LAPACK's order; the default)
  kRowMajor,     ///< dfdx[i*n + j] = d f_i / d x_j
};

/// How EmitPlantC prints the plant.
struct PlantCOptions {
  /// The functions' prefix: a C identifier ([A-Za-z_][A-Za-z0-9_]*, at most 64 characters).
  std::string prefix = "plant";
  /// double or float.
  CScalarType scalar = CScalarType::kDouble;
  /// Column- or row-major Jacobians.
  CMatrixLayout layout = CMatrixLayout::kColumnMajor;
};

/// C99 text of a plant: `declarations` (the dimension macros PREFIX_STATE_DIMENSION,
/// PREFIX_INPUT_DIMENSION, PREFIX_OUTPUT_DIMENSION, PREFIX in upper case, and the prototypes,
/// for a header) and `definitions` (`#include <math.h>` and the function bodies, for a .c
/// file that includes the declarations or follows them).
struct PlantCSource {
  std::string declarations;  ///< macros and prototypes
  std::string definitions;   ///< the functions
};

/// The C99 functions of plant, with S the scalar type:
/// - `void PREFIX_f(S t, const S *x, const S *u, S *xdot)`: xdot = f(x, u) (n entries);
/// - `void PREFIX_f_and_jacobians(S t, const S *x, const S *u, S *xdot, S *dfdx, S *dfdu)`:
///   f, df/dx (n x n) and df/du (n x k) in one pass, each subexpression once (one sin/cos
///   pair per angle);
/// - `void PREFIX_jacobians(S t, const S *x, const S *u, S *dfdx, S *dfdu)`: the same
///   without f;
/// - `void PREFIX_h(const S *x, S *y)`: y = h(x) (p entries);
/// - `void PREFIX_dhdx(const S *x, S *dhdx)`: dh/dx (p x n).
///
/// Each function is the plant's evaluation tape printed statement by statement (a local per
/// distinct subexpression, constants folded and printed so that they read back as the same
/// double, sums and products in the tape's order), so in double the C computes the same
/// operations in the same order as ExpressionPlant with the evaluator "tape": the results
/// agree to the last bit when the C compiler neither contracts a*b + c into a fused
/// multiply-add (GCC's default for x86-64 has no FMA; pass -ffp-contract=off on targets with
/// one) nor reorders floating point (no -ffast-math). The time t is unused (the plant is
/// autonomous) and kept for the signature of an ODE right-hand side. No allocation, no state,
/// no recursion; the emission is one pass over each program, whatever the nesting.
/// @throws std::invalid_argument naming `prefix` and its value when it is not a C identifier.
PlantCSource EmitPlantC(const ExpressionPlant& plant, const PlantCOptions& options = {});

}  // namespace lookahead
