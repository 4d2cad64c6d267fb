#pragma once
// Private to lookahead_expression: an expression plant's tape printed as C99 functions, one
// statement per tape operation (so the C computes what the tape computes, operation for
// operation, in the same order). Used by lookahead::codegen (EmitPlantC) and by the evaluator
// "compiled" (compiled_plant.h).

#include <string>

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

/// tape's programs (plant_programs.h) as the functions PREFIX_f, PREFIX_f_and_jacobians,
/// PREFIX_jacobians, PREFIX_h and PREFIX_dhdx. No recursion: one pass over each program.
TapeCSource EmitTapeC(const Tape& tape, const TapeCOptions& options);

}  // namespace lookahead::expression_internal
