#include "symbolic_expression.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <ginac/ginac.h>

#include "expression_names.h"

namespace lookahead::expression_internal {
namespace {

// GiNaC's reference counts and caches are not thread-safe: every use of it in the process
// (which is only here) holds this lock.
std::mutex& GinacMutex() {
  static std::mutex mutex;
  return mutex;
}

bool IsGinacFunctionName(const std::string& name) {
  for (const auto& entry : GiNaC::get_default_reader()) {
    if (entry.first.first == name) return true;
  }
  return false;
}

// GiNaC's reader restricted to the functions muParser can evaluate: any other call is an
// unknown function to the parser.
GiNaC::prototype_table SupportedReader() {
  GiNaC::prototype_table table;
  for (const auto& entry : GiNaC::get_default_reader()) {
    for (const SupportedFunction& function : SupportedFunctions()) {
      if (entry.first.first == function.ginac_name) table.insert(entry);
    }
  }
  return table;
}

std::string Print(const GiNaC::ex& e) {
  std::ostringstream stream;
  stream << e;
  return stream.str();
}

// One expression of the model: what it is and where it came from (for messages).
struct StoredExpression {
  GiNaC::ex expression;
  std::string field;
  int index;
  std::string text;
  std::string what;  // "" for the entry itself, "its derivative by x1" for a derivative
};

}  // namespace

struct SymbolicModel::Impl {
  std::unique_lock<std::mutex> lock{GinacMutex()};  // first: released after everything else
  std::string context;
  std::vector<GiNaC::realsymbol> variables;
  std::vector<std::string> variable_names;
  std::vector<GiNaC::realsymbol> parameters;
  std::vector<std::string> parameter_names;
  GiNaC::exmap parameter_values;
  GiNaC::prototype_table functions = SupportedReader();
  std::vector<StoredExpression> expressions;
  std::map<std::string, double> numbers;  // the named numbers of the compiled texts

  [[noreturn]] void Fail(const StoredExpression& origin, const std::string& problem,
                         const std::string& symbol = "") const {
    const std::string prefix = origin.what.empty() ? "" : origin.what + ": ";
    ThrowExpressionError(context, origin.field, origin.index, origin.text, prefix + problem,
                         symbol);
  }

  void CheckName(std::map<std::string, std::string>& seen, const std::string& field, int index,
                 const std::string& name) const;
  GiNaC::symtab Symbols(int variable_limit) const;
  void ReportUnknownName(const StoredExpression& origin, const GiNaC::symtab& symbols,
                         const std::string& excluded_reason) const;
  bool IdenticallyZero(const GiNaC::ex& e) const;
  void CheckValue(const StoredExpression& origin, const GiNaC::ex& e) const;
};

namespace {

// Prints an expression as muParser text: every operation parenthesised (so muParser's
// precedence of unary minus and ^ never matters), functions by their muParser names, numbers
// other than small integers as named constants holding their exact double.
class MuParserPrinter {
 public:
  MuParserPrinter(const SymbolicModel::Impl& model, const StoredExpression& origin,
                  std::map<std::string, double>& numbers)
      : model_(model), origin_(origin), numbers_(numbers) {}

  std::string Print(const GiNaC::ex& e) {
    if (GiNaC::is_a<GiNaC::numeric>(e)) return Number(GiNaC::ex_to<GiNaC::numeric>(e));
    if (GiNaC::is_a<GiNaC::symbol>(e)) return GiNaC::ex_to<GiNaC::symbol>(e).get_name();
    if (GiNaC::is_a<GiNaC::constant>(e)) return Number(GiNaC::ex_to<GiNaC::numeric>(e.evalf()));
    if (GiNaC::is_a<GiNaC::add>(e)) return Join(e, "+", false);
    if (GiNaC::is_a<GiNaC::mul>(e)) return Join(e, "*", true);
    if (GiNaC::is_a<GiNaC::power>(e)) return Power(e.op(0), e.op(1));
    if (GiNaC::is_a<GiNaC::function>(e)) {
      const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
      const char* muparser_name = MuParserFunctionName(name);
      if (muparser_name == nullptr || e.nops() != 1) {
        model_.Fail(origin_, "the function " + name + " in " + expression_internal::Print(e) +
                                 " has no numeric evaluator", name);
      }
      return std::string(muparser_name) + "(" + Print(e.op(0)) + ")";
    }
    model_.Fail(origin_, expression_internal::Print(e) + " cannot be evaluated numerically");
  }

 private:
  // The operands of a sum (constants_first false) or a product (true), in the order of the
  // variables they contain, constants first or last, ties by their text.
  std::string Join(const GiNaC::ex& e, const char* operation, bool constants_first) {
    std::vector<std::pair<int, std::string>> operands;
    for (std::size_t i = 0; i < e.nops(); ++i) {
      operands.emplace_back(OrderKey(e.op(i), constants_first), Print(e.op(i)));
    }
    std::sort(operands.begin(), operands.end());
    std::string text = "(";
    for (std::size_t i = 0; i < operands.size(); ++i) {
      if (i > 0) text += operation;
      text += operands[i].second;
    }
    return text + ")";
  }

  // The first variable in e, or before (after) every variable for a constant.
  int OrderKey(const GiNaC::ex& e, bool constants_first) const {
    for (std::size_t i = 0; i < model_.variables.size(); ++i) {
      if (e.has(model_.variables[i])) return static_cast<int>(i);
    }
    return constants_first ? -1 : static_cast<int>(model_.variables.size());
  }

  std::string Power(const GiNaC::ex& base, const GiNaC::ex& exponent) {
    if (!GiNaC::is_a<GiNaC::numeric>(exponent)) {
      return "(" + Print(base) + "^" + Print(exponent) + ")";
    }
    const GiNaC::numeric q = GiNaC::ex_to<GiNaC::numeric>(exponent);
    if (q == GiNaC::numeric(1, 2)) return "sqrt(" + Print(base) + ")";
    if (q == GiNaC::numeric(-1, 2)) return "(1/sqrt(" + Print(base) + "))";
    if (q.is_integer() && q.is_negative()) {  // 1/b^m: a division is exact where pow is not
      const GiNaC::numeric m = -q;
      return m == GiNaC::numeric(1) ? "(1/" + Print(base) + ")"
                    : "(1/(" + Print(base) + "^" + Number(m) + "))";
    }
    return "(" + Print(base) + "^" + Number(q) + ")";
  }

  std::string Number(const GiNaC::numeric& q) {
    if (!q.is_real()) model_.Fail(origin_, "complex numbers are not supported", "I");
    if (q.is_integer() && GiNaC::abs(q) < GiNaC::numeric(1L << 30)) {
      const long value = q.to_long();
      return value < 0 ? "(" + std::to_string(value) + ")" : std::to_string(value);
    }
    // Named by its bits: one name per value, the same in every model and every run.
    const double value = q.to_double();
    char name[24];
    std::snprintf(name, sizeof name, "_k%016llx",
                  static_cast<unsigned long long>(std::bit_cast<std::uint64_t>(value)));
    numbers_.emplace(name, value);
    return name;
  }

  const SymbolicModel::Impl& model_;
  const StoredExpression& origin_;
  std::map<std::string, double>& numbers_;
};

}  // namespace

void SymbolicModel::Impl::CheckName(std::map<std::string, std::string>& seen,
                                    const std::string& field, int index,
                                    const std::string& name) const {
  const auto fail = [&](const std::string& problem) {
    ThrowExpressionError(context, field, index, name, problem, name);
  };
  if (!IsIdentifier(name)) fail("not a name (a letter, then letters, digits or '_')");
  if (name == "t") fail("the name t is reserved for time");
  if (IsGinacLiteral(name)) fail("the name collides with the constant " + name);
  if (IsGinacFunctionName(name) || IsMuParserBuiltin(name)) {
    fail("the name collides with the function " + name);
  }
  const std::string here = field + "[" + std::to_string(index) + "]";
  const auto [where, inserted] = seen.emplace(name, here);
  if (!inserted) fail("the name " + name + " is used twice (also " + where->second + ")");
}

GiNaC::symtab SymbolicModel::Impl::Symbols(int variable_limit) const {
  GiNaC::symtab symbols;
  for (int i = 0; i < variable_limit; ++i) symbols[variable_names[i]] = variables[i];
  for (std::size_t i = 0; i < parameters.size(); ++i) symbols[parameter_names[i]] = parameters[i];
  return symbols;
}

// After a failed parse: the first identifier that is neither a symbol of this expression, a
// supported function nor a literal is the culprit.
void SymbolicModel::Impl::ReportUnknownName(const StoredExpression& origin,
                                            const GiNaC::symtab& symbols,
                                            const std::string& excluded_reason) const {
  for (const Identifier& identifier : IdentifiersOf(origin.text)) {
    const std::string& name = identifier.name;
    if (identifier.called) {
      if (MuParserFunctionName(name) != nullptr || name == "pow") continue;
      Fail(origin, "unknown function '" + name + "'", name);
    }
    if (symbols.count(name) != 0 || IsGinacLiteral(name)) continue;
    for (const std::string& variable : variable_names) {
      if (variable == name) Fail(origin, "'" + name + "' is " + excluded_reason, name);
    }
    if (name == "t") {
      Fail(origin, "undefined symbol 't' (a plant is autonomous: no time in f or h)", name);
    }
    Fail(origin, "undefined symbol '" + name + "'", name);
  }
}

bool SymbolicModel::Impl::IdenticallyZero(const GiNaC::ex& e) const {
  if (GiNaC::normal(GiNaC::expand(e)).is_zero()) return true;
  return GiNaC::normal(GiNaC::expand(e.subs(parameter_values))).is_zero();
}

// Real numbers only, and no division by an expression that is identically zero.
void SymbolicModel::Impl::CheckValue(const StoredExpression& origin, const GiNaC::ex& e) const {
  if (GiNaC::is_a<GiNaC::numeric>(e) && !GiNaC::ex_to<GiNaC::numeric>(e).is_real()) {
    Fail(origin, "complex numbers are not supported", "I");
  }
  if (GiNaC::is_a<GiNaC::power>(e) && GiNaC::is_a<GiNaC::numeric>(e.op(1)) &&
      GiNaC::ex_to<GiNaC::numeric>(e.op(1)).is_negative() && IdenticallyZero(e.op(0))) {
    Fail(origin, "a division by " + Print(e.op(0)) +
                     ", which is identically zero (with the parameters' values)");
  }
  for (std::size_t i = 0; i < e.nops(); ++i) CheckValue(origin, e.op(i));
}

SymbolicModel::SymbolicModel(std::string context, std::vector<VariableGroup> groups,
                             const std::vector<std::pair<std::string, double>>& parameters)
    : impl_(std::make_unique<Impl>()) {
  impl_->context = std::move(context);
  std::map<std::string, std::string> seen;
  for (const VariableGroup& group : groups) {
    for (std::size_t i = 0; i < group.names.size(); ++i) {
      if (group.user_names) impl_->CheckName(seen, group.field, static_cast<int>(i), group.names[i]);
      impl_->variable_names.push_back(group.names[i]);
      impl_->variables.emplace_back(group.names[i]);
    }
  }
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const auto& [name, value] = parameters[i];
    impl_->CheckName(seen, "parameters", static_cast<int>(i), name);
    if (!std::isfinite(value)) {
      ThrowExpressionError(impl_->context, "parameters", static_cast<int>(i), name,
                           "the value " + std::to_string(value) + " is not finite", name);
    }
    impl_->parameter_names.push_back(name);
    impl_->parameters.emplace_back(name);
    impl_->parameter_values[impl_->parameters.back()] = GiNaC::numeric(value);
  }
}

SymbolicModel::~SymbolicModel() = default;

int SymbolicModel::Parse(const std::string& field, int index, const std::string& text,
                         int variable_limit, const std::string& excluded_reason) {
  const StoredExpression origin{GiNaC::ex(), field, index, text, ""};
  const GiNaC::symtab symbols = impl_->Symbols(variable_limit);
  GiNaC::ex expression;
  try {
    GiNaC::parser reader(symbols, /*strict=*/true, impl_->functions);
    expression = reader(text);
  } catch (const std::domain_error& error) {  // GiNaC's pole_error: 1/0, x/(x - x), log(0)
    const std::string what = error.what();
    impl_->Fail(origin, what.find("division by zero") != std::string::npos
                            ? "a division by an expression that is identically zero"
                            : "undefined at parse time (" + what + ")");
  } catch (const std::overflow_error&) {  // a numeric division by zero
    impl_->Fail(origin, "a division by an expression that is identically zero");
  } catch (const std::exception& error) {  // unknown symbol or function, or the syntax
    impl_->ReportUnknownName(origin, symbols, excluded_reason);
    impl_->Fail(origin, std::string("syntax error (") + error.what() + ")");
  }
  if (GiNaC::is_a<GiNaC::lst>(expression)) impl_->Fail(origin, "a list, not one expression");
  impl_->CheckValue(origin, expression);
  impl_->expressions.push_back({expression, field, index, text, ""});
  return static_cast<int>(impl_->expressions.size()) - 1;
}

int SymbolicModel::Differentiate(int id, int variable) {
  const StoredExpression& origin = impl_->expressions.at(static_cast<std::size_t>(id));
  StoredExpression derivative{origin.expression.diff(impl_->variables.at(variable)),
                              origin.field, origin.index, origin.text,
                              "its derivative by " + impl_->variable_names.at(variable)};
  impl_->expressions.push_back(std::move(derivative));
  return static_cast<int>(impl_->expressions.size()) - 1;
}

CompiledExpression SymbolicModel::Compile(int id) {
  const StoredExpression& stored = impl_->expressions.at(static_cast<std::size_t>(id));
  CompiledExpression compiled;
  compiled.printed = Print(stored.expression);
  for (std::size_t i = 0; i < impl_->variables.size(); ++i) {
    if (stored.expression.is_equal(impl_->variables[i])) {
      compiled.kind = CompiledExpression::Kind::kVariable;
      compiled.variable = static_cast<int>(i);
      compiled.text = impl_->variable_names[i];
      return compiled;
    }
    if (stored.expression.has(impl_->variables[i])) {
      compiled.kind = CompiledExpression::Kind::kBytecode;
    }
  }
  compiled.text = MuParserPrinter(*impl_, stored, impl_->numbers).Print(stored.expression);
  return compiled;
}

std::vector<std::pair<std::string, double>> SymbolicModel::numbers() const {
  return {impl_->numbers.begin(), impl_->numbers.end()};
}

}  // namespace lookahead::expression_internal
