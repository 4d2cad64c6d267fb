// simulate(): the closed loop of plant and controller, and its result with NumPy arrays.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <array>
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "bindings.h"
#include "conversions.h"
#include "interruption.h"
#include "lookahead/core/validation.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/simulation/closed_loop_simulator.h"
#include "lookahead/simulation/metrics.h"
#include "python_controller.h"

namespace lookahead::python {

namespace {

// What simulate() returns: the run, e(t) = |r(t) - y(t)| per sample, and the Python objects
// of plant and reference (the run's spec references them).
struct PythonSimulationRun {
  ClosedLoopCaseRun run;
  Vector errors;
  py::object plant_object;
  py::object reference_object;
};

// The settings simulate() takes beside plant, reference and controller.
struct RunArguments {
  py::handle x0, u0, loop, error_window;
  std::optional<double> sample_period;
  double t_final = 10.0;
  double output_step = 0.01;
  std::string label;
};

// The run settings, each number converted by name (RealArgument).
RunArguments RunSettings(py::handle x0, py::handle u0, py::handle loop, py::handle error_window,
                         const std::optional<Real>& sample_period, const Real& t_final,
                         const Real& output_step, std::string label) {
  return {x0,
          u0,
          loop,
          error_window,
          OptionalRealArgument(sample_period, "sample_period"),
          RealArgument(t_final, "t_final"),
          RealArgument(output_step, "output_step"),
          std::move(label)};
}

// Copies the run settings into spec; x0, u0 and error_window are checked by name.
void ApplyRunArguments(const RunArguments& arguments, ClosedLoopCase& spec) {
  const Plant& plant = *spec.plant;
  spec.label = arguments.label;
  spec.simulation.loop = IntegratorArgument(arguments.loop, "loop", PaperLoopIntegratorConfig());
  spec.simulation.t_final = arguments.t_final;
  spec.simulation.output_step = arguments.output_step;
  spec.simulation.sample_period = arguments.sample_period;
  if (!arguments.x0.is_none()) {
    const VectorArgument x0(arguments.x0, "x0");
    RequireVector("simulate", "x0", x0, plant.state_dimension());
    spec.x0 = x0.copy();
  }
  if (!arguments.u0.is_none()) {
    const VectorArgument u0(arguments.u0, "u0");
    RequireVector("simulate", "u0", u0, plant.input_dimension());
    spec.u0 = u0.copy();
  }
  if (!arguments.error_window.is_none()) {
    const VectorArgument window(arguments.error_window, "error_window");
    RequireDimension("simulate", "error_window", window.size(), 2);
    spec.error_window = {window.view()(0), window.view()(1)};
  }
}

py::object Wrap(ClosedLoopCaseRun run, py::object plant_object, py::object reference_object) {
  auto wrapped = std::make_unique<PythonSimulationRun>();
  const SimulationResult& result = run.result;
  wrapped->errors = (result.references - result.outputs).rowwise().norm();
  wrapped->run = std::move(run);
  wrapped->plant_object = std::move(plant_object);
  wrapped->reference_object = std::move(reference_object);
  return py::cast(std::move(wrapped));
}

py::object SimulateCase(std::shared_ptr<Plant> plant, std::shared_ptr<Reference> reference,
                        double T, py::handle alpha, const std::string& preview,
                        py::handle lookahead, const std::string& sensitivity,
                        const RunArguments& arguments) {
  ClosedLoopCase spec;
  spec.plant = plant;
  spec.reference = reference;
  spec.predictor.horizon = T;
  spec.controller.gain = GainArgument(alpha);
  spec.controller.preview = ParseReferencePreview(preview);
  spec.predictor.lookahead = IntegratorArgument(lookahead, "lookahead", spec.predictor.lookahead);
  spec.predictor.derivative_method = DerivativeMethodArgument(sensitivity, "sensitivity");
  ApplyRunArguments(arguments, spec);
  ClosedLoopCaseRun run = RunInterruptible([&] { return RunClosedLoopCase(spec); });
  return Wrap(std::move(run), py::cast(plant), py::cast(reference));
}

py::object SimulateController(PythonController& controller, double divergence_bound,
                              const RunArguments& arguments) {
  ClosedLoopCase spec = controller.settings;
  ApplyRunArguments(arguments, spec);
  ValidateClosedLoopCase(spec);
  SimulationConfig config = SimulationConfigOf(spec);
  config.divergence_bound = divergence_bound;
  const Vector x0 = spec.x0.size() ? spec.x0 : Vector::Zero(spec.plant->state_dimension());
  const Vector u0 = spec.u0.size() ? spec.u0 : Vector::Zero(spec.plant->input_dimension());
  const auto lock = LockForUse(controller.busy, "this NewtonFlowController");
  ClosedLoopCaseRun run{spec, {}, {}, 0.0};
  RunInterruptible([&] {
    const auto start = std::chrono::steady_clock::now();
    run.result = Simulate(*spec.plant, *controller.controller, *spec.reference, x0, u0, config);
    run.metrics = ComputeMetrics(run.result, ErrorWindowOf(spec));
    run.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  });
  return Wrap(std::move(run), controller.plant_object, controller.reference_object);
}

constexpr const char* kSimulateDoc = R"doc(
Simulates the closed loop z = (x, u) of a plant and the Newton-Raphson flow controller
u' = alpha(t) (dg/du)^{-1} (r(t + T) - g(u)) from (x0, u0) at t = 0 to t_final, and returns a
SimulationResult: the recorded samples as NumPy arrays, the tracking metrics over error_window
and the divergence information.

Two forms:
  simulate(plant, reference, T, alpha, preview=, lookahead=, sensitivity=, <run settings>)
      builds the predictor and controller (RunClosedLoopCase), so one call runs a case;
  simulate(controller, <run settings>, divergence_bound=1e100)
      runs a NewtonFlowController built before (Simulate).
Run settings (keywords): x0, u0 (default 0), t_final (10), output_step (the recording step,
0.01), loop (the loop integrator: an IntegratorConfig or a name; default forward Euler with
dt = 0.01, the paper's), sample_period (sampled-data mode), error_window ((a, b), default
(0, t_final)), label. Defaults are the paper's (its Section III): Euler loop dt = 0.01, Euler
lookahead with 100 steps, exact discrete sensitivities, alpha = 1, preview t+T.

Plain mode: the loop integrator advances z' = F(t, z) over each recording interval, taking its
own steps inside; a fixed-step loop with step_size dt takes m = interval / dt steps (rounded
when the quotient is an integer to 64 eps, else its ceiling), so rounding in the interval ends
never adds a sliver step. A fixed loop step longer than output_step, or one that does not divide it, is taken as
asked and the recording step becomes a whole multiple of it (result.output_step).
Sampled-data mode (sample_period = h): at t_j = j h, u'_j = controller rate at (t_j, x_j, u_j);
the plant is advanced over [t_j, t_{j+1}] with u_j held; u_{j+1} = u_j + h u'_j. Every m-th
sample is recorded, m = output_step / h (an integer), and the last one.

After each interval the state is checked: a non-finite entry or |z|_inf > divergence_bound stops
the run with diverged = True and divergence_time = the interval's end (that state is not
recorded). A SolverError or SingularJacobianError raised inside the loop is not raised: the run
stops as diverged at the error's time with the message in divergence_reason, so parameter sweeps
never crash on an unstable case. Lookahead statistics are reset at the start.

The GIL is released while the C++ loop runs (a Python plant takes it back for its callbacks), so
simulations in several Python threads run side by side. Ctrl-C stops the run within a fraction
of a second: about every 50 ms the loop takes the GIL briefly to run Python's signal handlers
(PyErr_CheckSignals), and the exception a handler raises (KeyboardInterrupt) is raised here; an
interrupted run is never returned as diverged. Arrays are read in place when they are
contiguous float64 ones; the result's arrays are views of the C++ result (no copy).

Raises ValueError (the C++ message, naming the argument or field) on a bad setting, before
running: x0 or u0 of the wrong size or not finite, an unknown integrator, sensitivity or
preview name, T <= 0, alpha <= 0, an error window outside [0, t_final], a loop step longer than
the run.
)doc";

void BindSimulate(py::module_& module) {
  module.def(
      "simulate",
      [](std::shared_ptr<Plant> plant, std::shared_ptr<Reference> reference, Real T,
         py::object alpha, const std::string& preview, py::object lookahead,
         const std::string& sensitivity, py::object x0, py::object u0, Real t_final,
         Real output_step, py::object loop, std::optional<Real> sample_period,
         py::object error_window, std::string label) {
        return SimulateCase(std::move(plant), std::move(reference), RealArgument(T, "T"), alpha,
                            preview, lookahead, sensitivity,
                            RunSettings(x0, u0, loop, error_window, sample_period, t_final,
                                        output_step, std::move(label)));
      },
      py::arg("plant"), py::arg("reference"), py::arg("T") = 1.0, py::arg("alpha") = 1.0,
      py::kw_only(), py::arg("preview") = "t+T", py::arg("lookahead") = py::none(),
      py::arg("sensitivity") = "integrator", py::arg("x0") = py::none(), py::arg("u0") = py::none(),
      py::arg("t_final") = 10.0, py::arg("output_step") = 0.01, py::arg("loop") = py::none(),
      py::arg("sample_period") = py::none(), py::arg("error_window") = py::none(),
      py::arg("label") = "", kSimulateDoc);
  module.def(
      "simulate",
      [](PythonController& controller, py::object x0, py::object u0, Real t_final,
         Real output_step, py::object loop, std::optional<Real> sample_period,
         py::object error_window, Real divergence_bound, std::string label) {
        return SimulateController(controller, RealArgument(divergence_bound, "divergence_bound"),
                                  RunSettings(x0, u0, loop, error_window, sample_period, t_final,
                                              output_step, std::move(label)));
      },
      py::arg("controller"), py::kw_only(), py::arg("x0") = py::none(), py::arg("u0") = py::none(),
      py::arg("t_final") = 10.0, py::arg("output_step") = 0.01, py::arg("loop") = py::none(),
      py::arg("sample_period") = py::none(), py::arg("error_window") = py::none(),
      py::arg("divergence_bound") = 1e100, py::arg("label") = "");
}

constexpr const char* kResultDoc = R"doc(
What simulate() records: samples on the output grid, row i of each array belonging to time[i].
The arrays are read-only NumPy views of the C++ result, owned by this object (no copy): copy
one (numpy.array(result.states)) to change it or to keep it beyond the result.
)doc";

// A read-only view of one of the result's matrices, owned by the Python result object.
template <Matrix SimulationResult::*member>
py::array ResultMatrix(py::handle self) {
  return MatrixView(self.cast<const PythonSimulationRun&>().run.result.*member, self);
}

void BindArrays(py::class_<PythonSimulationRun>& result) {
  result.def_property_readonly(
      "time",
      [](py::handle self) {
        const auto& time = self.cast<const PythonSimulationRun&>().run.result.time;
        return VectorView(time.data(), static_cast<Eigen::Index>(time.size()), self);
      },
      "Sample times (samples).");
  result.def_property_readonly("states", &ResultMatrix<&SimulationResult::states>,
                               "x at the samples (samples x n).");
  result.def_property_readonly("inputs", &ResultMatrix<&SimulationResult::inputs>,
                               "u at the samples (samples x k).");
  result.def_property_readonly("outputs", &ResultMatrix<&SimulationResult::outputs>,
                               "y = h(x) at the samples (samples x p).");
  result.def_property_readonly("references", &ResultMatrix<&SimulationResult::references>,
                               "r(t) at the sample times (samples x k; not the preview r(t + T)).");
  result.def_property_readonly(
      "input_rates", &ResultMatrix<&SimulationResult::input_rates>,
      "u' at the samples (samples x k): the loop's own evaluation at the interval's start (plain\n"
      "mode) or the rate the controller used (sampled-data mode); NaN where it could not be\n"
      "evaluated (the last sample before a failure).");
  result.def_property_readonly(
      "errors",
      [](py::handle self) {
        const Vector& errors = self.cast<const PythonSimulationRun&>().errors;
        return VectorView(errors.data(), errors.size(), self);
      },
      "e(t) = |r(t) - y(t)| at the samples, the Euclidean norm over components (samples).");
}

void BindRunInformation(py::class_<PythonSimulationRun>& result) {
  using Run = PythonSimulationRun;
  result.def_property_readonly("label", [](const Run& self) { return self.run.spec.label; })
      .def_property_readonly(
          "metrics", [](const Run& self) { return self.run.metrics; },
          "The TrackingMetrics over error_window (a copy).")
      .def_property_readonly("diverged", [](const Run& self) { return self.run.result.diverged; })
      .def_property_readonly(
          "divergence_time", [](const Run& self) { return self.run.result.divergence_time; },
          "The time at which the run stopped (NaN when it did not diverge).")
      .def_property_readonly(
          "divergence_reason", [](const Run& self) { return self.run.result.divergence_reason; },
          "'non-finite state', '|z|_inf = ... above divergence_bound = ...', or the message of\n"
          "the SolverError / SingularJacobianError caught; empty when not diverged.")
      .def_property_readonly(
          "status", [](const Run& self) { return RunStatusName(self.run.result.status); },
          "How the run ended: 'completed', 'diverged' (a non-finite state or one above the\n"
          "bound), 'solver_failure' (an integrator failed), 'singular_jacobian' (dg/du could not\n"
          "be inverted) or 'interrupted'.")
      .def_property_readonly(
          "output_step", [](const Run& self) { return self.run.result.output_step; },
          "The recording step that ran.")
      .def_property_readonly(
          "loop_step_size", [](const Run& self) { return self.run.result.loop_step_size; },
          "The fixed loop step that ran, NaN for a step count or an adaptive loop.")
      .def_property_readonly("loop_statistics",
                             [](const Run& self) { return self.run.result.loop; })
      .def_property_readonly("lookahead_statistics",
                             [](const Run& self) { return self.run.result.lookahead; })
      .def_property_readonly(
          "wall_seconds", [](const Run& self) { return self.run.wall_seconds; },
          "Wall time of the C++ run (predictor and controller built, Simulate, metrics), the GIL\n"
          "released: what the same run costs from C++.")
      .def_property_readonly("plant", [](const Run& self) { return self.plant_object; })
      .def_property_readonly("reference", [](const Run& self) { return self.reference_object; })
      .def(
          "to_json",
          [](const Run& self) {
            return py::module_::import("json").attr("loads")(ClosedLoopCaseToJson(self.run).dump());
          },
          "The case as the studies' summary.json writes it: {'label', 'params', 'metrics'}.")
      .def(
          "write_csv",
          [](const Run& self, const std::string& path) { WriteClosedLoopCaseCsv(self.run, path); },
          py::arg("path"), "The study CSV: t, x1..xn, u1..uk, y1..yp, r1..rk, error, udot1..udotk.")
      .def("__len__", [](const Run& self) { return self.run.result.sample_count(); })
      .def("__repr__", [](const Run& self) {
        return "<SimulationResult '" + self.run.spec.label +
               "': " + std::to_string(self.run.result.sample_count()) +
               " samples, error_integral " + FormatNumber(self.run.metrics.error_integral) +
               (self.run.result.diverged ? ", diverged>" : ">");
      });
}

void BindMetrics(py::module_& module) {
  py::class_<TrackingMetrics>(
      module, "TrackingMetrics",
      "Metrics of one run; the error is e(t) = |r(t) - y(t)|, the Euclidean norm over components.")
      .def_readonly("error_integral", &TrackingMetrics::error_integral,
                    "int_a^b e(t) dt by the trapezoid rule on the recorded grid (a and b added,\n"
                    "e interpolated there); +inf when the run diverged before b.")
      .def_readonly("error_window", &TrackingMetrics::error_window, "(a, b).")
      .def_readonly("mean_abs_error", &TrackingMetrics::mean_abs_error, "error_integral / (b - a).")
      .def_readonly("max_abs_output", &TrackingMetrics::max_abs_output,
                    "max over all samples of |y|_inf (the whole run).")
      .def_readonly("final_output", &TrackingMetrics::final_output, "y at the last sample.")
      .def_readonly("final_state", &TrackingMetrics::final_state, "x at the last sample.")
      .def_readonly("peak_abs_input", &TrackingMetrics::peak_abs_input)
      .def_readonly("peak_abs_input_rate", &TrackingMetrics::peak_abs_input_rate,
                    "max over all samples of |u'|_inf (NaN rates skipped).")
      .def_readonly("diverged", &TrackingMetrics::diverged)
      .def_readonly("divergence_time", &TrackingMetrics::divergence_time);
}

}  // namespace

py::object WrapSimulationRun(ClosedLoopCaseRun&& run, py::object plant_object,
                             py::object reference_object) {
  return Wrap(std::move(run), std::move(plant_object), std::move(reference_object));
}

void BindSimulation(py::module_& module) {
  BindMetrics(module);
  py::class_<PythonSimulationRun> result(module, "SimulationResult", kResultDoc);
  BindArrays(result);
  BindRunInformation(result);
  BindSimulate(module);
}

}  // namespace lookahead::python
