#pragma once
// Private to lookahead_expression: the one shape of its error messages, which names are
// identifiers, the functions an expression may call, and the identifiers of a text (for
// naming an undefined symbol in a message; GiNaC's parser decides what is valid). No GiNaC or
// muParser here.

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace lookahead::expression_internal {

/// Throws ExpressionError with the message
///   "Invalid <context>: <field>[<index>] = \"<text>\": <problem>"   (index >= 0)
///   "Invalid <context>: <field>: <problem>"                          (index < 0)
/// the text shortened to its first and last 40 characters when it is longer than 100.
[[noreturn]] void ThrowExpressionError(std::string_view context, const std::string& field,
                                       int index, const std::string& text,
                                       const std::string& problem, const std::string& symbol);

/// A name a user may give: a letter, then letters, digits or '_' (what GiNaC's lexer reads as
/// one identifier and muParser accepts as a variable name).
bool IsIdentifier(const std::string& name);

/// A function an expression may call, by GiNaC's name, and its name in muParser.
struct SupportedFunction {
  const char* ginac_name;
  const char* muparser_name;
};
/// sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh exp log sqrt abs (and pow,
/// which GiNaC's parser turns into a power).
std::span<const SupportedFunction> SupportedFunctions();
/// The muParser name of GiNaC's function ginac_name ("log" -> "ln", csgn -> "sign"), or
/// nullptr when muParser has none.
const char* MuParserFunctionName(std::string_view ginac_name);
/// True for a name muParser defines itself (its functions and constants), which a variable,
/// parameter or constant may not take.
bool IsMuParserBuiltin(const std::string& name);
/// True for GiNaC's literals I, Pi, Euler, Catalan.
bool IsGinacLiteral(const std::string& name);

/// An identifier in an expression's text, and whether '(' follows it (a call).
struct Identifier {
  std::string name;
  bool called = false;
};
/// The identifiers of text in order, numbers (with their exponents) and '#' comments skipped,
/// the way GiNaC's lexer splits it.
std::vector<Identifier> IdentifiersOf(const std::string& text);

/// How deep GiNaC's parser recurses on text: the most open brackets ( [ { plus the unary signs
/// inside each open one (a sign's recursion lasts to the end of its bracket or argument), read
/// the way GiNaC's lexer splits it. Counted without recursion, on any text.
int NestingDepth(const std::string& text);

}  // namespace lookahead::expression_internal
