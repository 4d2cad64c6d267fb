#include "bytecode_program.h"

#include <stdexcept>

#include <muParser.h>

namespace lookahead::expression_internal {
namespace {

// A parser with every variable bound to variables (may be null for constant texts) and every
// constant of set defined, its text compiled to bytecode (muParser compiles on the first Eval).
std::unique_ptr<mu::Parser> MakeParser(const ProgramSet& set, double* variables,
                                       const std::string& text, int expected_results) {
  auto parser = std::make_unique<mu::Parser>();
  try {
    if (variables != nullptr) {
      for (std::size_t i = 0; i < set.variable_names.size(); ++i) {
        parser->DefineVar(set.variable_names[i], variables + i);
      }
    }
    for (const auto& [name, value] : set.constants) parser->DefineConst(name, value);
    parser->SetExpr(text);
    int results = 0;
    parser->Eval(results);
    if (results != expected_results) {
      throw std::logic_error("lookahead_expression: muParser read " + std::to_string(results) +
                             " expressions in \"" + text + "\", not " +
                             std::to_string(expected_results));
    }
  } catch (const mu::Parser::exception_type& error) {
    throw std::logic_error("lookahead_expression: muParser refused \"" + text +
                           "\": " + error.GetMsg());
  }
  return parser;
}

}  // namespace

struct BytecodeEvaluator::Parsers {
  std::vector<std::unique_ptr<mu::Parser>> programs;  // null for a program without bytecode
};

ProgramSet MakeProgramSet(std::vector<std::string> variable_names,
                          const std::vector<std::pair<std::string, double>>& parameters,
                          const std::vector<std::pair<std::string, double>>& numbers,
                          const std::vector<std::vector<CompiledExpression>>& programs) {
  ProgramSet set;
  set.variable_names = std::move(variable_names);
  set.constants = parameters;
  set.constants.insert(set.constants.end(), numbers.begin(), numbers.end());
  for (const std::vector<CompiledExpression>& entries : programs) {
    ProgramSet::Program program;
    program.size = static_cast<int>(entries.size());
    for (int slot = 0; slot < program.size; ++slot) {
      const CompiledExpression& entry = entries[static_cast<std::size_t>(slot)];
      switch (entry.kind) {
        case CompiledExpression::Kind::kConstant:
          program.constants.emplace_back(slot, MakeParser(set, nullptr, entry.text, 1)->Eval());
          break;
        case CompiledExpression::Kind::kVariable:
          program.copies.emplace_back(slot, entry.variable);
          break;
        case CompiledExpression::Kind::kBytecode:
          if (!program.bytecode_text.empty()) program.bytecode_text += ",";
          program.bytecode_text += entry.text;
          program.bytecode_slots.push_back(slot);
          break;
      }
    }
    set.programs.push_back(std::move(program));
  }
  return set;
}

BytecodeEvaluator::BytecodeEvaluator(const ProgramSet& set)
    : set_(set),
      variables_(set.variable_names.size(), 0.0),
      parsers_(std::make_unique<Parsers>()) {
  for (const ProgramSet::Program& program : set.programs) {
    std::vector<double>& results = results_.emplace_back(program.size, 0.0);
    for (const auto& [slot, value] : program.constants) results[slot] = value;
    parsers_->programs.push_back(program.bytecode_text.empty()
                                     ? nullptr
                                     : MakeParser(set, variables_.data(), program.bytecode_text,
                                                  static_cast<int>(program.bytecode_slots.size())));
  }
}

BytecodeEvaluator::~BytecodeEvaluator() = default;

const double* BytecodeEvaluator::Run(int p) {
  const ProgramSet::Program& program = set_.programs[static_cast<std::size_t>(p)];
  double* results = results_[static_cast<std::size_t>(p)].data();
  for (const auto& [slot, variable] : program.copies) results[slot] = variables_[variable];
  const mu::Parser* parser = parsers_->programs[static_cast<std::size_t>(p)].get();
  if (parser != nullptr) {
    int count = 0;
    const double* values = parser->Eval(count);
    const std::size_t n = program.bytecode_slots.size();
    for (std::size_t i = 0; i < n; ++i) results[program.bytecode_slots[i]] = values[i];
  }
  return results;
}

}  // namespace lookahead::expression_internal
