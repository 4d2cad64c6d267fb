#pragma once
/// @file
/// One run of a fixed-step scheme over a grid, as the integrators hand it to a system that
/// compiles the scheme's loop into its own code (OdeSystem::RunFixedStepKernel).

#include "lookahead/core/types.h"

namespace lookahead {

class FixedStepGrid;

/// The fixed-step schemes whose loops a system may compile in (see fixed_step_kernels.h).
enum class FixedStepScheme {
  kEuler,        ///< forward Euler
  kRungeKutta4,  ///< classical Runge-Kutta of order 4
};

/// Advance x over grid with u held, by scheme, and write the sensitivities that are asked for:
/// dx_du alone (dx_dx0 null: the lookahead without dg/dx), both, or none (both null). All
/// pointers except dx_dx0 and dx_du are non-null; arguments are already validated.
struct FixedStepRun {
  /// The scheme whose loop runs.
  FixedStepScheme scheme;
  /// The time grid over [t0, t1].
  const FixedStepGrid* grid;
  const VectorConstRef* u;  ///< k
  VectorRef* x;             ///< n, in and out
  MatrixRef* dx_dx0;        ///< n x n or null
  MatrixRef* dx_du;         ///< n x k or null (not null when dx_dx0 is set)
};

}  // namespace lookahead
