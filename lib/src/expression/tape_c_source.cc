#include "tape_c_source.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "plant_programs.h"

namespace lookahead::expression_internal {
namespace {

bool IsBinary(TapeCode code) {
  return code == TapeCode::kAdd || code == TapeCode::kSubtract || code == TapeCode::kMultiply ||
         code == TapeCode::kDivide || code == TapeCode::kPower;
}

const char* FunctionName(TapeCode code) {
  switch (code) {
    case TapeCode::kPowerInteger:
    case TapeCode::kPower: return "pow";
    case TapeCode::kSqrt: return "sqrt";
    case TapeCode::kExp: return "exp";
    case TapeCode::kLog: return "log";
    case TapeCode::kTan: return "tan";
    case TapeCode::kAsin: return "asin";
    case TapeCode::kAcos: return "acos";
    case TapeCode::kAtan: return "atan";
    case TapeCode::kSinh: return "sinh";
    case TapeCode::kCosh: return "cosh";
    case TapeCode::kTanh: return "tanh";
    case TapeCode::kAsinh: return "asinh";
    case TapeCode::kAcosh: return "acosh";
    case TapeCode::kAtanh: return "atanh";
    case TapeCode::kAbs: return "fabs";
    default: return "";
  }
}

// A literal of the scalar type that round-trips (17 significant digits for a double, 9 and the
// suffix f for a float), in parentheses when negative.
std::string CLiteralOf(double value, bool single) {
  if (std::isnan(value)) return "NAN";
  if (std::isinf(value)) return value > 0 ? "INFINITY" : "(-INFINITY)";
  char text[64];
  if (single) {
    std::snprintf(text, sizeof text, "%.9g", static_cast<double>(static_cast<float>(value)));
  } else {
    std::snprintf(text, sizeof text, "%.17g", value);
  }
  std::string literal = text;
  if (literal.find_first_of(".e") == std::string::npos) literal += ".0";
  if (single) literal += "f";
  return literal[0] == '-' ? "(" + literal + ")" : literal;
}

// Prints one function of a program: locals r<N> for the registers it computes, the
// variables as x[i] and u[j], the constants as literals that round-trip (17 significant
// digits for a double, 9 and the suffix f for a float).
class FunctionPrinter {
 public:
  // variables: the C text of each variable register (x[0], ..., u[0], ...).
  FunctionPrinter(const Tape& tape, bool single_precision, std::vector<std::string> variables)
      : tape_(tape), single_precision_(single_precision), variables_(std::move(variables)) {
    for (const TapeConstant& constant : tape.constants) constants_[constant.index] = constant.value;
  }

  std::string Scalar() const { return single_precision_ ? "float" : "double"; }

  // The statements computing program's results (index i into the tape's outputs) wanted,
  // each assigned to targets[i] (empty: not written); dead operations left out.
  std::string Body(int program, const std::vector<std::string>& targets) const {
    const std::vector<TapeOperation>& operations = tape_.programs[program];
    const std::vector<int>& outputs = tape_.outputs[program];
    std::vector<bool> live(static_cast<std::size_t>(tape_.registers), false);
    for (std::size_t i = 0; i < outputs.size(); ++i) {
      if (!targets[i].empty()) live[outputs[i]] = true;
    }
    std::vector<bool> emitted(operations.size(), false);
    for (std::size_t o = operations.size(); o-- > 0;) {
      const TapeOperation& op = operations[o];
      const bool two = op.code == TapeCode::kSinCos;
      if (!live[op.out] && !(two && live[op.out + 1])) continue;
      emitted[o] = true;
      live[op.a] = true;
      if (IsBinary(op.code)) live[op.b] = true;
    }
    std::ostringstream body;
    for (std::size_t o = 0; o < operations.size(); ++o) {
      if (!emitted[o]) continue;
      const TapeOperation& op = operations[o];
      if (op.code == TapeCode::kSinCos) {
        // Side by side: the compiler forms one sincos call, as the tape's evaluator does.
        if (live[op.out]) Define(body, op.out, Call("sin", Read(op.a)));
        if (live[op.out + 1]) Define(body, op.out + 1, Call("cos", Read(op.a)));
      } else {
        Define(body, op.out, Expression(op));
      }
    }
    for (std::size_t i = 0; i < outputs.size(); ++i) {
      if (!targets[i].empty()) body << "  " << targets[i] << " = " << Read(outputs[i]) << ";\n";
    }
    return body.str();
  }

 private:
  void Define(std::ostringstream& body, int out, const std::string& value) const {
    body << "  const " << Scalar() << " r" << out << " = " << value << ";\n";
  }

  std::string Call(const std::string& name, const std::string& argument) const {
    return name + (single_precision_ ? "f(" : "(") + argument + ")";
  }

  std::string Expression(const TapeOperation& op) const {
    const std::string a = Read(op.a);
    switch (op.code) {
      case TapeCode::kAdd: return a + " + " + Read(op.b);
      case TapeCode::kSubtract: return a + " - " + Read(op.b);
      case TapeCode::kMultiply: return a + " * " + Read(op.b);
      case TapeCode::kDivide: return a + " / " + Read(op.b);
      case TapeCode::kNegate: return "-" + a;
      case TapeCode::kSquare: return a + " * " + a;
      case TapeCode::kPowerInteger:
        return Call("pow", a + ", " + Literal(static_cast<double>(op.n)));
      case TapeCode::kPower: return Call("pow", a + ", " + Read(op.b));
      case TapeCode::kSign: {
        const std::string one = Literal(1.0);
        return "(" + a + " > 0 ? " + one + " : (" + a + " < 0 ? -" + one + " : " +
               Literal(0.0) + "))";
      }
      default: return Call(FunctionName(op.code), a);
    }
  }

  std::string Read(int reg) const {
    if (reg < tape_.variables) return variables_[static_cast<std::size_t>(reg)];
    const auto constant = constants_.find(reg);
    if (constant != constants_.end()) return Literal(constant->second);
    return "r" + std::to_string(reg);
  }

  std::string Literal(double value) const { return CLiteralOf(value, single_precision_); }

  const Tape& tape_;
  bool single_precision_;
  std::vector<std::string> variables_;
  std::map<int, double> constants_;
};

std::string Upper(std::string text) {
  for (char& c : text) {
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  }
  return text;
}

// "name[index]" for matrix entry (i, j) of a rows x cols matrix in the chosen layout.
std::string Entry(const std::string& name, int i, int j, int rows, int cols, bool row_major) {
  const int index = row_major ? i * cols + j : i + j * rows;
  return name + "[" + std::to_string(index) + "]";
}

// Targets for results first, first + 1, ... of a program: a column-major rows x cols matrix.
void MatrixTargets(std::vector<std::string>& targets, int first, const std::string& name,
                   int rows, int cols, bool row_major) {
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) {
      targets[first + i + j * rows] = Entry(name, i, j, rows, cols, row_major);
    }
  }
}

}  // namespace

std::string EmitTapeBody(const Tape& tape, int program, const std::vector<std::string>& variables,
                         const std::vector<std::string>& targets, bool single_precision) {
  return FunctionPrinter(tape, single_precision, variables).Body(program, targets);
}

std::map<int, double> ConstantJacobianEntries(const Tape& tape, int n, int k) {
  std::map<int, double> values;
  for (const TapeConstant& constant : tape.constants) values[constant.index] = constant.value;
  std::map<int, double> entries;
  const std::vector<int>& outputs = tape.outputs[kDynamicsAndJacobians];
  for (int i = n; i < n + n * n + n * k; ++i) {
    const auto found = values.find(outputs[static_cast<std::size_t>(i)]);
    if (found != values.end()) entries[i - n] = found->second;
  }
  return entries;
}

std::string EmitVaryingJacobiansC(const Tape& tape, int n, int k, const std::string& name,
                                  bool single_precision) {
  const std::string s = single_precision ? "float" : "double";
  std::vector<std::string> variables;
  for (int i = 0; i < n; ++i) variables.push_back("x[" + std::to_string(i) + "]");
  for (int j = 0; j < k; ++j) variables.push_back("u[" + std::to_string(j) + "]");
  std::vector<std::string> targets(static_cast<std::size_t>(n + n * n + n * k));
  for (int i = 0; i < n; ++i) targets[i] = "xdot[" + std::to_string(i) + "]";
  MatrixTargets(targets, n, "dfdx", n, n, true);
  MatrixTargets(targets, n + n * n, "dfdu", n, k, true);
  for (const auto& [entry, value] : ConstantJacobianEntries(tape, n, k)) targets[n + entry].clear();
  return "static void " + name + "(" + s + " t, const " + s + " *x, const " + s + " *u, " + s +
         " *xdot, " + s + " *dfdx, " + s + " *dfdu) {\n  (void)t;\n  (void)x;\n  (void)u;\n" +
         "  (void)dfdx;\n  (void)dfdu;\n" +
         FunctionPrinter(tape, single_precision, variables).Body(kDynamicsAndJacobians, targets) +
         "}\n";
}

std::string EmitSparseSlopeC(const Tape& tape, int n, int k, int m, const std::string& name,
                             bool single_precision) {
  const std::map<int, double> constants = ConstantJacobianEntries(tape, n, k);
  const std::string s = single_precision ? "float" : "double";
  // The entry (r, c) of df/dx (column-major index r + c n) and of df/du (n n + r + c n).
  const auto term = [&](int entry, const std::string& matrix, const std::string& row_major,
                        const std::string& factor) -> std::string {
    const auto constant = constants.find(entry);
    if (constant == constants.end()) return matrix + "[" + row_major + "]" + factor;
    if (constant->second == 0.0) return "";
    if (constant->second == 1.0 && !factor.empty()) return factor.substr(3);
    return CLiteralOf(constant->second, single_precision) + factor;
  };
  std::ostringstream c;
  c << "/* K = df/dx W + [0 | df/du] (the variational equation's slope), unrolled over the\n"
       " * entries of df/dx and df/du that are not constant zeros, constants inlined. */\n"
    << "static void " << name << "(" << s << "* K, const " << s << "* dfdx, const " << s
    << "* W, const " << s << "* dfdu) {\n  (void)dfdx;\n  (void)dfdu;\n";
  for (int r = 0; r < n; ++r) {
    for (int j = 0; j < m; ++j) {
      std::string sum;
      for (int l = 0; l < n; ++l) {
        const std::string t = term(r + l * n, "dfdx", std::to_string(r * n + l),
                                   " * W[" + std::to_string(l * m + j) + "]");
        if (!t.empty()) sum += (sum.empty() ? "" : " + ") + t;
      }
      if (j >= m - k) {
        const int b = j - (m - k);
        const std::string t = term(n * n + r + b * n, "dfdu", std::to_string(r * k + b), "");
        if (!t.empty()) sum += (sum.empty() ? "" : " + ") + t;
      }
      c << "  K[" << r * m + j << "] = " << (sum.empty() ? CLiteralOf(0.0, single_precision) : sum)
        << ";\n";
    }
  }
  c << "}\n";
  return c.str();
}

TapeCSource EmitTapeC(const Tape& tape, const TapeCOptions& options) {
  std::vector<std::string> variables;
  for (int i = 0; i < options.n; ++i) variables.push_back("x[" + std::to_string(i) + "]");
  for (int j = 0; j < options.k; ++j) variables.push_back("u[" + std::to_string(j) + "]");
  const FunctionPrinter printer(tape, options.single_precision, variables);
  const std::string s = printer.Scalar();
  const std::string& name = options.prefix;
  const int n = options.n;
  const int k = options.k;
  const int p = options.p;
  const std::string f_signature = "void " + name + "_f(" + s + " t, const " + s + " *x, const " +
                                  s + " *u, " + s + " *xdot)";
  const std::string both_signature = "void " + name + "_f_and_jacobians(" + s + " t, const " +
                                     s + " *x, const " + s + " *u, " + s + " *xdot, " + s +
                                     " *dfdx, " + s + " *dfdu)";
  const std::string jacobians_signature = "void " + name + "_jacobians(" + s + " t, const " + s +
                                          " *x, const " + s + " *u, " + s + " *dfdx, " + s +
                                          " *dfdu)";
  const std::string h_signature = "void " + name + "_h(const " + s + " *x, " + s + " *y)";
  const std::string dhdx_signature =
      "void " + name + "_dhdx(const " + s + " *x, " + s + " *dhdx)";
  const std::string layout = options.row_major ? "row-major: dfdx[i*n + j] = d f_i / d x_j"
                                               : "column-major: dfdx[i + j*n] = d f_i / d x_j";
  TapeCSource source;
  std::ostringstream d;
  const std::string macro = Upper(name);
  d << "/* x' = f(t, x, u), y = h(x) and their Jacobians, in " << s << ". Matrices are "
    << layout << ". */\n"
    << "#define " << macro << "_STATE_DIMENSION " << n << "\n"
    << "#define " << macro << "_INPUT_DIMENSION " << k << "\n"
    << "#define " << macro << "_OUTPUT_DIMENSION " << p << "\n"
    << "/* xdot (n) = f(t, x, u). */\n" << f_signature << ";\n"
    << "/* xdot (n), dfdx (n x n) and dfdu (n x k) from one pass (shared subexpressions). */\n"
    << both_signature << ";\n"
    << "/* dfdx (n x n) and dfdu (n x k). */\n" << jacobians_signature << ";\n"
    << "/* y (p) = h(x). */\n" << h_signature << ";\n"
    << "/* dhdx (p x n). */\n" << dhdx_signature << ";\n";
  source.declarations = d.str();

  const bool row_major = options.row_major;
  std::vector<std::string> f_targets(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) f_targets[i] = "xdot[" + std::to_string(i) + "]";
  std::vector<std::string> both(static_cast<std::size_t>(n + n * n + n * k));
  std::vector<std::string> jacobians = both;
  MatrixTargets(jacobians, n, "dfdx", n, n, row_major);
  MatrixTargets(jacobians, n + n * n, "dfdu", n, k, row_major);
  both = jacobians;
  for (int i = 0; i < n; ++i) both[i] = f_targets[i];
  std::vector<std::string> h_targets(static_cast<std::size_t>(p));
  for (int i = 0; i < p; ++i) h_targets[i] = "y[" + std::to_string(i) + "]";
  std::vector<std::string> dhdx_targets(static_cast<std::size_t>(p * n));
  MatrixTargets(dhdx_targets, 0, "dhdx", p, n, row_major);

  std::ostringstream c;
  const std::string unused_fxu = "  (void)t;\n  (void)x;\n  (void)u;\n";
  c << "#include <math.h>\n\n"
    << f_signature << " {\n" << unused_fxu << printer.Body(kDynamics, f_targets) << "}\n\n"
    << both_signature << " {\n" << unused_fxu << printer.Body(kDynamicsAndJacobians, both)
    << "}\n\n"
    << jacobians_signature << " {\n" << unused_fxu
    << printer.Body(kDynamicsAndJacobians, jacobians) << "}\n\n"
    << h_signature << " {\n  (void)x;\n" << printer.Body(kOutput, h_targets) << "}\n\n"
    << dhdx_signature << " {\n  (void)x;\n" << printer.Body(kOutputJacobian, dhdx_targets)
    << "}\n";
  source.definitions = c.str();
  return source;
}

}  // namespace lookahead::expression_internal
