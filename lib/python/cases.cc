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
#include "case_keywords.h"
#include "interruption.h"
#include "lookahead/analysis/floquet_multipliers.h"
#include "lookahead/analysis/tracking_lyapunov.h"
#include "lookahead/cases/case_file.h"
#include "lookahead/simulation/closed_loop_case.h"
#ifdef LOOKAHEAD_PYTHON_CODEGEN
#include "lookahead/codegen/controller_c_source.h"
#endif
#ifdef LOOKAHEAD_PYTHON_SWEEP
#include "lookahead/sweep/case_sweep.h"
#include "lookahead/sweep/sweep_grid.h"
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

// Whether an NMPC case would leave `setting` unread: it has no Newton-flow controller (the
// [controller] settings but the input box's bounds, which are the NMPC's box; its lookahead
// integrates the shooting intervals).
bool NmpcLeavesUnread(const CaseSetting& setting) {
  const std::string& key = setting.file_key;
  const bool box = key == "controller.input_limits.lower" ||
                   key == "controller.input_limits.upper" || setting.name == "input_limits";
  return key.rfind("controller.", 0) == 0 && !box;
}

// A case given as a Case (copied) or as a path (loaded).
std::unique_ptr<PythonCase> CaseOrPath(py::handle case_or_path) {
  if (py::isinstance<PythonCase>(case_or_path)) {
    return WrapCase(case_or_path.cast<const PythonCase&>().file);
  }
  return LoadCase(case_or_path);
}

// ValueError unless the case is a Newton-flow loop of plant and lookahead (what the loop's
// analyses linearise).
void RequireNewtonFlowLoop(const PythonCase& loaded, const char* what) {
  if (loaded.file.is_nmpc() || loaded.file.memoryless_plant) {
    throw py::value_error(loaded.file.source + ": " + what +
                          " needs a Newton-flow loop of plant and lookahead");
  }
}

py::object RunCase(py::handle case_or_path, const py::kwargs& keywords) {
  std::unique_ptr<PythonCase> loaded = CaseOrPath(case_or_path);
  const CaseOverrides overrides = KeywordOverrides(keywords);
  if (loaded->file.is_nmpc()) {
    for (const GivenSetting& given : overrides.given()) {
      if (NmpcLeavesUnread(*given.setting)) {
        throw py::value_error(given.origin + ": " + SettingLabel(*given.setting) +
                              ": controller.kind = \"nmpc\" has no Newton-flow controller "
                              "(set the NMPC in [nmpc])");
      }
    }
  }
  if (!overrides.empty()) loaded = WrapCase(ApplyCaseOverrides(std::move(loaded->file), overrides));
  // A keyword the case would not read (a read_when condition fails, or two that exclude each
  // other) is refused (ValueError), never ignored.
  RequireSettingsRead(loaded->file.closed_loop, overrides.given());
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

#ifdef LOOKAHEAD_PYTHON_SWEEP
// A value of a grid field as the program sweep reads it: a str as given, a number in the
// grid's shortest round-trip form (FormatSweepNumber).
std::string GridValueText(const std::string& field, py::handle value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (PyBool_Check(value.ptr()) || !(PyFloat_Check(value.ptr()) || PyLong_Check(value.ptr()))) {
    throw py::type_error("run_sweep_point: point[" + field + "] = " +
                         py::repr(value).cast<std::string>() +
                         ": a grid value is a number or a str (as written after --grid FIELD=)");
  }
  return FormatSweepNumber(value.cast<double>());
}

// The case a one-point grid of the program sweep builds (CaseSweep::CheckGrid, then CaseAt:
// the values written into the file's text before it is read), run as a sweep point runs.
py::object RunSweepPoint(py::handle case_or_path, const py::dict& point) {
  std::unique_ptr<PythonCase> loaded = CaseOrPath(case_or_path);
  if (point.empty()) throw py::value_error("run_sweep_point: point is empty; give a field");
  std::vector<SweepAxis> axes;
  for (const auto& [key, value] : point) {
    const std::string field = py::str(key).cast<std::string>();
    axes.push_back(ParseSweepAxis(field + "=" + GridValueText(field, value)));
    if (axes.back().values.size() != 1) {
      throw py::value_error("run_sweep_point: point[" + field + "]: one value, not " +
                            std::to_string(axes.back().values.size()));
    }
  }
  const SweepGrid grid(std::move(axes), SweepCombination::kProduct);
  const CaseSweep sweep(loaded->file, CaseSweepWhat::kMetrics);
  sweep.CheckGrid(grid);
  ClosedLoopCase spec = sweep.CaseAt(grid.Point(0));
  py::object plant = py::cast(std::const_pointer_cast<Plant>(spec.plant));
  py::object reference = py::cast(std::const_pointer_cast<Reference>(spec.reference));
  ClosedLoopCaseRun run = RunInterruptible([&] { return RunClosedLoopCase(spec); });
  return WrapSimulationRun(std::move(run), plant, reference);
}
#endif

// The finite-time Lyapunov exponents of a case's loop over window (tracking_lyapunov.h).
py::dict LyapunovExponents(py::handle case_or_path, const std::array<double, 2>& window) {
  std::unique_ptr<PythonCase> loaded = CaseOrPath(case_or_path);
  RequireNewtonFlowLoop(*loaded, "lyapunov_exponents");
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
  std::unique_ptr<PythonCase> loaded = CaseOrPath(case_or_path);
  RequireNewtonFlowLoop(*loaded, "floquet_multipliers");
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

// run_case's docstring: what it does, then one line per keyword from the settings schema.
const char* RunCaseDoc() {
  static const std::string doc =
      "Runs the tracking case of a case file (TOML; data/cases/README.md) as the\n"
      "program `track` does: plant, reference, controller, loop and lookahead integrators and\n"
      "simulation from the file, then simulate() (RunClosedLoopCase); returns a SimulationResult,\n"
      "or for a case of controller.kind = \"nmpc\" the NMPC's NmpcRun (RunNmpcCase; the\n"
      "Newton-flow controller's keywords are refused there, the input box's are the NMPC's).\n"
      "case: a path or a Case from load_case(). **settings: the keywords of the settings schema\n"
      "(case_settings(); the programs' flags and the case file's keys are the same settings),\n"
      "each replacing the file's value as a flag does (ApplyCaseOverrides over the file, then\n"
      "RequireSettingsRead: a keyword the case would not read is refused). Raises TypeError on\n"
      "an unknown keyword or a value of the wrong type (\"keyword alpha: controller.alpha =\n"
      "'abc': must be a number > 0\"), ValueError on a bad value or a keyword the case would\n"
      "not read, CaseFileError (a ValueError, 'FILE:LINE:COLUMN: key: message') on a bad file.\n"
      "The GIL is released while it runs; Ctrl-C stops it within a fraction of a second\n"
      "(KeyboardInterrupt).\n\n"
      "Keywords (type, range [unit]; default (its source); what it sets):\n" +
      KeywordDocLines();
  return doc.c_str();
}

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
      .def_property_readonly("T",
                             [](const Case& c) { return c.file.closed_loop.predictor.horizon; })
      .def_property_readonly("alpha",
                             [](const Case& c) { return c.file.closed_loop.controller.gain; })
      .def_property_readonly(
          "preview",
          [](const Case& c) { return ReferencePreviewName(c.file.closed_loop.controller.preview); })
      .def_property_readonly("loop",
                             [](const Case& c) { return c.file.closed_loop.simulation.loop; })
      .def_property_readonly("lookahead",
                             [](const Case& c) { return c.file.closed_loop.predictor.lookahead; })
      .def_property_readonly(
          "derivative_method",
          [](const Case& c) { return c.file.closed_loop.predictor.derivative_method; })
      .def_property_readonly("t_final",
                             [](const Case& c) { return c.file.closed_loop.simulation.t_final; })
      .def_property_readonly("error_window",
                             [](const Case& c) { return ErrorWindowOf(c.file.closed_loop); })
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
#ifdef LOOKAHEAD_PYTHON_SWEEP
  module.def("run_sweep_point", &RunSweepPoint, py::arg("case"), py::arg("point"),
             "Runs the case one point of the program `sweep` builds: point maps grid fields "
             "to one value each ({'controller.alpha': 2, 'loop.name': 'rk4'}, as after "
             "--grid FIELD=), checked as the sweep checks its grid (CaseSweep::CheckGrid) and "
             "written into the file's text before it is read (CaseSweep::CaseAt); returns its "
             "SimulationResult (to_json(): the case JSON). case: a path or a Case. ValueError "
             "on a field or value the sweep refuses, TypeError on a value that is neither a "
             "number nor a str.");
#endif
  module.def(
      "run_case",
      [](py::object case_or_path, const py::kwargs& settings) {
        return RunCase(case_or_path, settings);
      },
      py::arg("case"), RunCaseDoc());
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
  std::unique_ptr<PythonCase> loaded = CaseOrPath(case_or_path);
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
