#include "lookahead/expression/expression_reference.h"

#include "evaluator_pool.h"
#include "expression_names.h"
#include "lookahead/core/validation.h"
#include "model_evaluator.h"
#include "symbolic_expression.h"

namespace lookahead {
namespace {

using expression_internal::ModelEvaluator;

constexpr const char* kReferenceContext = "expression reference";

enum Program : int {
  kValue = 0,       // r(t) (k)
  kDerivative = 1,  // r'(t) (k)
};

std::string QuotedList(const std::vector<std::string>& texts) {
  std::string list = "[";
  for (std::size_t i = 0; i < texts.size(); ++i) {
    if (i > 0) list += ", ";
    list += "\"" + texts[i] + "\"";
  }
  return list + "]";
}

}  // namespace

struct ExpressionReference::Model {
  ExpressionReferenceSpec spec;
  std::vector<std::string> derivatives;
  expression_internal::Evaluation evaluation;
  // Last: its evaluators refer to evaluation.
  std::unique_ptr<expression_internal::EvaluatorPool<ModelEvaluator>> pool;
};

ExpressionReference::ExpressionReference(const ExpressionReferenceSpec& spec)
    : model_(std::make_unique<Model>()) {
  Model& model = *model_;
  model.spec = spec;
  if (!expression_internal::IsEvaluatorName(spec.evaluator)) {
    expression_internal::ThrowExpressionError(
        kReferenceContext, "evaluator", -1, "",
        "unknown evaluator '" + spec.evaluator + "'; must be tape or muparser", spec.evaluator);
  }
  {
    expression_internal::SymbolicModel symbols(kReferenceContext, {{"t", {"t"}, false}},
                                               spec.parameters);
    if (spec.r.empty()) {
      expression_internal::ThrowExpressionError(kReferenceContext, "r", -1, "",
                                                "no expressions; must have at least one", "");
    }
    if (spec.r.size() > static_cast<std::size_t>(kMaxExpressionDimension)) {
      expression_internal::ThrowExpressionError(
          kReferenceContext, "r", -1, "",
          "has " + std::to_string(spec.r.size()) + " entries; the limit is " +
              std::to_string(kMaxExpressionDimension),
          "");
    }
    std::vector<std::vector<int>> programs(2);
    for (std::size_t i = 0; i < spec.r.size(); ++i) {
      const int id = symbols.Parse("r", static_cast<int>(i), spec.r[i], 1, "");
      programs[kValue].push_back(id);
      programs[kDerivative].push_back(symbols.Differentiate(id, 0));
      model.derivatives.push_back(symbols.Printed(programs[kDerivative].back()));
    }
    model.evaluation = expression_internal::MakeEvaluation(symbols, programs, {"t"},
                                                           spec.parameters, spec.evaluator);
  }
  const expression_internal::Evaluation* evaluation = &model.evaluation;
  model.pool = std::make_unique<expression_internal::EvaluatorPool<ModelEvaluator>>(
      [evaluation] { return std::make_unique<ModelEvaluator>(*evaluation); });
}

ExpressionReference::~ExpressionReference() = default;

int ExpressionReference::dimension() const { return static_cast<int>(model_->spec.r.size()); }

void ExpressionReference::Value(double t, VectorRef r) const {
  const auto evaluator = model_->pool->Acquire();
  evaluator->variables()[0] = t;
  const expression_internal::ProgramResults results = evaluator->Run(kValue);
  for (Eigen::Index i = 0; i < r.size(); ++i) r(i) = results[static_cast<int>(i)];
}

void ExpressionReference::Derivative(double t, VectorRef r_dot) const {
  const auto evaluator = model_->pool->Acquire();
  evaluator->variables()[0] = t;
  const expression_internal::ProgramResults results = evaluator->Run(kDerivative);
  for (Eigen::Index i = 0; i < r_dot.size(); ++i) r_dot(i) = results[static_cast<int>(i)];
}

const ExpressionReferenceSpec& ExpressionReference::spec() const { return model_->spec; }

std::string ExpressionReference::Describe() const {
  std::string text = "expression(r = " + QuotedList(model_->spec.r) +
                     ", r' = " + QuotedList(model_->derivatives);
  for (const auto& [name, value] : model_->spec.parameters) {
    text += ", " + name + " = " + FormatNumber(value);
  }
  return text + ")";
}

const std::vector<std::string>& ExpressionReference::derivative_expressions() const {
  return model_->derivatives;
}

const expression_internal::Tape& expression_internal::ReferenceTape(
    const ExpressionReference& reference) {
  return *reference.model_->evaluation.tape;
}

std::unique_ptr<Reference> MakeExpressionReference(const ExpressionReferenceSpec& spec) {
  return std::make_unique<ExpressionReference>(spec);
}

}  // namespace lookahead
