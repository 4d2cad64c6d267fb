// The generated reference r(t) and r'(t), in the arithmetic of the library's references.
#include "codegen_parts.h"
#include "c_literal.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/control/ramp_reference.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/control/sum_reference.h"
#ifdef LOOKAHEAD_CODEGEN_WITH_EXPRESSIONS
#include "../expression/tape_c_source.h"
#include "lookahead/expression/expression_reference.h"
#endif

namespace lookahead::codegen_internal {
namespace {

std::string Lit(double value, const ControllerLayout& l) { return CLiteral(value, l.precision); }

std::string Function(const std::string& name, const std::string& body) {
  return "static void " + name + "($R t, $R* r) {\n  (void)t;\n" + body + "}\n\n";
}

// The functions NAME_value and NAME_rate of `reference` (terms of a sum first).
std::string Emit(const Reference& reference, const std::string& name,
                 const ControllerLayout& l) {
  std::string value, rate;
  if (const auto* c = dynamic_cast<const ConstantReference*>(&reference)) {
    for (Eigen::Index i = 0; i < c->value().size(); ++i) {
      value += "  r[" + std::to_string(i) + "] = " + Lit(c->value()(i), l) + ";\n";
      rate += "  r[" + std::to_string(i) + "] = LIT(0.0);\n";
    }
  } else if (const auto* ramp = dynamic_cast<const RampReference*>(&reference)) {
    for (Eigen::Index i = 0; i < ramp->offset().size(); ++i) {
      const std::string at = "  r[" + std::to_string(i) + "] = ";
      value += at + Lit(ramp->offset()(i), l) + " + t * " + Lit(ramp->slope()(i), l) + ";\n";
      rate += at + Lit(ramp->slope()(i), l) + ";\n";
    }
  } else if (const auto* s = dynamic_cast<const SinusoidReference*>(&reference)) {
    for (Eigen::Index i = 0; i < s->offset().size(); ++i) {
      const std::string at = "  r[" + std::to_string(i) + "] = ";
      const std::string omega = Lit(s->omega()(i), l);
      const std::string angle = omega + " * t + " + Lit(s->phase()(i), l);
      value += at + Lit(s->offset()(i), l) + " + SIN(" + angle + ") * " +
               Lit(s->amplitude()(i), l) + ";\n";
      rate += at + "(" + omega + " * COS(" + angle + ")) * " + Lit(s->amplitude()(i), l) +
              ";\n";
    }
  } else if (const auto* sum = dynamic_cast<const SumReference*>(&reference)) {
    std::string terms;
    for (std::size_t j = 0; j < sum->terms().size(); ++j) {
      const std::string term = name + "_" + std::to_string(j);
      terms += Emit(*sum->terms()[j], term, l);
      for (const char* kind : {"_value", "_rate"}) {
        std::string& body = std::string(kind) == "_value" ? value : rate;
        if (j == 0) {
          body += "  " + term + kind + "(t, r);\n";
        } else {
          body += "  " + term + kind + "(t, s);\n  for (i = 0; i < $P_K; ++i) r[i] += s[i];\n";
        }
      }
    }
    const std::string locals = "  $R s[$P_K];\n  int i;\n";
    return terms + Function(name + "_value", locals + value + "  (void)s; (void)i;\n") +
           Function(name + "_rate", locals + rate + "  (void)s; (void)i;\n");
#ifdef LOOKAHEAD_CODEGEN_WITH_EXPRESSIONS
  } else if (const auto* e = dynamic_cast<const ExpressionReference*>(&reference)) {
    // The reference's own tape printed (as the plant's): the library's operations in its
    // order, the same text in every process.
    const expression_internal::Tape& tape = expression_internal::ReferenceTape(*e);
    const bool single = l.precision == CScalarType::kFloat;
    std::vector<std::string> targets;
    for (int i = 0; i < e->dimension(); ++i) targets.push_back("r[" + std::to_string(i) + "]");
    value = expression_internal::EmitTapeBody(tape, 0, {"t"}, targets, single);
    rate = expression_internal::EmitTapeBody(tape, 1, {"t"}, targets, single);
#endif
  } else {
    throw CodegenUnsupported("reference.type", "\"" + reference.Describe() +
                                                   "\": the generator knows constant, ramp, "
                                                   "sinusoid, sum and expression references");
  }
  return Function(name + "_value", value) + Function(name + "_rate", rate);
}

}  // namespace

std::string ReferenceFunctions(const Reference& reference, const ControllerLayout& layout) {
  std::string text = "/* The reference r(t) and its rate r'(t). */\n" +
                     Emit(reference, "$P_reference", layout);
  const bool single = layout.precision == CScalarType::kFloat;
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"SIN(", single ? "sinf(" : "sin("},
                                 {"COS(", single ? "cosf(" : "cos("}}) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
      text.replace(at, from.size(), to);
    }
  }
  return text;
}

}  // namespace lookahead::codegen_internal
