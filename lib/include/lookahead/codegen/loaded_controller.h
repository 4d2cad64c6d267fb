#pragma once
/// @file
/// A generated controller (GenerateController, double precision) compiled by the system's C
/// compiler and loaded into this process with dlopen, to run or time its step beside the
/// library's (the `performance` study). Compiled and cached like the evaluator "compiled" of
/// expression plants (same compiler, flags and cache: lib/README.md "Expression plants").

#include <cstddef>
#include <memory>
#include <string>

#include "lookahead/codegen/controller_c_source.h"

namespace lookahead {

/// The loaded controller's entry points; the workspace is caller-owned memory of
/// workspace_size() bytes, aligned for double.
class LoadedController {
 public:
  /// Compiles NAME.h and NAME.c of `controller` (prefix `prefix`, double precision) with a
  /// shim exporting fixed names, unless the cache holds the object, and loads it.
  /// @param controller the generated files (GenerateController).
  /// @param prefix the prefix they were generated with (ControllerCodeOptions::prefix).
  /// @throws std::invalid_argument when NAME.h or NAME.c is missing; ExpressionError (field
  ///   "evaluator") naming the cause when the compiler is missing or fails, the cache cannot be
  ///   written or dlopen refuses the object.
  static std::shared_ptr<const LoadedController> Load(const GeneratedController& controller,
                                                      const std::string& prefix);
  ~LoadedController();
  LoadedController(const LoadedController&) = delete;
  LoadedController& operator=(const LoadedController&) = delete;

  /// sizeof(NAME_workspace) in bytes.
  std::size_t workspace_size() const { return workspace_size_; }
  /// NAME_init(workspace, u0).
  /// @param workspace workspace_size() bytes, aligned for double.
  /// @param u0 the initial input, k entries.
  void Init(void* workspace, const double* u0) const { init_(workspace, u0); }
  /// NAME_step_until(workspace, t, t_next, x, u): the controller's sample period [t, t_next]
  /// from the measured state x; writes the input to hold into u and returns the status.
  /// @param workspace a workspace set up by Init.
  /// @param t the sample time.
  /// @param t_next the next sample time.
  /// @param x the measured state, n entries.
  /// @param u the input to hold, k entries (written).
  int StepUntil(void* workspace, double t, double t_next, const double* x, double* u) const {
    return step_until_(workspace, t, t_next, x, u);
  }
  /// The shared object's path in the cache.
  const std::string& path() const { return path_; }

 private:
  LoadedController() = default;
  void* handle_ = nullptr;
  std::string path_;
  std::size_t workspace_size_ = 0;
  void (*init_)(void*, const double*) = nullptr;
  int (*step_until_)(void*, double, double, const double*, double*) = nullptr;
};

}  // namespace lookahead
