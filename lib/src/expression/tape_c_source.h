#pragma once
// Private to lookahead_expression: an expression plant's tape printed as C99 functions, one
// statement per tape operation (so the C computes what the tape computes, operation for
// operation, in the same order). Used by lookahead::codegen (EmitPlantC) and by the evaluator
// "compiled" (compiled_plant.h).

#include <map>
#include <string>
#include <vector>

#include "tape.h"

namespace lookahead::expression_internal {

/// How the tape is printed.
struct TapeCOptions {
  std::string prefix = "plant";  ///< a C identifier: functions PREFIX_f, ...
  bool single_precision = false;  ///< float, sinf, 1.5f, ... instead of double
  bool row_major = false;         ///< Jacobians row-major (default column-major)
  int n = 0;                      ///< states
  int k = 0;                      ///< inputs
  int p = 0;                      ///< outputs
};

/// The C text: prototypes and dimension macros, and the definitions (with `#include
/// <math.h>` first).
struct TapeCSource {
  std::string declarations;
  std::string definitions;
};

/// The statements of one program of tape: locals `const double rN = ...;` for its operations
/// (dead ones left out), the variables read as variables[i] (C text, e.g. "t" or "x[0]"), and
/// `targets[i] = <result i>;` for every non-empty target.
std::string EmitTapeBody(const Tape& tape, int program, const std::vector<std::string>& variables,
                         const std::vector<std::string>& targets, bool single_precision);

/// The entries of [df/dx | df/du] (column-major indices: r + c n into df/dx, n n + r + c n
/// into df/du) that the plant's tape computes as constants, with their values.
std::map<int, double> ConstantJacobianEntries(const Tape& tape, int n, int k);

/// static void NAME(t, x, u, xdot, dfdx, dfdu): the plant's f and its row-major Jacobians, the
/// entries ConstantJacobianEntries lists left unwritten (for EmitSparseSlopeC, which never
/// reads them).
std::string EmitVaryingJacobiansC(const Tape& tape, int n, int k, const std::string& name,
                                  bool single_precision);

/// static void NAME(K, dfdx, W, dfdu): K = df/dx W + [0 | df/du] for an n x m W (row-major,
/// as kFixedStepCSlope), each entry one sum over l in increasing order as the library's slope
/// (SetSensitivitySlope), the constant zeros of the Jacobians left out and the other
/// constants written as literals. The same values as the dense slope except for the sign of a
/// zero sum and a term 0 * W with W infinite or NaN (the dense one gives NaN).
std::string EmitSparseSlopeC(const Tape& tape, int n, int k, int m, const std::string& name,
                             bool single_precision);

/// tape's programs (plant_programs.h) as the functions PREFIX_f, PREFIX_f_and_jacobians,
/// PREFIX_jacobians, PREFIX_h and PREFIX_dhdx. No recursion: one pass over each program.
TapeCSource EmitTapeC(const Tape& tape, const TapeCOptions& options);

}  // namespace lookahead::expression_internal
