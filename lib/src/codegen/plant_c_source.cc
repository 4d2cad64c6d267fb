#include "lookahead/codegen/plant_c_source.h"

#include <stdexcept>

#include "ginac_c_printer.h"

namespace lookahead {

std::string CPrecisionName(CPrecision precision) {
  return precision == CPrecision::kFloat ? "float" : "double";
}

CPrecision ParseCPrecision(const std::string& name) {
  if (name == "double") return CPrecision::kDouble;
  if (name == "float") return CPrecision::kFloat;
  throw std::invalid_argument("precision: \"" + name + "\"; must be one of double, float");
}

std::string EmitPlantC(const ExpressionPlant& plant, const std::string& prefix,
                       CPrecision precision) {
  const ExpressionPlantSpec& spec = plant.spec();
  const std::string real = CPrecisionName(precision);
  std::vector<std::pair<std::string, std::string>> variables;
  std::vector<int> states, inputs;
  for (std::size_t i = 0; i < spec.states.size(); ++i) {
    states.push_back(static_cast<int>(variables.size()));
    variables.emplace_back(spec.states[i], "x[" + std::to_string(i) + "]");
  }
  for (std::size_t i = 0; i < spec.inputs.size(); ++i) {
    inputs.push_back(static_cast<int>(variables.size()));
    variables.emplace_back(spec.inputs[i], "u[" + std::to_string(i) + "]");
  }
  const codegen_internal::GinacCPrinter printer(variables, spec.parameters, precision);
  const std::string parameters = printer.ParameterDeclarations();
  const std::string r = "const " + real + "* ";
  std::string out;
  out += "/* x' = f(x, u) */\nstatic void " + prefix + "_f(" + r + "x, " + r + "u, " + real +
         "* xdot) {\n  (void)x; (void)u;\n" + parameters + printer.Assignments(spec.f, "xdot") +
         "}\n\n";
  out += "/* f, df/dx (n x n), df/du (n x k), row-major */\nstatic void " + prefix + "_f_jac(" +
         r + "x, " + r + "u, " + real + "* xdot, " + real + "* dfdx, " + real +
         "* dfdu) {\n  (void)x; (void)u;\n" + parameters + printer.Assignments(spec.f, "xdot") +
         printer.JacobianAssignments(spec.f, states, "dfdx") +
         printer.JacobianAssignments(spec.f, inputs, "dfdu") + "}\n\n";
  out += "/* y = h(x) */\nstatic void " + prefix + "_h(" + r + "x, " + real +
         "* y) {\n  (void)x;\n" + parameters + printer.Assignments(spec.h, "y") + "}\n\n";
  out += "/* dh/dx (p x n), row-major */\nstatic void " + prefix + "_h_jac(" + r + "x, " + real +
         "* dhdx) {\n  (void)x;\n" + parameters +
         printer.JacobianAssignments(spec.h, states, "dhdx") + "}\n\n";
  return out;
}

}  // namespace lookahead
