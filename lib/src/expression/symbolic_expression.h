#pragma once
// Private to lookahead_expression: the symbols of one model and its expressions, parsed and
// differentiated by GiNaC, and each expression compiled for evaluation (a constant, a copy of
// a variable or muParser text). GiNaC is included only by symbolic_expression.cc.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tape.h"

namespace lookahead::expression_internal {

/// One expression ready for evaluation.
struct CompiledExpression {
  enum class Kind {
    kConstant,  ///< no variable in it: muParser evaluates `text` once
    kVariable,  ///< exactly the variable `variable`: copied
    kBytecode,  ///< anything else: `text` joins a muParser bytecode
  };
  Kind kind = Kind::kConstant;
  int variable = -1;
  /// muParser text: fully parenthesised, parameters by name, every number that is not a small
  /// integer by a name of SymbolicModel::numbers() (its double exact, not printed and read
  /// again). Sums are evaluated in the order of the variables their terms contain (states,
  /// then inputs; terms without a variable last), products with their constant factors first,
  /// ties by text: `a*sin(x1) - b*x2 + u1` is evaluated as written, whatever order GiNaC keeps.
  std::string text;
  /// GiNaC's own printing ("a*cos(x1)"), for summaries.
  std::string printed;
};

/// Variables of one kind, named by the field that declares them ("states", "inputs").
struct VariableGroup {
  std::string field;
  std::vector<std::string> names;
  /// False for the reference's time `t`, which is the variable and no user's name.
  bool user_names = true;
};

/// The symbols of a model (variables in group order, then parameters) and its expressions.
/// GiNaC is not thread-safe: a SymbolicModel holds a process-wide lock for its whole life, so
/// models are built one at a time (they live only while a plant or reference is made).
class SymbolicModel {
 public:
  /// @param context "expression plant" or "expression reference", for messages
  /// @throws ExpressionError for a name that is not an identifier, is used twice or is
  ///   reserved (`t`, a function of GiNaC or muParser, a GiNaC literal), or a parameter value
  ///   that is not finite.
  SymbolicModel(std::string context, std::vector<VariableGroup> groups,
                const std::vector<std::pair<std::string, double>>& parameters);
  ~SymbolicModel();
  SymbolicModel(const SymbolicModel&) = delete;
  SymbolicModel& operator=(const SymbolicModel&) = delete;

  /// Parses text, entry index of field, where the parameters and the first variable_limit
  /// variables may appear, and returns its id.
  /// @param excluded_reason says why a variable at or beyond variable_limit may not appear
  /// @throws ExpressionError: a syntax error, an undefined symbol or function, an excluded
  ///   variable, a division by an expression that is identically zero (as a rational
  ///   expression, also with the parameters' values), a value that is not a scalar.
  int Parse(const std::string& field, int index, const std::string& text, int variable_limit,
            const std::string& excluded_reason);
  /// d(expression id)/d(variable), a new id (reported as its origin's field and index).
  int Differentiate(int id, int variable);
  /// GiNaC's printing of expression id ("a*cos(x1)").
  std::string Printed(int id) const;
  /// The expression compiled for muParser.
  /// @throws ExpressionError (its origin's field and index) for a number that is not real or
  ///   a function muParser cannot evaluate (e.g. a derivative GiNaC cannot simplify).
  CompiledExpression Compile(int id);
  /// The tape of programs (each a list of expression ids, its outputs in that order): within a
  /// program each distinct subexpression is computed once, sin and cos of one argument by one
  /// operation; constant subexpressions are folded; sums and products are evaluated in the
  /// order CompiledExpression::text describes, a product with negative powers as one division
  /// of two products.
  /// @throws ExpressionError as Compile.
  Tape BuildTape(const std::vector<std::vector<int>>& programs) const;
  /// The named numbers of the compiled texts ("_k" and the hexadecimal bits of the double),
  /// for muParser constants (grows with each Compile).
  std::vector<std::pair<std::string, double>> numbers() const;

 struct Impl;  // GiNaC's objects (symbolic_expression.cc)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace lookahead::expression_internal
