#pragma once
// Private to lookahead_expression: an expression plant's model in extended precision
// (cpp_bin_float_50), the plant's tape run in that number type. A light header: Boost.
// Multiprecision is included only by extended_precision_tape.cc, the one file of the target
// that instantiates the tape for ExtendedReal.

#include <memory>

#include "tape.h"

namespace lookahead {
class ExtendedPrecisionModel;
}

namespace lookahead::expression_internal {

/// The ExtendedPrecisionModel of a plant whose tape has the programs of plant_programs.h, with
/// n states, k inputs and p outputs (the tape's variables: the states, then the inputs).
///
/// Numbers: every constant register starts from its exact value (TapeConstant::exact: the
/// text's rationals and decimals, GiNaC's Pi, Euler and Catalan to 60 digits), the parameters
/// from their doubles (what the user gave), and the constant subexpressions the tape folded in
/// double are computed again in extended precision. So a constant such as 0.1 in the text is
/// 1/10 to the 50 digits, while a parameter 0.1 is the double nearest to it.
///
/// Threads: a lock-free pool of register files, as the double evaluators' (evaluator_pool.h);
/// evaluation allocates nothing once a caller has its register file. The model holds the tape:
/// it stays valid after the plant is gone.
std::shared_ptr<const ExtendedPrecisionModel> MakeExtendedPrecisionTapeModel(
    std::shared_ptr<const Tape> tape, int n, int k, int p);

}  // namespace lookahead::expression_internal
