#pragma once
/// @file
/// The error of a bad expression plant or expression reference: what is wrong and where.

#include <stdexcept>
#include <string>

namespace lookahead {

/// A bad ExpressionPlantSpec or ExpressionReferenceSpec: the message, the field, the entry of
/// that field and the offending symbol. A std::invalid_argument, so every handler of bad
/// arguments (the studies map them to exit status 2) handles it.
///
/// The message has one shape: "Invalid expression plant: f[1] = \"a*sin(x1) + w\": undefined
/// symbol 'w'" (or "expression reference" for a reference), so it names field, index and
/// symbol even where only what() is shown.
class ExpressionError : public std::invalid_argument {
 public:
  /// @param message the whole text of what()
  /// @param field "f", "h", "states", "inputs", "parameters", "r" or "evaluator"
  /// @param index the entry of that field (0-based), -1 if the error is not about one entry
  /// @param symbol the undefined or offending name, "" if none
  ExpressionError(const std::string& message, std::string field, int index, std::string symbol);

  /// "f", "h", "states", "inputs", "parameters", "r" or "evaluator".
  const std::string& field() const { return field_; }
  /// The entry of field() (0-based), -1 if none.
  int index() const { return index_; }
  /// The undefined or offending symbol, "" if none.
  const std::string& symbol() const { return symbol_; }

 private:
  std::string field_;
  int index_;
  std::string symbol_;
};

}  // namespace lookahead
