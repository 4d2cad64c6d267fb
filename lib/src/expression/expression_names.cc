#include "expression_names.h"

#include <algorithm>
#include <array>
#include <cctype>

#include "lookahead/expression/expression_error.h"

namespace lookahead::expression_internal {
namespace {

constexpr std::array<SupportedFunction, 17> kFunctions = {{
    {"sin", "sin"},     {"cos", "cos"},     {"tan", "tan"},     {"asin", "asin"},
    {"acos", "acos"},   {"atan", "atan"},   {"sinh", "sinh"},   {"cosh", "cosh"},
    {"tanh", "tanh"},   {"asinh", "asinh"}, {"acosh", "acosh"}, {"atanh", "atanh"},
    {"exp", "exp"},     {"log", "ln"},      {"sqrt", "sqrt"},   {"abs", "abs"},
    {"pow", nullptr},  // read by GiNaC as a power, printed with ^
}};

// muParser 2.3's own functions and constants (muParser.cpp InitFun, InitConst).
constexpr std::array<std::string_view, 26> kMuParserBuiltins = {
    "sin",  "cos",   "tan",   "asin", "acos", "atan", "sinh", "cosh", "tanh",
    "asinh", "acosh", "atanh", "log2", "log10", "log", "ln",  "exp",  "sqrt",
    "sign", "rint",  "abs",   "min",  "max",  "sum",  "avg",  "_pi"};

bool IsNumberStart(const std::string& text, std::size_t i) {
  return std::isdigit(static_cast<unsigned char>(text[i])) ||
         (text[i] == '.' && i + 1 < text.size() &&
          std::isdigit(static_cast<unsigned char>(text[i + 1])));
}

// Skips a number as GiNaC's lexer reads it: digits and dots, then an optional exponent.
std::size_t SkipNumber(const std::string& text, std::size_t i) {
  while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.'))
    ++i;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
  }
  return i;
}

// The index after the '#' comment, number or identifier at i; i when there is none.
std::size_t SkipCommentOrOperand(const std::string& text, std::size_t i) {
  if (text[i] == '#') {
    while (i < text.size() && text[i] != '\n') ++i;
    return i;
  }
  if (IsNumberStart(text, i)) return SkipNumber(text, i);
  if (!std::isalpha(static_cast<unsigned char>(text[i]))) return i;
  while (i < text.size() &&
         (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_'))
    ++i;
  return i;
}

// The text, or for a long one its start, "...", its end and its length: a message stays a line.
std::string Shortened(const std::string& text) {
  constexpr std::size_t kShown = 40;
  if (text.size() <= 2 * kShown + 20) return text;
  return text.substr(0, kShown) + "..." + text.substr(text.size() - kShown) + " (" +
         std::to_string(text.size()) + " characters)";
}

}  // namespace

void ThrowExpressionError(std::string_view context, const std::string& field, int index,
                          const std::string& text, const std::string& problem,
                          const std::string& symbol) {
  std::string message = "Invalid " + std::string(context) + ": " + field;
  if (index >= 0) message += "[" + std::to_string(index) + "] = \"" + Shortened(text) + "\"";
  message += ": " + problem;
  throw ExpressionError(message, field, index, symbol);
}

bool IsIdentifier(const std::string& name) {
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

std::span<const SupportedFunction> SupportedFunctions() { return kFunctions; }

const char* MuParserFunctionName(std::string_view ginac_name) {
  if (ginac_name == "csgn") return "sign";  // d|x|/dx for a real x
  for (const SupportedFunction& function : kFunctions) {
    if (ginac_name == function.ginac_name) return function.muparser_name;
  }
  return nullptr;
}

bool IsMuParserBuiltin(const std::string& name) {
  return std::find(kMuParserBuiltins.begin(), kMuParserBuiltins.end(), name) !=
             kMuParserBuiltins.end() ||
         name == "_e";
}

bool IsGinacLiteral(const std::string& name) {
  return name == "I" || name == "Pi" || name == "Euler" || name == "Catalan";
}

std::vector<Identifier> IdentifiersOf(const std::string& text) {
  std::vector<Identifier> identifiers;
  std::size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (text[i] == '#') {  // a comment to the end of the line
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (IsNumberStart(text, i)) {
      i = SkipNumber(text, i);
    } else if (std::isalpha(c)) {
      const std::size_t start = i;
      while (i < text.size() &&
             (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_'))
        ++i;
      std::size_t next = i;
      while (next < text.size() && std::isspace(static_cast<unsigned char>(text[next]))) ++next;
      identifiers.push_back({text.substr(start, i - start), next < text.size() && text[next] == '('});
    } else {
      ++i;
    }
  }
  return identifiers;
}

int NestingDepth(const std::string& text) {
  std::vector<int> signs = {0};  // the unary signs open in each open bracket (and the text)
  int depth = 0;
  int deepest = 0;
  bool operand_expected = true;  // a sign here is unary
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    const std::size_t next = SkipCommentOrOperand(text, i);
    if (next != i) {
      operand_expected = operand_expected && c == '#';
      i = next;
      continue;
    }
    if (c == '(' || c == '[' || c == '{') {
      signs.push_back(0);
      ++depth;
      operand_expected = true;
    } else if ((c == ')' || c == ']' || c == '}' || c == ',') && signs.size() > 1) {
      depth -= signs.back();  // the argument's or bracket's signs end here
      signs.back() = 0;
      if (c != ',') {
        signs.pop_back();
        --depth;
      }
      operand_expected = c == ',';
    } else if ((c == '+' || c == '-') && operand_expected) {
      ++signs.back();
      ++depth;
    } else if (c == '+' || c == '-' || c == '*' || c == '/' || c == '^') {
      operand_expected = true;
    }
    deepest = std::max(deepest, depth);
    ++i;
  }
  return deepest;
}

}  // namespace lookahead::expression_internal
