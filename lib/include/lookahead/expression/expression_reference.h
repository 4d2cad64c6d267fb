#pragma once
/// @file
/// A reference written as expressions in t: r(t) with its exact derivative r'(t) (symbolic, by
/// GiNaC), evaluated from a compiled program as ExpressionPlant's. In the library target
/// lookahead::expression.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "lookahead/control/reference.h"
#include "lookahead/expression/expression_error.h"
#include "lookahead/expression/expression_limits.h"

namespace lookahead {

class ExpressionReference;

/// Internals of the expression library, not an interface.
namespace expression_internal {
struct Tape;
/// The reference's evaluation tape (lib/src/expression/tape.h; programs 0: r(t), 1: r'(t)),
/// for the C emitter. Built whatever the evaluator.
const Tape& ReferenceTape(const ExpressionReference& reference);
}  // namespace expression_internal

/// r(t) as text: k expressions in `t` and the parameters, with the syntax and functions of
/// ExpressionPlantSpec.
struct ExpressionReferenceSpec {
  /// k >= 1 expressions in t, e.g. {"pi6 + amp*sin(t)"}.
  std::vector<std::string> r;
  /// name = value, in order; values finite.
  std::vector<std::pair<std::string, double>> parameters;
  /// "tape" (default) or "muparser", as ExpressionPlantSpec::evaluator.
  std::string evaluator = "tape";
};

/// A Reference r(t) from an ExpressionReferenceSpec with r'(t) by symbolic differentiation.
/// Value and Derivative allocate nothing and are safe from several threads at once (a pool of
/// evaluators, as ExpressionPlant's).
class ExpressionReference final : public Reference {
 public:
  /// @throws ExpressionError (field "r" or "parameters", with index and symbol): no
  ///   expression or more than kMaxExpressionDimension, one nested deeper than
  ///   kMaxExpressionNesting, a syntax error, an undefined symbol, a reserved or repeated
  ///   parameter name, a non-finite parameter value, a division by an identically zero
  ///   expression, a number beyond the range of normal doubles.
  explicit ExpressionReference(const ExpressionReferenceSpec& spec);
  ~ExpressionReference() override;
  ExpressionReference(const ExpressionReference&) = delete;
  ExpressionReference& operator=(const ExpressionReference&) = delete;

  int dimension() const override;
  void Value(double t, VectorRef r) const override;
  void Derivative(double t, VectorRef r_dot) const override;
  /// "expression(r = [\"pi6 + amp*sin(t)\"], r' = [\"amp*cos(t)\"], amp = 0.3927, ...)".
  std::string Describe() const override;
  /// The spec the reference was made from (for code generation).
  const ExpressionReferenceSpec& spec() const;

  /// r'(t) as printed by GiNaC, one entry per component.
  const std::vector<std::string>& derivative_expressions() const;

 private:
  friend const expression_internal::Tape& expression_internal::ReferenceTape(
      const ExpressionReference& reference);
  struct Model;
  std::unique_ptr<Model> model_;
};

/// A Reference r(t) with its exact derivative r'(t) (an ExpressionReference).
/// @throws ExpressionError as ExpressionReference's constructor.
std::unique_ptr<Reference> MakeExpressionReference(const ExpressionReferenceSpec& spec);

}  // namespace lookahead
