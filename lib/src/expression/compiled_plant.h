#pragma once
// Private to lookahead_expression: the evaluator "compiled" of expression plants. The plant's
// tape printed as C (tape_c_source.h), compiled by the system's C compiler into a shared
// object cached under $XDG_CACHE_HOME/lookahead (or ~/.cache/lookahead) by the hash of its
// source, compiler and flags, and loaded with dlopen.

#include <memory>
#include <string>

#include "tape.h"

namespace lookahead::expression_internal {

/// The functions of a loaded plant (tape_c_source.h: column-major Jacobians).
struct CompiledPlantFunctions {
  void (*f)(double t, const double* x, const double* u, double* xdot) = nullptr;
  void (*f_and_jacobians)(double t, const double* x, const double* u, double* xdot,
                          double* dfdx, double* dfdu) = nullptr;
  void (*jacobians)(double t, const double* x, const double* u, double* dfdx,
                    double* dfdu) = nullptr;
  void (*h)(const double* x, double* y) = nullptr;
  void (*dhdx)(const double* x, double* dhdx) = nullptr;
  /// The whole fixed-step run with dx/du (fixed_step_c_template.h: FixedStepKernelC).
  void (*run_u)(int rk4, long steps, double t0, double t1, double step, const double* u,
                double* x, double* dx_du, long ld_du) = nullptr;
  /// The whole fixed-step run with dx/dx0 and dx/du.
  void (*run_xu)(int rk4, long steps, double t0, double t1, double step, const double* u,
                 double* x, double* dx_dx0, long ld_x0, double* dx_du, long ld_du) = nullptr;
};

/// Compiles C99 source into a shared object (stem-HASH.so in the cache, HASH that of the
/// source, compiler and flags) unless the cache holds it, and returns its path; the compiler,
/// flags, cache and errors are those of CompiledPlantLibrary::Load.
std::string CompileToCache(const std::string& source, const std::string& stem);

/// A loaded shared object; closed when the last owner is gone.
class CompiledPlantLibrary {
 public:
  /// Emits, compiles (unless the cache holds it) and loads the tape of a plant with n states,
  /// k inputs and p outputs. The compiler is $LOOKAHEAD_CC when set and not empty, else the one
  /// CMake found at configure time; the object is written under a temporary name and renamed
  /// into place, so threads and processes loading the same plant at once are safe.
  /// @throws ExpressionError (field "evaluator") naming the cause: no compiler, a compiler that
  ///   cannot be run or fails (with its output), a cache directory that cannot be made or
  ///   written, an object that dlopen refuses.
  static std::shared_ptr<const CompiledPlantLibrary> Load(const Tape& tape, int n, int k, int p);
  ~CompiledPlantLibrary();
  CompiledPlantLibrary(const CompiledPlantLibrary&) = delete;
  CompiledPlantLibrary& operator=(const CompiledPlantLibrary&) = delete;

  /// The functions.
  const CompiledPlantFunctions& functions() const { return functions_; }
  /// The shared object's path in the cache.
  const std::string& path() const { return path_; }

 private:
  CompiledPlantLibrary() = default;
  void* handle_ = nullptr;
  std::string path_;
  CompiledPlantFunctions functions_;
};

}  // namespace lookahead::expression_internal
