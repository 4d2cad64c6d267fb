#include "tape.h"

namespace lookahead::expression_internal {

TapeEvaluator::TapeEvaluator(const Tape& tape)
    : tape_(tape), registers_(static_cast<std::size_t>(tape.registers), 0.0) {
  for (const auto& [index, value] : tape.constants) registers_[static_cast<std::size_t>(index)] = value;
  for (const std::vector<int>& outputs : tape.outputs) results_.emplace_back(outputs.size(), 0.0);
}

}  // namespace lookahead::expression_internal
