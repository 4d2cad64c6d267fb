// Case files (lookahead::cases) from Python: load_case(path) and run_case(path).
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <array>
#include <complex>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "interruption.h"
#include "lookahead/analysis/floquet_multipliers.h"
#include "lookahead/analysis/tracking_lyapunov.h"
#include "lookahead/cases/case_file.h"
#include "lookahead/simulation/closed_loop_case.h"
#ifdef LOOKAHEAD_PYTHON_CODEGEN
#include "lookahead/codegen/controller_c_source.h"
#endif

namespace lookahead::python {

namespace {

constexpr const char* kCaseFileErrorDoc =
    "A bad case file (lookahead::CaseFileError), a ValueError whose message is\n"
    "'FILE:LINE:COLUMN: key: message'. Attributes: source, line, column (1-based, 0 when\n"
    "unknown), key (dotted, e.g. 'plant.f[1]'), message (without the location).";

PyObject* case_file_error_type = nullptr;  // never destroyed (outlives the interpreter)

void TranslateCaseFileError(std::exception_ptr pending) {
  try {
    if (pending) std::rethrow_exception(pending);
  } catch (const CaseFileError& error) {
    py::object instance = py::reinterpret_borrow<py::object>(case_file_error_type)(error.what());
    instance.attr("source") = error.source();
    instance.attr("line") = error.position().line;
    instance.attr("column") = error.position().column;
    instance.attr("key") = error.key();
    instance.attr("message") = error.message();
    PyErr_SetObject(case_file_error_type, instance.ptr());
  }
}

// A loaded case file with the Python objects of its plant and reference.
struct PythonCase {
  CaseFile file;
  py::object plant_object;
  py::object reference_object;
};

std::unique_ptr<PythonCase> WrapCase(CaseFile file) {
  auto result = std::make_unique<PythonCase>();
  if (file.closed_loop.plant) {
    result->plant_object = py::cast(std::const_pointer_cast<Plant>(file.closed_loop.plant));
  }
  if (file.closed_loop.reference) {
    result->reference_object =
        py::cast(std::const_pointer_cast<Reference>(file.closed_loop.reference));
  }
  result->file = std::move(file);
  return result;
}

std::unique_ptr<PythonCase> LoadCase(py::handle path) {
  const std::string name = py::module_::import("os").attr("fspath")(path).cast<std::string>();
  return WrapCase(LoadCaseFile(name));
}

// The settings run_case may replace, as the programs' flags do (CaseOverrides).
struct OverrideArguments {
  std::optional<double> T, alpha, dt, rtol, atol;
  std::optional<std::string> preview, sensitivity, loop_integrator, lookahead_integrator;
  std::optional<int> lookahead_steps;
};

CaseOverrides Overrides(const OverrideArguments& arguments) {
  CaseOverrides overrides;
  overrides.T = arguments.T;
  overrides.alpha = arguments.alpha;
  overrides.dt = arguments.dt;
  overrides.rtol = arguments.rtol;
  overrides.atol = arguments.atol;
  overrides.preview = arguments.preview;
  overrides.sensitivity = arguments.sensitivity;
  overrides.loop_integrator = arguments.loop_integrator;
  overrides.lookahead_integrator = arguments.lookahead_integrator;
  overrides.lookahead_steps = arguments.lookahead_steps;
  return overrides;
}

py::object RunCase(py::handle case_or_path, const OverrideArguments& arguments) {
  std::unique_ptr<PythonCase> loaded;
  if (py::isinstance<PythonCase>(case_or_path)) {
    loaded = WrapCase(case_or_path.cast<const PythonCase&>().file);
  } else {
    loaded = LoadCase(case_or_path);
  }
  const CaseOverrides overrides = Overrides(arguments);
  if (loaded->file.is_nmpc()) {
    for (const auto& [name, given] :
         {std::pair<const char*, bool>{"T", overrides.T.has_value()},
          {"alpha", overrides.alpha.has_value()},
          {"preview", overrides.preview.has_value()},
          {"sensitivity", overrides.sensitivity.has_value()}}) {
      if (given) {
        throw py::value_error(loaded->file.source + ": " + name +
                              ": controller.kind = \"nmpc\" has no Newton-flow controller "
                              "(set the NMPC in [nmpc])");
      }
    }
  }
  if (!overrides.empty()) loaded = WrapCase(ApplyCaseOverrides(std::move(loaded->file), overrides));
  // rtol and atol: honoured by an adaptive integrator of the case, else refused (ValueError).
  RequireToleranceOverridesRead(overrides, IntegratorsRunBy(loaded->file.closed_loop));
  if (loaded->file.is_nmpc()) {
#ifdef LOOKAHEAD_PYTHON_NMPC
    ValidateNmpcCase(loaded->file);
    return RunNmpcCaseObject(loaded->file, loaded->plant_object, loaded->reference_object);
#else
    throw py::value_error(loaded->file.source + ": controller.kind = \"nmpc\": this module was "
                          "built without lookahead::nmpc (IPOPT)");
#endif
  }
  if (loaded->file.memoryless_plant) {
    throw py::value_error(loaded->file.source +
                          ": a memoryless plant has no closed loop of plant and lookahead; "
                          "run_case runs tracking cases");
  }
  ClosedLoopCaseRun run =
      RunInterruptible([&] { return RunClosedLoopCase(loaded->file.closed_loop); });
  return WrapSimulationRun(std::move(run), loaded->plant_object, loaded->reference_object);
}

// The finite-time Lyapunov exponents of a case's loop over window (tracking_lyapunov.h).
py::dict LyapunovExponents(py::handle case_or_path, const std::array<double, 2>& window) {
  std::unique_ptr<PythonCase> loaded;
  if (py::isinstance<PythonCase>(case_or_path)) {
    loaded = WrapCase(case_or_path.cast<const PythonCase&>().file);
  } else {
    loaded = LoadCase(case_or_path);
  }
  if (loaded->file.is_nmpc() || loaded->file.memoryless_plant) {
    throw py::value_error(loaded->file.source +
                          ": lyapunov_exponents needs a Newton-flow loop of plant and lookahead");
  }
  const TrackingLyapunovExponents result = RunInterruptible(
      [&] { return ComputeTrackingLyapunovExponents(loaded->file.closed_loop, window); });
  py::dict out;
  out["exponents"] = std::vector<double>(result.exponents.data(),
                                         result.exponents.data() + result.exponents.size());
  out["window"] = py::make_tuple(result.window_start, result.window_end);
  out["steps"] = result.steps;
  out["step"] = result.step;
  out["diverged"] = result.diverged;
  out["exact_second_derivatives"] = result.exact_second_derivatives;
  return out;
}

// The Floquet multipliers of a case's loop along its periodic reference
// (floquet_multipliers.h); loop is "loop" (the case's own) or "continuous".
py::dict FloquetMultipliersOfCase(py::handle case_or_path, const std::string& loop) {
  if (loop != "loop" && loop != "continuous") {
    throw py::value_error("floquet_multipliers: loop = '" + loop +
                          "'; must be 'loop' or 'continuous'");
  }
  std::unique_ptr<PythonCase> loaded;
  if (py::isinstance<PythonCase>(case_or_path)) {
    loaded = WrapCase(case_or_path.cast<const PythonCase&>().file);
  } else {
    loaded = LoadCase(case_or_path);
  }
  if (loaded->file.is_nmpc() || loaded->file.memoryless_plant) {
    throw py::value_error(loaded->file.source +
                          ": floquet_multipliers needs a Newton-flow loop of plant and lookahead");
  }
  FloquetOptions options;
  options.loop = loop == "continuous" ? FloquetLoop::kContinuous : FloquetLoop::kCaseLoop;
  const FloquetMultipliers result = RunInterruptible(
      [&] { return ComputeFloquetMultipliers(loaded->file.closed_loop, options); });
  py::dict out;
  std::vector<std::complex<double>> multipliers(result.multipliers.data(),
                                                result.multipliers.data() +
                                                    result.multipliers.size());
  out["multipliers"] = multipliers;
  out["moduli"] = std::vector<double>(result.moduli.data(),
                                      result.moduli.data() + result.moduli.size());
  out["period"] = result.period;
  out["loop"] = result.loop;
  out["steps_per_period"] = result.steps_per_period;
  out["step"] = result.step;
  out["settled"] = result.settled;
  out["orbit_found"] = result.orbit_found;
  out["iterations"] = result.iterations;
  out["residual"] = result.residual;
  out["orbit_state"] = std::vector<double>(result.orbit_state.data(),
                                           result.orbit_state.data() + result.orbit_state.size());
  out["exact_second_derivatives"] = result.exact_second_derivatives;
  return out;
}

constexpr const char* kRunCaseDoc = R"doc(
Runs the tracking case of a case file (TOML; data/cases/README.md) as the
program `track` does: plant, reference, controller, loop and lookahead integrators and
simulation from the file, then simulate() (RunClosedLoopCase); returns a SimulationResult, or
for a case of controller.kind = "nmpc" the NMPC's NmpcRun (RunNmpcCase; T, alpha, preview and
sensitivity are refused there).
case: a path or a Case from load_case(). The keywords replace the file's settings as the
programs' flags do (T, alpha, preview, sensitivity, loop_integrator, lookahead_integrator, dt,
lookahead_steps, rtol, atol). Raises CaseFileError (a ValueError, 'FILE:LINE:COLUMN: key:
message') on a bad file, ValueError on a setting the case cannot take. The GIL is released
while it runs; Ctrl-C stops it within a fraction of a second (KeyboardInterrupt).
)doc";

void BindCase(py::module_& module) {
  using Case = PythonCase;
  py::class_<Case>(module, "Case", "A loaded case file (load_case): its tracking case's parts.")
      .def_property_readonly("label", [](const Case& c) { return c.file.closed_loop.label; })
      .def_property_readonly("source", [](const Case& c) { return c.file.source; })
      .def_property_readonly(
          "text", [](const Case& c) { return c.file.text; }, "The file's text, as read.")
      .def_property_readonly(
          "plant", [](const Case& c) { return c.plant_object; },
          "The plant (None for a memoryless case).")
      .def_property_readonly("reference", [](const Case& c) { return c.reference_object; })
      .def_property_readonly("T", [](const Case& c) { return c.file.closed_loop.T; })
      .def_property_readonly("alpha", [](const Case& c) { return c.file.closed_loop.gain; })
      .def_property_readonly(
          "preview", [](const Case& c) { return ReferencePreviewName(c.file.closed_loop.preview); })
      .def_property_readonly("loop", [](const Case& c) { return c.file.closed_loop.loop; })
      .def_property_readonly("lookahead",
                             [](const Case& c) { return c.file.closed_loop.lookahead; })
      .def_property_readonly("sensitivity",
                             [](const Case& c) { return c.file.closed_loop.sensitivity; })
      .def_property_readonly("t_final", [](const Case& c) { return c.file.closed_loop.t_final; })
      .def_property_readonly("error_window",
                             [](const Case& c) { return c.file.closed_loop.error_window; })
      .def_property_readonly("is_memoryless",
                             [](const Case& c) { return c.file.memoryless_plant != nullptr; });
  module.def("lyapunov_exponents", &LyapunovExponents, py::arg("case"), py::arg("window"),
             "Finite-time Lyapunov exponents (1/s, largest first) of the case's simulated loop "
             "over window = (a, b), by the QR method over its steps "
             "(ComputeTrackingLyapunovExponents). case: a path or a Case. Returns a dict: "
             "exponents, window (on the steps' grid), steps, step, diverged, "
             "exact_second_derivatives. ValueError on a bad window or a loop without a "
             "linearisation (feed-forward law, input limits, adaptive loop integrator).");
  module.def("floquet_multipliers", &FloquetMultipliersOfCase, py::arg("case"),
             py::arg("loop") = "loop",
             "Floquet multipliers of the case's loop along its periodic reference "
             "(ComputeFloquetMultipliers): the periodic orbit by shooting (Newton on the period "
             "map), the eigenvalues of its monodromy, largest modulus first. case: a path or a "
             "Case; loop: 'loop' (the case's own: step product, sample product, or the "
             "continuous loop for an adaptive loop integrator) or 'continuous' (z' = F and its "
             "variational equation). Returns a dict: multipliers (complex), moduli, period, "
             "loop, steps_per_period, step, settled, orbit_found, iterations, residual, "
             "orbit_state, exact_second_derivatives. ValueError on a reference with no period, "
             "a period that is not a whole number of loop steps or samples, a loop without a "
             "linearisation.");
  module.def("load_case", &LoadCase, py::arg("path"),
             "Reads and parses a case file (TOML). CaseFileError (a ValueError, "
             "'FILE:LINE:COLUMN: key: message') on anything wrong.");
  module.def(
      "run_case",
      [](py::object case_or_path, std::optional<Real> T, std::optional<Real> alpha,
         std::optional<std::string> preview, std::optional<std::string> sensitivity,
         std::optional<std::string> loop_integrator,
         std::optional<std::string> lookahead_integrator, std::optional<Real> dt,
         std::optional<Integer> lookahead_steps, std::optional<Real> rtol,
         std::optional<Real> atol) {
        return RunCase(case_or_path,
                       {OptionalRealArgument(T, "T"), OptionalRealArgument(alpha, "alpha"),
                        OptionalRealArgument(dt, "dt"), OptionalRealArgument(rtol, "rtol"),
                        OptionalRealArgument(atol, "atol"), preview, sensitivity,
                        loop_integrator, lookahead_integrator,
                        OptionalIntArgument(lookahead_steps, "lookahead_steps", 1)});
      },
      py::arg("case"), py::kw_only(), py::arg("T") = py::none(), py::arg("alpha") = py::none(),
      py::arg("preview") = py::none(), py::arg("sensitivity") = py::none(),
      py::arg("loop_integrator") = py::none(), py::arg("lookahead_integrator") = py::none(),
      py::arg("dt") = py::none(), py::arg("lookahead_steps") = py::none(),
      py::arg("rtol") = py::none(), py::arg("atol") = py::none(), kRunCaseDoc);
}

#ifdef LOOKAHEAD_PYTHON_CODEGEN
constexpr const char* kCodegenDoc = R"doc(
Generates the case's sampled-data controller as C99 source, as the program `codegen` does
(GenerateController): NAME.h, NAME.c, NAME_demo.c and CMakeLists.txt written into out_dir
(created if missing); returns the paths written, in that order.
case: a path or a Case from load_case(). prefix: the C prefix (a C identifier of at most 58
characters); precision: "double" or "float". Raises CaseFileError (a ValueError naming the key)
on a case the generator does not implement, ValueError on a bad prefix or precision.)doc";

std::vector<std::string> Codegen(py::handle case_or_path, py::handle out_dir,
                                 const std::string& prefix, const std::string& precision) {
  std::unique_ptr<PythonCase> loaded;
  if (py::isinstance<PythonCase>(case_or_path)) {
    loaded = WrapCase(case_or_path.cast<const PythonCase&>().file);
  } else {
    loaded = LoadCase(case_or_path);
  }
  const std::string directory =
      py::module_::import("os").attr("fspath")(out_dir).cast<std::string>();
  ControllerCodeOptions options;
  options.prefix = prefix;
  options.precision = ParseCScalarType(precision);
  GeneratedController controller;
  try {
    controller = GenerateController(loaded->file.closed_loop, options);
  } catch (const CodegenUnsupported& error) {
    loaded->file.Fail(error.key(), error.what() + error.key().size() + 2);
  }
  std::vector<std::string> paths;
  for (const auto& path : WriteGeneratedController(controller, directory)) {
    paths.push_back(path.string());
  }
  return paths;
}
#endif

}  // namespace

void BindCases(py::module_& module) {
  case_file_error_type = PyErr_NewExceptionWithDoc("lookahead.CaseFileError", kCaseFileErrorDoc,
                                                   PyExc_ValueError, nullptr);
  if (!case_file_error_type) throw py::error_already_set();
  module.add_object("CaseFileError", py::handle(case_file_error_type));
  py::register_exception_translator(&TranslateCaseFileError);
  BindCase(module);
#ifdef LOOKAHEAD_PYTHON_CODEGEN
  module.def("codegen", &Codegen, py::arg("case"), py::arg("out_dir"), py::kw_only(),
             py::arg("prefix") = "controller", py::arg("precision") = "double", kCodegenDoc);
#endif
}

}  // namespace lookahead::python
