// Expression plants and references (lookahead::expression) from Python: f, h and r(t) as text,
// exact Jacobians by symbolic differentiation, evaluated from compiled programs.
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "lookahead/expression/expression_error.h"
#include "lookahead/expression/expression_plant.h"
#include "lookahead/expression/expression_reference.h"

namespace lookahead::python {

namespace {

constexpr const char* kExpressionErrorDoc =
    "A bad expression plant or reference (lookahead::ExpressionError), a ValueError: the\n"
    "message names field, index and symbol, also as the attributes field ('f', 'h', 'states',\n"
    "'inputs', 'parameters', 'r' or 'evaluator'), index (0-based, -1 if none) and symbol (the\n"
    "undefined or offending name, '' if none).";

PyObject* expression_error_type = nullptr;  // never destroyed (outlives the interpreter)

void TranslateExpressionError(std::exception_ptr pending) {
  try {
    if (pending) std::rethrow_exception(pending);
  } catch (const ExpressionError& error) {
    py::object instance = py::reinterpret_borrow<py::object>(expression_error_type)(error.what());
    instance.attr("field") = error.field();
    instance.attr("index") = error.index();
    instance.attr("symbol") = error.symbol();
    PyErr_SetObject(expression_error_type, instance.ptr());
  }
}

// name = value pairs in order, from a dict (insertion order) or a sequence of pairs.
std::vector<std::pair<std::string, double>> Parameters(py::handle parameters) {
  if (py::isinstance<py::dict>(parameters)) {
    std::vector<std::pair<std::string, double>> result;
    for (const auto& [name, value] : py::reinterpret_borrow<py::dict>(parameters)) {
      result.emplace_back(name.cast<std::string>(), value.cast<double>());
    }
    return result;
  }
  return parameters.cast<std::vector<std::pair<std::string, double>>>();
}

// One expression or a list of them.
std::vector<std::string> Expressions(py::handle expressions) {
  if (py::isinstance<py::str>(expressions)) return {expressions.cast<std::string>()};
  return expressions.cast<std::vector<std::string>>();
}

constexpr const char* kExpressionPlantDoc = R"doc(
A plant written as expressions: x' = f(x, u), y = h(x) with states, inputs and parameters by
name, exact Jacobians by symbolic differentiation (GiNaC) when the plant is made, and every
expression then evaluated from a program compiled once (the toolkit's evaluation tape, or
muParser's bytecode). As fast as a few times a compiled C++ plant, far faster than a Python
subclass of Plant (lib/python/README.md).

    lookahead.ExpressionPlant(states=["x1", "x2"], inputs=["u1"],
                              parameters={"a": 1.0, "b": 0.2},
                              f=["x2", "a*sin(x1) - b*x2 + u1"], h=["x1"])

Expressions use + - * / ^, parentheses, decimal numbers and sin cos tan asin acos atan sinh
cosh tanh asinh acosh atanh exp log sqrt abs. A bad spec raises ExpressionError (a ValueError)
naming field, index and symbol: an undefined symbol, a name used twice or reserved (t, a
function), an input in h, f without n entries, a syntax error, a division by an expression that
is identically zero, a non-finite parameter, a number beyond the normal doubles (1e400, 1e-320
in the text; a subnormal parameter is used as given), and the input limits: an expression
nested more than 100 deep (parentheses, calls and unary signs), more than 1000 states, inputs
or entries of h. Thread-safe (a pool of evaluators).
)doc";

void BindExpressionPlant(py::module_& module) {
  py::class_<ExpressionPlant, Plant, std::shared_ptr<ExpressionPlant>>(module, "ExpressionPlant",
                                                                       kExpressionPlantDoc)
      .def(py::init([](std::vector<std::string> states, std::vector<std::string> inputs,
                       py::object f, py::object h, py::object parameters, std::string name,
                       std::string evaluator) {
             ExpressionPlantSpec spec;
             spec.name = std::move(name);
             spec.states = std::move(states);
             spec.inputs = std::move(inputs);
             spec.parameters = Parameters(parameters);
             spec.f = Expressions(f);
             spec.h = Expressions(h);
             spec.evaluator = std::move(evaluator);
             return std::make_shared<ExpressionPlant>(spec);
           }),
           py::arg("states"), py::arg("inputs"), py::arg("f"), py::arg("h"),
           py::arg("parameters") = py::dict(), py::arg("name") = "expression",
           py::arg("evaluator") = "tape",
           "states, inputs: the names; f: n expressions; h: p expressions in states and "
           "parameters; parameters: a dict (or pairs) name -> value; evaluator: 'tape', "
           "'muparser' or 'compiled' (C compiled by the system's C compiler, $LOOKAHEAD_CC, "
           "cached under $XDG_CACHE_HOME/lookahead; ExpressionError if it cannot be).")
      .def_property_readonly(
          "derivatives",
          [](const ExpressionPlant& self) {
            const ExpressionPlantDerivatives& d = self.derivatives();
            py::dict result;
            result["dfdx"] = d.dfdx;
            result["dfdu"] = d.dfdu;
            result["dhdx"] = d.dhdx;
            return result;
          },
          "The symbolic Jacobians as GiNaC printed them: {'dfdx', 'dfdu', 'dhdx'}, row-major "
          "lists of strings.");
}

void BindExpressionReference(py::module_& module) {
  py::class_<ExpressionReference, Reference, std::shared_ptr<ExpressionReference>>(
      module, "ExpressionReference",
      "A reference r(t) written as k expressions in t and parameters, with its exact derivative\n"
      "r'(t) by symbolic differentiation; ExpressionError (a ValueError) on a bad expression.")
      .def(py::init([](py::object r, py::object parameters, std::string evaluator) {
             ExpressionReferenceSpec spec;
             spec.r = Expressions(r);
             spec.parameters = Parameters(parameters);
             spec.evaluator = std::move(evaluator);
             return std::make_shared<ExpressionReference>(spec);
           }),
           py::arg("r"), py::arg("parameters") = py::dict(), py::arg("evaluator") = "tape",
           "r: one expression or a list of k; parameters: a dict (or pairs) name -> value.")
      .def_property_readonly("derivative_expressions", &ExpressionReference::derivative_expressions,
                             "r'(t) as printed by GiNaC, one entry per component.");
}

}  // namespace

void BindExpressions(py::module_& module) {
  expression_error_type = PyErr_NewExceptionWithDoc("lookahead.ExpressionError",
                                                    kExpressionErrorDoc, PyExc_ValueError, nullptr);
  if (!expression_error_type) throw py::error_already_set();
  module.add_object("ExpressionError", py::handle(expression_error_type));
  py::register_exception_translator(&TranslateExpressionError);
  BindExpressionPlant(module);
  BindExpressionReference(module);
}

}  // namespace lookahead::python
