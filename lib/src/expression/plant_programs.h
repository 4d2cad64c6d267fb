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
};

}  // namespace lookahead::expression_internal
