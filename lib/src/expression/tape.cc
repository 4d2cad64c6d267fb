#include "tape.h"

namespace lookahead::expression_internal {

TapeEvaluator::TapeEvaluator(const Tape& tape)
    : registers_(static_cast<std::size_t>(tape.registers), 0.0) {
  for (const TapeConstant& constant : tape.constants) {
    registers_[static_cast<std::size_t>(constant.index)] = constant.value;
  }
  std::vector<bool> constant(registers_.size(), false);
  for (const TapeConstant& entry : tape.constants) {
    constant[static_cast<std::size_t>(entry.index)] = true;
  }
  for (const std::vector<int>& outputs : tape.outputs) {
    std::vector<int>& varying = varying_.emplace_back();
    for (std::size_t i = 0; i < outputs.size(); ++i) {
      if (!constant[static_cast<std::size_t>(outputs[i])]) varying.push_back(static_cast<int>(i));
    }
  }
  for (std::size_t p = 0; p < tape.programs.size(); ++p) {
    const std::vector<TapeOperation>& operations = tape.programs[p];
    programs_.push_back({operations.data(), operations.data() + operations.size(),
                         tape.outputs[p].data(), varying_[p].data(),
                         static_cast<int>(varying_[p].size())});
  }
}

}  // namespace lookahead::expression_internal
