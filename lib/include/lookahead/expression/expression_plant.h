#pragma once
/// @file
/// A plant written as expressions: x' = f(x, u), y = h(x) with states, inputs and parameters by
/// name, exact Jacobians by symbolic differentiation (GiNaC) when the plant is made, and every
/// expression then evaluated from a program compiled once (the toolkit's evaluation tape, or
/// muParser's bytecode). In the library target lookahead::expression (GiNaC is
/// GPL-2.0-or-later: a program linking it is bound by the GPL).

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "lookahead/expression/expression_error.h"
#include "lookahead/expression/expression_limits.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

class ExpressionPlant;

/// Internals of the expression library, not an interface.
namespace expression_internal {
struct Tape;
/// The plant's evaluation tape (lib/src/expression/tape.h), for the C emitter.
const Tape& PlantTape(const ExpressionPlant& plant);
}  // namespace expression_internal

/// The plant x' = f(x, u), y = h(x) as text. Expressions use + - * / ^, parentheses, decimal
/// numbers and the functions sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh exp
/// log sqrt abs; the names are the states, inputs and parameters (identifiers of letters,
/// digits and '_', starting with a letter; `t`, the functions and GiNaC's constants `Pi`,
/// `Euler`, `Catalan`, `I` are reserved).
struct ExpressionPlantSpec {
  /// A short name for summaries (Plant::name()).
  std::string name = "expression";
  /// x names, 1 <= n <= kMaxExpressionDimension.
  std::vector<std::string> states;
  /// u names, 1 <= k <= kMaxExpressionDimension.
  std::vector<std::string> inputs;
  /// name = value, in order; values finite.
  std::vector<std::pair<std::string, double>> parameters;
  /// n expressions in states, inputs and parameters: f[i] is x_i'.
  std::vector<std::string> f;
  /// 1 <= p <= kMaxExpressionDimension expressions in states and parameters (not inputs):
  /// y = h(x).
  std::vector<std::string> h;
  /// How the expressions are evaluated: "tape" (default: the toolkit's evaluation tape, common
  /// subexpressions once, constants folded), "muparser" (muParser's bytecode; slower, an
  /// independent second evaluator) or "compiled" (the tape printed as C by EmitPlantC's
  /// printer, compiled when the plant is made by the system's C compiler into a shared object
  /// cached under `$XDG_CACHE_HOME/lookahead`, or `~/.cache/lookahead`, by the hash of its
  /// source, compiler and flags, and loaded with dlopen; the compiler is `$LOOKAHEAD_CC` when
  /// set, else the one CMake found at configure time). The tape and muParser give the same
  /// numbers to rounding; "compiled" gives the tape's numbers bit for bit (the same
  /// operations in the same order, compiled with -ffp-contract=off).
  std::string evaluator = "tape";
};

/// The derivatives of an ExpressionPlant as GiNaC printed them (row-major, "0" for a zero
/// entry): for summaries and for a reader who wants to see what was differentiated.
struct ExpressionPlantDerivatives {
  std::vector<std::vector<std::string>> dfdx;  ///< n x n
  std::vector<std::vector<std::string>> dfdu;  ///< n x k
  std::vector<std::vector<std::string>> dhdx;  ///< p x n
};

/// A Plant from an ExpressionPlantSpec, with exact df/dx, df/du and dh/dx.
///
/// At construction GiNaC parses every expression (strict: unknown names are errors) and
/// differentiates it. Each kind of call (f; f with df/dx and df/du; h; dh/dx) is then compiled
/// once into a program: with the default evaluator "tape", a linear list of operations on a
/// register file (each distinct subexpression once, sin and cos of one argument by one sincos,
/// constant subexpressions folded, the parameters as constants); with "muparser", one muParser
/// bytecode. Sums are evaluated in the order of the variables their terms contain (states,
/// then inputs, constant terms last), products constant factors first, a product with
/// negative powers as one division, so `a*sin(x1) - b*x2 + u1` is evaluated as written
/// whatever order GiNaC keeps. Evaluation allocates nothing.
///
/// With "compiled", f, the Jacobians, h and dh/dx call the loaded C functions (the fixed-step
/// kernels too); no compiler, a failed compile, an unwritable cache or a refused dlopen is an
/// ExpressionError naming the evaluator and the cause, never a silent fallback to the tape.
/// Threads and processes making the same plant at once are safe: each compiles under a
/// temporary name and renames the object into place (atomic), and a cached object is loaded
/// without compiling.
///
/// Threads: an evaluator keeps its registers (and muParser its stack) inside, so each call
/// needs one to itself. The plant keeps a pool of evaluators; a call takes a free one with one
/// atomic exchange and puts it back. A thread that finds every evaluator busy makes a new one
/// (this allocates, once per level of concurrency, up to 64 evaluators; beyond that a call
/// makes a temporary one). So one plant may be evaluated from any number of threads at once,
/// as OdeSystem requires, with the results one thread gets. A fixed-step run (Euler, RK4, for
/// n <= 4, k <= 2) takes one evaluator for the whole run and compiles the kernels of
/// fixed_step_kernels.h against it.
///
/// GiNaC is not thread-safe: plants and references are made one at a time (a process-wide
/// lock inside); evaluating them needs no lock.
///
/// Extended precision: extended_precision_model() runs the same tape in cpp_bin_float_50 (for
/// the reference-mp integrator), whatever `evaluator` the double calls use (muParser computes
/// in double only; the tape is built for either). Constants of the text are exact to its 50
/// digits: GiNaC reads decimals and evaluates Pi, Euler and Catalan to 60 digits, rationals
/// stay rationals, and the constant subexpressions the double tape folds are computed again in
/// extended precision. Parameters are doubles (what the spec gives): a parameter 0.1 is the
/// double nearest to 0.1, while 0.1 written in f is 1/10. Its threads and allocations are the
/// double evaluation's (a pool of register files).
class ExpressionPlant final : public Plant {
 public:
  /// @throws ExpressionError naming field, index and symbol: an unknown evaluator; for
  ///   "compiled", no C compiler, a compiler that cannot be run or fails, a cache directory
  ///   that cannot be made or written, a shared object dlopen refuses; a name that
  ///   is not an identifier,
  ///   used twice or reserved (`t`, a function, a GiNaC constant); a non-finite parameter;
  ///   no states or no inputs; more than kMaxExpressionDimension states, inputs or entries
  ///   of h; f without n entries; h empty; an expression nested deeper than
  ///   kMaxExpressionNesting; a syntax error; an undefined symbol; an input in h; a division
  ///   by an expression that is identically zero; a number beyond the range of normal doubles
  ///   (its double would be infinite, zero or subnormal: "1e400", "1e-320").
  explicit ExpressionPlant(const ExpressionPlantSpec& spec);
  ~ExpressionPlant() override;
  ExpressionPlant(const ExpressionPlant&) = delete;
  ExpressionPlant& operator=(const ExpressionPlant&) = delete;

  std::string name() const override;
  int state_dimension() const override;
  int input_dimension() const override;
  int output_dimension() const override;

  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override;
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                         MatrixRef dfdx, MatrixRef dfdu) const override;
  void DynamicsAndJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                            VectorRef xdot, MatrixRef dfdx, MatrixRef dfdu) const override;
  bool RunFixedStepKernel(const FixedStepRun& run) const override;

  void Output(const VectorConstRef& x, VectorRef y) const override;
  bool has_analytic_output_jacobian() const override { return true; }
  void OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const override;

  /// True unless the plant is too large for its second derivatives
  /// (kMaxExpressionSecondDerivatives): then they were not computed.
  bool has_second_derivatives() const override;
  /// The exact Hessians of f in (x, u) (Plant's layout), differentiated twice by GiNaC when
  /// the plant was made and evaluated from their own program; no allocation.
  /// @throws std::invalid_argument naming the plant when has_second_derivatives() is false.
  void DynamicsSecondDerivatives(double t, const VectorConstRef& x, const VectorConstRef& u,
                                 MatrixRef d2f) const override;
  /// The exact Hessians of h in x (Plant's layout), as DynamicsSecondDerivatives.
  /// @throws std::invalid_argument naming the plant when has_second_derivatives() is false.
  void OutputSecondDerivatives(const VectorConstRef& x, MatrixRef d2h) const override;

  /// f, df/dx, df/du, h and dh/dx in cpp_bin_float_50 (see above); holds what it needs, so it
  /// stays valid after the plant is gone.
  std::shared_ptr<const ExtendedPrecisionModel> extended_precision_model() const override;

  /// The spec the plant was made from.
  const ExpressionPlantSpec& spec() const;
  /// The symbolic derivatives, as printed by GiNaC.
  const ExpressionPlantDerivatives& derivatives() const;

 private:
  friend const expression_internal::Tape& expression_internal::PlantTape(
      const ExpressionPlant& plant);
  struct Model;      // expressions, classification and the evaluator pool (in the .cc)
  std::unique_ptr<Model> model_;
};

/// A Plant with exact df/dx, df/du, dh/dx from spec (an ExpressionPlant; see there for
/// evaluation and threads).
/// @throws ExpressionError as ExpressionPlant's constructor.
std::unique_ptr<Plant> MakeExpressionPlant(const ExpressionPlantSpec& spec);

}  // namespace lookahead
