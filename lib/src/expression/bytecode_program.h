#pragma once
// Private to lookahead_expression: the compiled expressions of one model as muParser bytecode
// programs (one per kind of call: f; f with its Jacobians; h; dh/dx) and the evaluator that
// runs them. muParser is included only by bytecode_program.cc.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "symbolic_expression.h"

namespace lookahead::expression_internal {

/// The programs of one model, immutable and shared by all its evaluators.
struct ProgramSet {
  /// One call's entries: results[slot] for slot 0 .. size - 1.
  struct Program {
    int size = 0;
    std::vector<std::pair<int, double>> constants;  ///< slot, value (evaluated once)
    std::vector<std::pair<int, int>> copies;         ///< slot, variable
    std::vector<int> bytecode_slots;                 ///< the slots of bytecode_text's results
    std::string bytecode_text;                       ///< "e1,e2,...", "" when none
  };
  std::vector<std::string> variable_names;
  std::vector<std::pair<std::string, double>> constants;  ///< the parameters and the numbers
  std::vector<Program> programs;
};

/// Lays out the programs (entries in the order given) and evaluates their constant entries
/// once, with muParser.
/// @throws std::logic_error when muParser refuses a text (a defect of the printer, not of the
///   user's expressions, which GiNaC has accepted).
ProgramSet MakeProgramSet(std::vector<std::string> variable_names,
                          const std::vector<std::pair<std::string, double>>& parameters,
                          const std::vector<std::pair<std::string, double>>& numbers,
                          const std::vector<std::vector<CompiledExpression>>& programs);

/// Variables, one muParser parser per program (its bytecode compiled when made) and a result
/// buffer per program, the constants written once. muParser keeps its evaluation stack inside
/// the parser, so an evaluator serves one thread at a time (EvaluatorPool hands them out).
/// Run allocates nothing.
class BytecodeEvaluator {
 public:
  /// @param set must outlive the evaluator
  explicit BytecodeEvaluator(const ProgramSet& set);
  ~BytecodeEvaluator();
  BytecodeEvaluator(const BytecodeEvaluator&) = delete;
  BytecodeEvaluator& operator=(const BytecodeEvaluator&) = delete;

  /// The variables (in ProgramSet::variable_names order), written before Run.
  double* variables() { return variables_.data(); }
  /// Evaluates program p at the variables and returns its results (valid until the next Run
  /// of p).
  const double* Run(int p);

 private:
  struct Parsers;  // muParser's objects (bytecode_program.cc)
  const ProgramSet& set_;
  std::vector<double> variables_;
  std::vector<std::vector<double>> results_;
  std::unique_ptr<Parsers> parsers_;
};

}  // namespace lookahead::expression_internal
