#pragma once
/// @file
/// Generated C controllers: from a tracking case (ClosedLoopCase with an ExpressionPlant or a
/// built-in plant with an expression form), the
/// sampled-data Newton-flow controller as C99 source (NAME.h, NAME.c), a demo of the case's
/// closed loop (NAME_demo.c) and a CMakeLists.txt that builds both with a C compiler and libm.
/// The generated code allocates nothing, has no global mutable state, no recursion and no I/O
/// (the demo prints), and includes only <math.h> and <string.h>; all its memory is a
/// caller-owned NAME_workspace of compile-time size. lib/README.md "Deploy a controller" lists
/// the generated API.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "lookahead/codegen/plant_c_source.h"
#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead {

/// A setting of the case the generator does not implement, named by its case-file key
/// ("lookahead.name", "controller.newton", ...).
class CodegenUnsupported : public std::invalid_argument {
 public:
  /// The refusal of `key` (what() is "key: message").
  CodegenUnsupported(std::string key, const std::string& message);
  /// The case-file key refused.
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

/// "double" or "float".
std::string CScalarTypeName(CScalarType scalar);

/// CScalarType from "double" or "float".
/// @throws std::invalid_argument naming the value.
CScalarType ParseCScalarType(const std::string& name);

/// How the controller is generated.
struct ControllerCodeOptions {
  /// The C prefix of every name and file (a C identifier, at most 58 characters: the plant's
  /// functions are NAME_plant_f, ...).
  std::string prefix = "controller";
  /// double or float arithmetic throughout.
  CScalarType precision = CScalarType::kDouble;
};

/// One generated file: its name in the output directory and its text.
struct GeneratedFile {
  std::string name;  ///< e.g. "controller.h"
  std::string text;  ///< the file's contents
};

/// The generated controller of a case.
struct GeneratedController {
  /// NAME.h, NAME.c, NAME_demo.c, CMakeLists.txt.
  std::vector<GeneratedFile> files;
  /// The controller's sample period h: [simulation] sample_period, else the loop step.
  double sample_period = 0.0;
  /// "simulation.sample_period" or "loop.step_size".
  std::string sample_period_source;
};

/// Checks that the case can be generated: an ExpressionPlant, or a built-in plant with an
/// expression form (BuiltinExpressionForm: lti, position, single-integrator,
/// inverted-pendulum, quadrotor, unicycle-point-ahead without speed limit; plant and model the
/// same), a
/// lookahead `euler` or `rk4` with derivative method `integrator`, a loop `euler` or `rk4` with
/// a step size (or a sample period), Newton step `lu`, `damped` (any k) or `pinv` for
/// k = 1, input limits a box only, no measurement noise or input delay, references constant,
/// ramp, sinusoid, sum or expression.
/// @throws CodegenUnsupported naming the key.
void CheckControllerGeneratable(const ClosedLoopCase& spec);

/// The checks of CheckControllerGeneratable, then the files.
/// @throws CodegenUnsupported naming the key; std::invalid_argument for a bad prefix.
GeneratedController GenerateController(const ClosedLoopCase& spec,
                                       const ControllerCodeOptions& options);

/// Writes each file into `directory` (created if missing), atomically; returns their paths in
/// the order of `controller.files`.
std::vector<std::filesystem::path> WriteGeneratedController(
    const GeneratedController& controller, const std::filesystem::path& directory);

}  // namespace lookahead
