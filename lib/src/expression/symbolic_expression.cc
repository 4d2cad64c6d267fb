#include "symbolic_expression.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include <ginac/ginac.h>

#include "expression_names.h"
#include "lookahead/expression/expression_limits.h"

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

// GiNaC's parse error without its position (always line 0, column 0: the lexer does not count)
// and the source location it appends: "expected ')' or ',' in argument list, got: EOF".
std::string ParserMessage(const std::string& what) {
  std::string message = what.substr(0, what.find('\n'));
  const std::string position = "parse error at line 0, column 0: ";
  const std::size_t at = message.find(position);
  if (at != std::string::npos) message.erase(0, at + position.size());
  return message;
}

// The double as a GiNaC number. CLN's floats have no subnormals (it throws "floating point
// underflow"), so a subnormal is given exactly, as the rational m 2^-1074 it is.
GiNaC::numeric ExactNumeric(double value) {
  if (value == 0.0 || std::isnormal(value)) return GiNaC::numeric(value);
  const double m = std::ldexp(value, 1074);  // an integer below 2^52 in magnitude, exact
  return GiNaC::numeric(static_cast<long>(m)) / GiNaC::numeric(2).power(1074);
}

}  // namespace

// One expression of the model: what it is and where it came from (for messages).
struct StoredExpression {
  GiNaC::ex expression;
  std::string field;
  int index;
  std::string text;
  std::string what;  // "" for the entry itself, "its derivative by x1" for a derivative
};

// GiNaC's working precision while a model lives: decimal literals are read, and Pi, Euler and
// Catalan evaluated, to kDigits decimal digits (GiNaC's default of 17 reads 0.1 as a 64-bit
// float, 1.4e-20 relative off), so the extended-precision model's constants are exact to its
// 50 digits and every double is the correctly rounded value.
constexpr int kDigits = 60;

// Sets GiNaC::Digits for its life (under the lock), then restores it.
class DigitsScope {
 public:
  DigitsScope() : saved_(GiNaC::Digits) { GiNaC::Digits = kDigits; }
  ~DigitsScope() { GiNaC::Digits = saved_; }
  DigitsScope(const DigitsScope&) = delete;
  DigitsScope& operator=(const DigitsScope&) = delete;

 private:
  long saved_;
};

struct SymbolicModel::Impl {
  std::unique_lock<std::mutex> lock{GinacMutex()};  // first: released after everything else
  DigitsScope digits;                               // second: under the lock
  std::string context;
  std::vector<GiNaC::realsymbol> variables;
  std::vector<std::string> variable_names;
  std::vector<GiNaC::realsymbol> parameters;
  std::vector<std::string> parameter_names;
  std::vector<double> parameter_doubles;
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
  // "identically zero" (as a rational expression), "... with the parameters' values", or "".
  std::string ZeroReason(const GiNaC::ex& e) const;
  void CheckValue(const StoredExpression& origin, const GiNaC::ex& e) const;
  // The double of a real number of an expression; refused beyond the normal doubles, where
  // CLN's conversion would give inf, or 0 for a subnormal.
  double DoubleOf(const StoredExpression& origin, const GiNaC::numeric& q) const {
    const GiNaC::numeric magnitude = GiNaC::abs(q);
    if (magnitude > GiNaC::numeric(std::numeric_limits<double>::max())) {
      Fail(origin, "the number " + Print(q) + " is beyond the range of doubles (above " +
                       "1.7976931348623157e308 in magnitude)");
    }
    if (!q.is_zero() && magnitude < GiNaC::numeric(std::numeric_limits<double>::min())) {
      Fail(origin, "the number " + Print(q) + " is below the normal doubles (nonzero, under " +
                       "2.2250738585072014e-308 in magnitude): its double would be subnormal "
                       "or 0; give it as a parameter, whose double is used as it is");
    }
    return q.to_double();
  }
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

  // The first variable in e, or before (after) every variable for a constant: the sort key
  // of an operand of a sum (constants last) or a product (constants first).
  int OrderKey(const GiNaC::ex& e, bool constants_first) const {
    for (std::size_t i = 0; i < model_.variables.size(); ++i) {
      if (e.has(model_.variables[i])) return static_cast<int>(i);
    }
    return constants_first ? -1 : static_cast<int>(model_.variables.size());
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
    const double value = model_.DoubleOf(origin_, q);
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

std::string SymbolicModel::Impl::ZeroReason(const GiNaC::ex& e) const {
  if (GiNaC::normal(GiNaC::expand(e)).is_zero()) return "identically zero";
  if (GiNaC::normal(GiNaC::expand(e.subs(parameter_values))).is_zero()) {
    return "identically zero with the parameters' values";
  }
  return "";
}

// Real numbers only, and no division by an expression that is identically zero.
void SymbolicModel::Impl::CheckValue(const StoredExpression& origin, const GiNaC::ex& e) const {
  if (GiNaC::is_a<GiNaC::numeric>(e) && !GiNaC::ex_to<GiNaC::numeric>(e).is_real()) {
    Fail(origin, "complex numbers are not supported", "I");
  }
  if (GiNaC::is_a<GiNaC::power>(e) && GiNaC::is_a<GiNaC::numeric>(e.op(1)) &&
      GiNaC::ex_to<GiNaC::numeric>(e.op(1)).is_negative()) {
    const std::string zero = ZeroReason(e.op(0));
    if (!zero.empty()) Fail(origin, "a division by " + Print(e.op(0)) + ", which is " + zero);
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
    impl_->parameter_doubles.push_back(value);
    impl_->parameters.emplace_back(name);
    impl_->parameter_values[impl_->parameters.back()] = ExactNumeric(value);
  }
}

SymbolicModel::~SymbolicModel() = default;

int SymbolicModel::Parse(const std::string& field, int index, const std::string& text,
                         int variable_limit, const std::string& excluded_reason) {
  const StoredExpression origin{GiNaC::ex(), field, index, text, ""};
  const int depth = NestingDepth(text);
  if (depth > kMaxExpressionNesting) {  // before GiNaC's parser recurses that deep
    impl_->Fail(origin, "nested " + std::to_string(depth) + " deep (brackets and unary signs); "
                        "the limit is " + std::to_string(kMaxExpressionNesting));
  }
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
    impl_->Fail(origin, "syntax error (" + ParserMessage(error.what()) + ")");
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

std::string SymbolicModel::Printed(int id) const {
  return Print(impl_->expressions.at(static_cast<std::size_t>(id)).expression);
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

namespace {

// Builds a Tape from expressions: registers for variables, constants (one per value) and
// results; within a program one register per distinct subexpression and per operation.
//
// The tape does not depend on how GiNaC happens to store an expression. GiNaC keeps the terms
// of a sum and the factors of a product in the order of their hash values, and those hash
// values come from addresses (the type names' in the executable, placed by ASLR) and symbol
// serials, so they differ between processes; and the order decides some of the form too: a
// product normalises a sum factor so that its first term has a positive coefficient, so one
// process stores F*(a - b) and another -F*(b - a). The builder therefore works on a canonical
// form: every subexpression e is sign * N(e), with N(e) the normalised expression whose sum
// factors have a positive first term in the builder's own order (the variables the terms
// contain, then the printed key; see Canon), signs collected into the enclosing product's
// numeric coefficient, and a difference evaluated as a subtraction. Equal canonical forms give
// the same operations in the same order, so the same tape (and the same emitted C) in every
// process. Every rewrite is exact: -(b - a) and a - b, x + (-y) and x - y, (-c)*x and -(c*x)
// are the same doubles.
class TapeBuilder {
 public:
  explicit TapeBuilder(const SymbolicModel::Impl& model) : model_(model) {
    tape_.variables = static_cast<int>(model.variables.size());
    tape_.registers = tape_.variables;
    constant_.assign(static_cast<std::size_t>(tape_.registers), false);
    values_.assign(static_cast<std::size_t>(tape_.registers), 0.0);
  }

  void BeginProgram() {
    expressions_.clear();
    operations_.clear();
    tape_.programs.emplace_back();
    tape_.outputs.emplace_back();
  }

  void Output(const StoredExpression& origin) {
    origin_ = &origin;
    tape_.outputs.back().push_back(EmitValue(origin.expression));
  }

  Tape Finish() { return std::move(tape_); }

 private:
  // e = sign * N(e); key names N(e) whatever order and sign convention GiNaC used.
  struct Canon {
    int sign = 1;
    std::string key;
  };

  static bool IntegerExponent(const GiNaC::ex& e) {
    return GiNaC::is_a<GiNaC::power>(e) && GiNaC::is_a<GiNaC::numeric>(e.op(1)) &&
           GiNaC::ex_to<GiNaC::numeric>(e.op(1)).is_integer();
  }

  static std::string Signed(const Canon& c) { return (c.sign < 0 ? "-" : "+") + c.key; }

  const Canon& CanonOf(const GiNaC::ex& e) {
    const auto found = canons_.find(e);
    if (found != canons_.end()) return found->second;
    return canons_.emplace(e, MakeCanon(e)).first->second;
  }

  Canon MakeCanon(const GiNaC::ex& e) {
    if (GiNaC::is_a<GiNaC::numeric>(e)) {
      const GiNaC::numeric& q = GiNaC::ex_to<GiNaC::numeric>(e);
      if (!q.is_real()) model_.Fail(*origin_, "complex numbers are not supported", "I");
      return {q.is_negative() ? -1 : 1, "#" + Print(GiNaC::abs(q))};
    }
    if (GiNaC::is_a<GiNaC::symbol>(e) || GiNaC::is_a<GiNaC::constant>(e)) return {1, Print(e)};
    if (GiNaC::is_a<GiNaC::add>(e)) {
      const std::vector<GiNaC::ex> terms = Ordered(Operands(e), false);
      const int first = CanonOf(terms[0]).sign;
      std::string key = "(";
      for (const GiNaC::ex& term : terms) {
        const Canon& c = CanonOf(term);
        key += (c.sign * first < 0 ? "-" : "+") + c.key;
      }
      return {first, key + ")"};
    }
    if (GiNaC::is_a<GiNaC::mul>(e)) {
      // A coefficient of magnitude 1 is only a sign (GiNaC stores x*y, -x*y as x*y*(-1) and
      // -x as x*(-1)): -x has the key of x.
      if (const std::optional<GiNaC::ex> single = SingleFactor(e)) {
        const Canon& c = CanonOf(*single);
        return {c.sign * CoefficientSign(e), c.key};
      }
      int sign = 1;
      std::string key = "*(";
      for (const GiNaC::ex& factor : Ordered(Operands(e), true)) {
        const Canon& c = CanonOf(factor);
        sign *= c.sign;
        if (c.key != "#1") key += c.key + ";";
      }
      return {sign, key + ")"};
    }
    if (GiNaC::is_a<GiNaC::power>(e)) {
      const Canon& base = CanonOf(e.op(0));
      const Canon& exponent = CanonOf(e.op(1));
      if (IntegerExponent(e)) {
        const bool odd = GiNaC::ex_to<GiNaC::numeric>(e.op(1)).is_odd();
        return {odd ? base.sign : 1, "^(" + base.key + "," + Signed(exponent) + ")"};
      }
      return {1, "^(" + Signed(base) + "," + Signed(exponent) + ")"};
    }
    if (GiNaC::is_a<GiNaC::function>(e) && e.nops() == 1) {
      return {1, GiNaC::ex_to<GiNaC::function>(e).get_name() + "(" + Signed(CanonOf(e.op(0))) +
                     ")"};
    }
    model_.Fail(*origin_, Print(e) + " cannot be evaluated numerically");
  }

  // The one factor of a product c*f with |c| = 1, else null.
  static std::optional<GiNaC::ex> SingleFactor(const GiNaC::ex& e) {
    if (e.nops() != 2 || !GiNaC::is_a<GiNaC::numeric>(e.op(1)) ||
        !GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(e.op(1))).is_equal(GiNaC::numeric(1))) {
      return std::nullopt;
    }
    return e.op(0);
  }

  static int CoefficientSign(const GiNaC::ex& e) {
    return GiNaC::ex_to<GiNaC::numeric>(e.op(1)).is_negative() ? -1 : 1;
  }

  static std::vector<GiNaC::ex> Operands(const GiNaC::ex& e) {
    std::vector<GiNaC::ex> operands;
    for (std::size_t i = 0; i < e.nops(); ++i) operands.push_back(e.op(i));
    return operands;
  }

  // Operands in evaluation order: by the first variable they contain (constants first or
  // last), then by their canonical key (the same in every process), then + before -.
  std::vector<GiNaC::ex> Ordered(std::vector<GiNaC::ex> operands, bool constants_first) {
    std::map<std::string, double> numbers;
    MuParserPrinter printer(model_, *origin_, numbers);
    std::vector<std::pair<std::tuple<int, std::string, int>, GiNaC::ex>> keyed;
    for (const GiNaC::ex& operand : operands) {
      const Canon& c = CanonOf(operand);
      keyed.push_back({{printer.OrderKey(operand, constants_first), c.key, -c.sign}, operand});
    }
    std::stable_sort(keyed.begin(), keyed.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    std::vector<GiNaC::ex> ordered;
    for (const auto& entry : keyed) ordered.push_back(entry.second);
    return ordered;
  }

  // The register of e's value.
  int EmitValue(const GiNaC::ex& e) { return Emit(e, CanonOf(e).sign); }

  // The register of s * N(e) (s = +1 or -1).
  int Emit(const GiNaC::ex& e, int s) {
    auto found = expressions_.find(e);
    if (found != expressions_.end() && found->second[s > 0] >= 0) return found->second[s > 0];
    const int result = EmitNew(e, s);
    found = expressions_.emplace(e, std::array<int, 2>{-1, -1}).first;
    found->second[s > 0] = result;
    return result;
  }

  int Negated(int reg, int s) { return s > 0 ? reg : Operation(TapeCode::kNegate, reg); }

  int EmitNew(const GiNaC::ex& e, int s) {
    if (GiNaC::is_a<GiNaC::numeric>(e)) {
      const GiNaC::numeric q = GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(e));
      return Number(s > 0 ? q : -q);
    }
    if (GiNaC::is_a<GiNaC::symbol>(e)) {
      for (std::size_t i = 0; i < model_.variables.size(); ++i) {
        if (e.is_equal(model_.variables[i])) return Negated(static_cast<int>(i), s);
      }
      for (std::size_t i = 0; i < model_.parameters.size(); ++i) {
        if (e.is_equal(model_.parameters[i])) return Constant(s * model_.parameter_doubles[i]);
      }
    }
    if (GiNaC::is_a<GiNaC::constant>(e)) {
      const GiNaC::numeric q = GiNaC::ex_to<GiNaC::numeric>(e.evalf());
      return Number(s > 0 ? q : -q);
    }
    if (GiNaC::is_a<GiNaC::add>(e)) return Sum(e, s);
    if (GiNaC::is_a<GiNaC::mul>(e)) return Product(e, s);
    if (GiNaC::is_a<GiNaC::power>(e)) return Power(e, s);
    if (GiNaC::is_a<GiNaC::function>(e) && e.nops() == 1) {
      return Negated(Function(GiNaC::ex_to<GiNaC::function>(e).get_name(), e), s);
    }
    model_.Fail(*origin_, Print(e) + " cannot be evaluated numerically");
  }

  // s * N(sum): the first term with the sign s, the others added or subtracted.
  int Sum(const GiNaC::ex& e, int s) {
    const std::vector<GiNaC::ex> terms = Ordered(Operands(e), false);
    const int first = CanonOf(terms[0]).sign;
    int result = Emit(terms[0], s);
    for (std::size_t i = 1; i < terms.size(); ++i) {
      const int relative = s * CanonOf(terms[i]).sign * first;
      result = Operation(relative > 0 ? TapeCode::kAdd : TapeCode::kSubtract, result,
                         Emit(terms[i], 1));
    }
    return result;
  }

  // The product of the normalised factors, the numeric coefficient (with the sign s) first;
  // -1 when there is none.
  int Multiply(const std::vector<GiNaC::ex>& factors, const GiNaC::numeric& coefficient) {
    int result = coefficient.is_equal(GiNaC::numeric(1)) ? -1 : Number(coefficient);
    for (const GiNaC::ex& factor : Ordered(factors, true)) {
      const int next = IntegerExponent(factor) ? PowerOf(factor.op(0), factor.op(1), 1)
                                               : Emit(factor, 1);
      result = result < 0 ? next : Operation(TapeCode::kMultiply, result, next);
    }
    return result;
  }

  // s * N(product): numerator / denominator, the denominator the factors with negative
  // numeric exponents.
  int Product(const GiNaC::ex& e, int s) {
    if (const std::optional<GiNaC::ex> single = SingleFactor(e)) return Emit(*single, s);
    std::vector<GiNaC::ex> numerator;
    std::vector<GiNaC::ex> denominator;
    GiNaC::numeric coefficient(s);
    for (std::size_t i = 0; i < e.nops(); ++i) {
      const GiNaC::ex factor = e.op(i);
      if (GiNaC::is_a<GiNaC::numeric>(factor)) {
        coefficient *= GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(factor));
      } else if (GiNaC::is_a<GiNaC::power>(factor) && GiNaC::is_a<GiNaC::numeric>(factor.op(1)) &&
                 GiNaC::ex_to<GiNaC::numeric>(factor.op(1)).is_negative()) {
        denominator.push_back(GiNaC::pow(factor.op(0), -factor.op(1)));
      } else {
        numerator.push_back(factor);
      }
    }
    const int top = numerator.empty() ? Number(coefficient) : Multiply(numerator, coefficient);
    if (denominator.empty()) return top;
    return Operation(TapeCode::kDivide, top, Multiply(denominator, GiNaC::numeric(1)));
  }

  // s * N(base^exponent).
  int Power(const GiNaC::ex& e, int s) {
    const GiNaC::ex base = e.op(0);
    const GiNaC::ex exponent = e.op(1);
    if (!GiNaC::is_a<GiNaC::numeric>(exponent)) {
      return Negated(Operation(TapeCode::kPower, EmitValue(base), EmitValue(exponent)), s);
    }
    const GiNaC::numeric q = GiNaC::ex_to<GiNaC::numeric>(exponent);
    if (q.is_integer() && q.is_negative()) {
      return Operation(TapeCode::kDivide, Constant(s), PowerOf(base, -exponent, 1));
    }
    if (q.is_integer()) return PowerOf(base, exponent, s);
    if (q.is_negative()) {
      return Operation(TapeCode::kDivide, Constant(s), EmitValue(GiNaC::pow(base, -exponent)));
    }
    if (q == GiNaC::numeric(1, 2)) return Negated(Operation(TapeCode::kSqrt, EmitValue(base)), s);
    return Negated(Operation(TapeCode::kPower, EmitValue(base), Number(q)), s);
  }

  // s * N(base)^m for a positive integer m (N(base^m) = N(base)^m).
  int PowerOf(const GiNaC::ex& base, const GiNaC::ex& exponent, int s) {
    const GiNaC::numeric m = GiNaC::ex_to<GiNaC::numeric>(exponent);
    if (m.is_negative()) {
      return Operation(TapeCode::kDivide, Constant(s), PowerOf(base, -exponent, 1));
    }
    const int b = Emit(base, 1);
    if (m == GiNaC::numeric(1)) return Negated(b, s);
    if (m == GiNaC::numeric(2)) return Negated(Operation(TapeCode::kSquare, b), s);
    if (m < GiNaC::numeric(1L << 30)) {
      return Negated(Operation(TapeCode::kPowerInteger, b, -1, static_cast<int>(m.to_long())), s);
    }
    return Negated(Operation(TapeCode::kPower, b, Number(m)), s);
  }

  int Function(const std::string& name, const GiNaC::ex& e) {
    static const std::map<std::string, TapeCode> kCodes = {
        {"tan", TapeCode::kTan},     {"asin", TapeCode::kAsin},   {"acos", TapeCode::kAcos},
        {"atan", TapeCode::kAtan},   {"sinh", TapeCode::kSinh},   {"cosh", TapeCode::kCosh},
        {"tanh", TapeCode::kTanh},   {"asinh", TapeCode::kAsinh}, {"acosh", TapeCode::kAcosh},
        {"atanh", TapeCode::kAtanh}, {"exp", TapeCode::kExp},     {"log", TapeCode::kLog},
        {"abs", TapeCode::kAbs},     {"csgn", TapeCode::kSign}};
    const int argument = EmitValue(e.op(0));
    if (name == "sin" || name == "cos") {
      const int sine = Operation(TapeCode::kSinCos, argument);
      return name == "sin" ? sine : sine + 1;
    }
    const auto code = kCodes.find(name);
    if (code == kCodes.end()) {
      model_.Fail(*origin_, "the function " + name + " in " + Print(e) +
                                " has no numeric evaluator", name);
    }
    return Operation(code->second, argument);
  }

  int NewRegisters(int count) {
    const int first = tape_.registers;
    tape_.registers += count;
    constant_.resize(static_cast<std::size_t>(tape_.registers), false);
    values_.resize(static_cast<std::size_t>(tape_.registers), 0.0);
    return first;
  }

  // A real number of the expression: its double and its exact text (TapeConstant::exact:
  // "P/Q" for a rational that is not a double exactly, GiNaC's kDigits-digit decimal for a
  // float).
  int Number(const GiNaC::numeric& q) {
    const double value = model_.DoubleOf(*origin_, q);
    if (q.is_rational()) {
      if (q.is_integer() && std::abs(value) <= 0x1p53) return Constant(value);
      return Constant(value, Print(q.numer()) + "/" + Print(q.denom()));
    }
    return Constant(value, Print(q));
  }

  // The register of a constant (one per value and exact text); exact empty: value is exact.
  int Constant(double value, const std::string& exact = "") {
    const auto key = std::make_pair(std::bit_cast<std::uint64_t>(value), exact);
    const auto found = constants_.find(key);
    if (found != constants_.end()) return found->second;
    const int index = NewRegisters(1);
    constant_[static_cast<std::size_t>(index)] = true;
    values_[static_cast<std::size_t>(index)] = value;
    tape_.constants.push_back({index, value, exact});
    constants_.emplace(key, index);
    return index;
  }

  // One operation, computed now when its operands are constants (the result a constant; for
  // sin/cos two adjacent ones), else appended to the program once per distinct operation.
  // The value of a constant register, NaN for any other.
  double ConstantValue(int reg) const {
    return constant_[static_cast<std::size_t>(reg)] ? values_[static_cast<std::size_t>(reg)]
                                                    : std::numeric_limits<double>::quiet_NaN();
  }

  int Operation(TapeCode code, int a, int b = -1, int n = 0) {
    // Exact identities (x * 1 = x / 1 = x, -1 * x = -x for every double, infinities and NaN
    // included): a parameter of value 1 (a unit mass) costs no division.
    if ((code == TapeCode::kMultiply || code == TapeCode::kDivide) && ConstantValue(b) == 1.0) {
      return a;
    }
    if (code == TapeCode::kMultiply && ConstantValue(a) == 1.0) return b;
    if (code == TapeCode::kMultiply && ConstantValue(a) == -1.0 && !constant_[b]) {
      return Operation(TapeCode::kNegate, b);
    }
    const auto key = std::make_tuple(static_cast<int>(code), a, b, n);
    const auto found = operations_.find(key);
    if (found != operations_.end()) return found->second;
    const int outputs = code == TapeCode::kSinCos ? 2 : 1;
    const bool constant = constant_[static_cast<std::size_t>(a)] &&
                          (b < 0 || constant_[static_cast<std::size_t>(b)]);
    const int out = NewRegisters(outputs);
    const TapeOperation operation{code, out, a, b < 0 ? a : b, n};
    if (constant) {
      Execute(operation, values_.data());
      tape_.folded.push_back(operation);
      for (int i = 0; i < outputs; ++i) {
        constant_[static_cast<std::size_t>(out + i)] = true;
        tape_.constants.push_back({out + i, values_[static_cast<std::size_t>(out + i)], ""});
      }
    } else {
      tape_.programs.back().push_back(operation);
    }
    operations_.emplace(key, out);
    return out;
  }

  const SymbolicModel::Impl& model_;
  const StoredExpression* origin_ = nullptr;
  Tape tape_;
  std::vector<bool> constant_;
  std::vector<double> values_;  // of the constant registers
  std::map<std::pair<std::uint64_t, std::string>, int> constants_;
  std::map<GiNaC::ex, std::array<int, 2>, GiNaC::ex_is_less> expressions_;  // this program's
  std::map<GiNaC::ex, Canon, GiNaC::ex_is_less> canons_;
  std::map<std::tuple<int, int, int, int>, int> operations_;        // this program's
};

}  // namespace

Tape SymbolicModel::BuildTape(const std::vector<std::vector<int>>& programs) const {
  TapeBuilder builder(*impl_);
  for (const std::vector<int>& program : programs) {
    builder.BeginProgram();
    for (const int id : program) builder.Output(impl_->expressions.at(static_cast<std::size_t>(id)));
  }
  return builder.Finish();
}

std::vector<std::pair<std::string, double>> SymbolicModel::numbers() const {
  return {impl_->numbers.begin(), impl_->numbers.end()};
}

}  // namespace lookahead::expression_internal
