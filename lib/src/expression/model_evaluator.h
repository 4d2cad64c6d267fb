#pragma once
// Private to lookahead_expression: how a model is evaluated, by its tape (the default) or by
// muParser's bytecode (the evaluator first planned, kept as an independent second evaluator:
// the tests check one against the other), and the per-caller evaluator of either.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bytecode_program.h"
#include "symbolic_expression.h"
#include "tape.h"

namespace lookahead::expression_internal {

/// The evaluators a reference's spec may name ("tape", "muparser"; a plant's also "compiled",
/// compiled_plant.h, which runs the tape's C and keeps the tape for its extended precision).
bool IsEvaluatorName(const std::string& name);

/// Everything a model's evaluators share, immutable. The tape is built for either evaluator:
/// the extended-precision model (extended_precision_tape.h) evaluates it whatever evaluator
/// the double calls use (muParser computes in double only).
struct Evaluation {
  bool use_tape = true;
  std::shared_ptr<const Tape> tape;
  ProgramSet bytecode;
};

/// The programs (lists of expression ids of symbols) for evaluator "tape" (or "compiled") or
/// "muparser", and
/// their tape in either case.
/// @throws ExpressionError as SymbolicModel::Compile and BuildTape.
Evaluation MakeEvaluation(SymbolicModel& symbols, const std::vector<std::vector<int>>& programs,
                          std::vector<std::string> variable_names,
                          const std::vector<std::pair<std::string, double>>& parameters,
                          const std::string& evaluator);

/// Variables and results of one caller: a TapeEvaluator or a BytecodeEvaluator.
class ModelEvaluator {
 public:
  /// @param evaluation must outlive the evaluator
  explicit ModelEvaluator(const Evaluation& evaluation);

  /// The variables, written before Run.
  double* variables() { return variables_; }
  /// Runs program p; result i is Run(p)[i] (valid until the next Run).
  LOOKAHEAD_TAPE_INLINE ProgramResults Run(int p) {
    if (tape_) return tape_->Run(p);
    return {bytecode_->Run(p), identity_.data(), identity_.data(),
            bytecode_sizes_[static_cast<std::size_t>(p)]};
  }

 private:
  std::unique_ptr<TapeEvaluator> tape_;
  std::unique_ptr<BytecodeEvaluator> bytecode_;
  std::vector<int> identity_;  // 0, 1, ...: muParser's results are in order, all varying
  std::vector<int> bytecode_sizes_;
  double* variables_;
};

}  // namespace lookahead::expression_internal
