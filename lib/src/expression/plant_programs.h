#pragma once
// Private to lookahead_expression: the programs of an expression plant's tape, one per kind of
// call, shared by the double evaluation (expression_plant.cc) and the extended-precision model
// (extended_precision_tape.cc). Entries of a matrix are column-major.

namespace lookahead::expression_internal {

enum PlantProgram : int {
  kDynamics = 0,              // f (n)
  kDynamicsAndJacobians = 1,  // f (n), df/dx (n x n), df/du (n x k)
  kOutput = 2,                // h (p)
  kOutputJacobian = 3,        // dh/dx (p x n)
  // Only when the plant has second derivatives (kMaxExpressionSecondDerivatives):
  kDynamicsSecondDerivatives = 4,  // d2f/dz2, m x (n m), z = (x, u), m = n + k
  kOutputSecondDerivatives = 5,    // d2h/dx2, n x (p n)
};

}  // namespace lookahead::expression_internal
