#include "ginac_c_printer.h"

#include <ginac/ginac.h>

#include <cmath>
#include <cstdio>
#include <mutex>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace lookahead::codegen_internal {
namespace {

// GiNaC is not thread-safe: one printer at a time.
std::mutex& GinacMutex() {
  static std::mutex mutex;
  return mutex;
}

// float: the <math.h> functions of float (sinf, ...).
std::string ToFloatFunctions(const std::string& text) {
  static const std::regex functions(
      R"(\b(sin|cos|tan|asin|acos|atan|sinh|cosh|tanh|asinh|acosh|atanh|exp|log|sqrt|pow|fabs)\()");
  return std::regex_replace(text, functions, "$1f(");
}

}  // namespace

std::string CLiteral(double value, CScalarType precision) {
  if (std::isinf(value)) {
    return std::string(value < 0 ? "-" : "") + (precision == CScalarType::kFloat ? "HUGE_VALF" : "HUGE_VAL");
  }
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", value);
  std::string text = buffer;
  if (precision == CScalarType::kFloat) text = "(float)" + text;
  return "(" + text + ")";
}

GinacCPrinter::GinacCPrinter(std::vector<std::pair<std::string, std::string>> variables,
                             std::vector<std::pair<std::string, double>> parameters,
                             CScalarType precision)
    : variables_(std::move(variables)), parameters_(std::move(parameters)),
      precision_(precision) {}

std::string GinacCPrinter::ParameterDeclarations() const {
  const char* real = precision_ == CScalarType::kFloat ? "float" : "double";
  std::string out;
  for (const auto& [name, value] : parameters_) {
    out += "  const " + std::string(real) + " p_" + name + " = " + CLiteral(value, precision_) +
           ";\n  (void)p_" + name + ";\n";
  }
  return out;
}

namespace {

struct Parsed {
  GiNaC::lst symbols;
  std::vector<GiNaC::ex> expressions;
};

Parsed Parse(const std::vector<std::pair<std::string, std::string>>& variables,
             const std::vector<std::pair<std::string, double>>& parameters,
             const std::vector<std::string>& expressions) {
  GiNaC::symtab table;
  Parsed parsed;
  for (const auto& [name, c_text] : variables) {
    GiNaC::symbol s(c_text);
    table[name] = s;
    parsed.symbols.append(s);
  }
  for (const auto& [name, value] : parameters) table[name] = GiNaC::symbol("p_" + name);
  GiNaC::parser reader(table, true);
  for (const std::string& text : expressions) parsed.expressions.push_back(reader(text));
  return parsed;
}

std::string Print(const GiNaC::ex& e, CScalarType precision) {
  std::ostringstream os;
  if (precision == CScalarType::kFloat) {
    e.print(GiNaC::print_csrc_float(os));
    return ToFloatFunctions(os.str());
  }
  e.print(GiNaC::print_csrc_double(os));
  return os.str();
}

}  // namespace

std::string GinacCPrinter::Assignments(const std::vector<std::string>& expressions,
                                       const std::string& target) const {
  std::lock_guard<std::mutex> lock(GinacMutex());
  const Parsed parsed = Parse(variables_, parameters_, expressions);
  std::string out;
  for (std::size_t i = 0; i < parsed.expressions.size(); ++i) {
    out += "  " + target + "[" + std::to_string(i) + "] = " +
           Print(parsed.expressions[i], precision_) + ";\n";
  }
  return out;
}

std::string GinacCPrinter::JacobianAssignments(const std::vector<std::string>& expressions,
                                               const std::vector<int>& variables,
                                               const std::string& target) const {
  std::lock_guard<std::mutex> lock(GinacMutex());
  const Parsed parsed = Parse(variables_, parameters_, expressions);
  std::string out;
  const std::size_t columns = variables.size();
  for (std::size_t i = 0; i < parsed.expressions.size(); ++i) {
    for (std::size_t j = 0; j < columns; ++j) {
      const GiNaC::symbol& s = GiNaC::ex_to<GiNaC::symbol>(parsed.symbols.op(variables[j]));
      out += "  " + target + "[" + std::to_string(i * columns + j) + "] = " +
             Print(parsed.expressions[i].diff(s), precision_) + ";\n";
    }
  }
  return out;
}

}  // namespace lookahead::codegen_internal
