#include "model_evaluator.h"

#include <algorithm>

namespace lookahead::expression_internal {

bool IsEvaluatorName(const std::string& name) { return name == "tape" || name == "muparser"; }

Evaluation MakeEvaluation(SymbolicModel& symbols, const std::vector<std::vector<int>>& programs,
                          std::vector<std::string> variable_names,
                          const std::vector<std::pair<std::string, double>>& parameters,
                          const std::string& evaluator) {
  Evaluation evaluation;
  evaluation.use_tape = evaluator != "muparser";  // "compiled" keeps the tape's evaluators too
  evaluation.tape = std::make_shared<const Tape>(symbols.BuildTape(programs));
  if (evaluation.use_tape) return evaluation;
  std::vector<std::vector<CompiledExpression>> compiled;
  for (const std::vector<int>& program : programs) {
    std::vector<CompiledExpression>& entries = compiled.emplace_back();
    for (const int id : program) entries.push_back(symbols.Compile(id));
  }
  evaluation.bytecode = MakeProgramSet(std::move(variable_names), parameters, symbols.numbers(),
                                       compiled);
  return evaluation;
}

ModelEvaluator::ModelEvaluator(const Evaluation& evaluation) {
  if (evaluation.use_tape) {
    tape_ = std::make_unique<TapeEvaluator>(*evaluation.tape);
    variables_ = tape_->variables();
  } else {
    bytecode_ = std::make_unique<BytecodeEvaluator>(evaluation.bytecode);
    variables_ = bytecode_->variables();
    int size = 0;
    for (const ProgramSet::Program& program : evaluation.bytecode.programs) {
      size = std::max(size, program.size);
      bytecode_sizes_.push_back(program.size);
    }
    for (int i = 0; i < size; ++i) identity_.push_back(i);
  }
}

}  // namespace lookahead::expression_internal
