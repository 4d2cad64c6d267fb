#pragma once
// Private to lookahead_expression: the evaluation tape of a model, a linear list of operations
// on a register file (the registers of the variables first, then constants and intermediate
// results), one list per kind of call. Built once from the symbolic expressions (with common
// subexpressions computed once and constant subexpressions folded, see symbolic_expression.cc);
// evaluating it is a loop over the list, no tree walk and no allocation.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace lookahead::expression_internal {

enum class TapeCode : std::uint8_t {
  kAdd, kSubtract, kMultiply, kDivide, kNegate, kSquare, kPowerInteger, kPower, kSqrt,
  kExp, kLog, kSinCos, kTan, kAsin, kAcos, kAtan, kSinh, kCosh, kTanh, kAsinh, kAcosh, kAtanh,
  kAbs, kSign,
};

/// r[out] = code(r[a], r[b]) (kPowerInteger: r[a]^n; kSinCos: r[out] = sin, r[out + 1] = cos).
struct TapeOperation {
  TapeCode code;
  int out;
  int a;
  int b;
  int n;
};

#if defined(__GNUC__)
#define LOOKAHEAD_TAPE_INLINE __attribute__((always_inline)) inline
#else
#define LOOKAHEAD_TAPE_INLINE inline
#endif

/// Executes one operation on the register file r, in the scalar type T: double (the plants'
/// evaluators) or ExtendedReal (the extended-precision model, extended_precision_tape.cc, the
/// one file that instantiates it for that type). The functions are found by argument-dependent
/// lookup (`using std::sin; sin(x)`), so Boost.Multiprecision's are taken for its numbers.
template <class T>
LOOKAHEAD_TAPE_INLINE void Execute(const TapeOperation& op, T* r) {
  using std::abs, std::acos, std::acosh, std::asin, std::asinh, std::atan, std::atanh,
      std::cos, std::cosh, std::exp, std::log, std::pow, std::sin, std::sinh, std::sqrt,
      std::tan, std::tanh;
  const T x = r[op.a];
  switch (op.code) {
    case TapeCode::kAdd: r[op.out] = x + r[op.b]; break;
    case TapeCode::kSubtract: r[op.out] = x - r[op.b]; break;
    case TapeCode::kMultiply: r[op.out] = x * r[op.b]; break;
    case TapeCode::kDivide: r[op.out] = x / r[op.b]; break;
    case TapeCode::kNegate: r[op.out] = -x; break;
    case TapeCode::kSquare: r[op.out] = x * x; break;
    case TapeCode::kPowerInteger: r[op.out] = pow(x, static_cast<T>(op.n)); break;
    case TapeCode::kPower: r[op.out] = pow(x, r[op.b]); break;
    case TapeCode::kSqrt: r[op.out] = sqrt(x); break;
    case TapeCode::kExp: r[op.out] = exp(x); break;
    case TapeCode::kLog: r[op.out] = log(x); break;
    case TapeCode::kSinCos: {
      // Side by side, so the compiler forms one sincos call (as for InvertedPendulumPlant).
      const T sine = sin(x);
      const T cosine = cos(x);
      r[op.out] = sine;
      r[op.out + 1] = cosine;
      break;
    }
    case TapeCode::kTan: r[op.out] = tan(x); break;
    case TapeCode::kAsin: r[op.out] = asin(x); break;
    case TapeCode::kAcos: r[op.out] = acos(x); break;
    case TapeCode::kAtan: r[op.out] = atan(x); break;
    case TapeCode::kSinh: r[op.out] = sinh(x); break;
    case TapeCode::kCosh: r[op.out] = cosh(x); break;
    case TapeCode::kTanh: r[op.out] = tanh(x); break;
    case TapeCode::kAsinh: r[op.out] = asinh(x); break;
    case TapeCode::kAcosh: r[op.out] = acosh(x); break;
    case TapeCode::kAtanh: r[op.out] = atanh(x); break;
    case TapeCode::kAbs: r[op.out] = abs(x); break;
    case TapeCode::kSign: r[op.out] = x > 0 ? T(1) : (x < 0 ? T(-1) : T(0)); break;
    default: __builtin_unreachable();  // every code is a case: no range check in the loop
  }
}

/// A constant register: its double, and for a number of the text its exact value for the
/// extended-precision model ("P/Q" for a rational, a decimal of at least 60 digits for a
/// decimal literal or GiNaC's constants Pi, Euler, Catalan; empty when the double is the exact
/// value: a parameter, which the user gives as a double, or a small integer).
struct TapeConstant {
  int index;
  double value;
  std::string exact;
};

/// The tape of one model: registers [0, variables) are its variables, constants hold their
/// values from the start, each program computes its outputs' registers.
struct Tape {
  int variables = 0;
  int registers = 0;
  std::vector<TapeConstant> constants;
  /// The constant subexpressions folded while building, in order (each operand a constant
  /// register set before it): their doubles are in constants; the extended-precision model
  /// runs them again in its own precision.
  std::vector<TapeOperation> folded;
  std::vector<std::vector<TapeOperation>> programs;
  std::vector<std::vector<int>> outputs;  ///< per program, the register of each result
};

/// The results of one run of a program: result i is values[index[i]] (the registers and the
/// program's outputs for a tape). The results that can change between runs are
/// varying[0 .. varying_count): the others are constants, the same in every run.
struct ProgramResults {
  const double* values;
  const int* index;
  const int* varying;
  int varying_count;
  double operator[](int i) const { return values[index[i]]; }
};

/// A register file for one caller at a time (EvaluatorPool hands them out).
class TapeEvaluator {
 public:
  /// @param tape must outlive the evaluator
  explicit TapeEvaluator(const Tape& tape);

  /// The variables' registers, written before Run.
  double* variables() { return registers_.data(); }
  /// Runs program p at the variables; its results are read from the registers (valid until
  /// the next Run).
  LOOKAHEAD_TAPE_INLINE ProgramResults Run(int p) {
    double* r = registers_.data();
    const Range& range = programs_[static_cast<std::size_t>(p)];
    for (const TapeOperation* op = range.begin; op != range.end; ++op) Execute(*op, r);
    return {r, range.outputs, range.varying, range.varying_count};
  }

 private:
  struct Range {
    const TapeOperation* begin;
    const TapeOperation* end;
    const int* outputs;
    const int* varying;
    int varying_count;
  };
  std::vector<double> registers_;
  std::vector<std::vector<int>> varying_;  // per program, its results that are not constants
  std::vector<Range> programs_;
};

}  // namespace lookahead::expression_internal
