// The NMPC baseline (lookahead::nmpc) from Python: NmpcController (solve, simulate) and the
// NmpcRun that simulate() and run_case() on a case of controller.kind = "nmpc" return.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "bindings.h"
#include "conversions.h"
#include "lookahead/cases/case_file.h"
#include "lookahead/core/validation.h"
#include "lookahead/nmpc/nmpc_case.h"
#include "lookahead/nmpc/nmpc_controller.h"
#include "python_controller.h"

namespace lookahead::python {

namespace {

// A controller with the Python objects of its plant and reference, which it references.
struct PythonNmpc {
  std::unique_ptr<NmpcController> controller;
  std::shared_ptr<Plant> plant;
  std::shared_ptr<Reference> reference;
  IntegratorConfig interval_integrator;
  std::mutex busy;
};

// What simulate() and run_case() give for the NMPC: the run as a SimulationResult and the
// compute per control step.
struct PythonNmpcRun {
  py::object result;
  py::dict compute;
  std::vector<py::dict> solves;
};

py::dict ComputeDict(const NmpcComputeStatistics& compute) {
  py::dict statuses;
  for (const auto& [status, count] : compute.statuses) statuses[py::str(status)] = count;
  py::dict dict;
  dict["solves"] = compute.solves;
  dict["median_cpu_us"] = compute.median_cpu_us;
  dict["p95_cpu_us"] = compute.p95_cpu_us;
  dict["p99_cpu_us"] = compute.p99_cpu_us;
  dict["max_cpu_us"] = compute.max_cpu_us;
  dict["mean_iterations"] = compute.mean_iterations;
  dict["max_iterations"] = compute.max_iterations;
  dict["failures"] = compute.failures;
  dict["budget_exceeded"] = compute.budget_exceeded;
  dict["iteration_limited"] = compute.iteration_limited;
  dict["statuses"] = statuses;
  return dict;
}

py::object WrapNmpcRun(NmpcCaseRun&& run, py::object plant_object, py::object reference_object) {
  auto wrapped = std::make_unique<PythonNmpcRun>();
  wrapped->compute = ComputeDict(run.run.compute);
  for (const NmpcSolveRecord& solve : run.run.solves) {
    py::dict record;
    record["cpu_seconds"] = solve.cpu_seconds;
    record["iterations"] = solve.iterations;
    record["applied"] = solve.applied;
    record["status"] = solve.status;
    wrapped->solves.push_back(record);
  }
  wrapped->result = WrapSimulationRun(AsClosedLoopCaseRun(run), std::move(plant_object),
                                      std::move(reference_object));
  return py::cast(std::move(wrapped));
}

// NmpcOptions from keywords; each is checked by ValidateNmpcOptions (ValueError naming it).
struct NmpcOptionArguments {
  int horizon_steps;
  py::handle Q, R, input_lower, input_upper;
  double terminal_weight, tolerance, time_budget;
  int max_iterations;
  std::string hessian;
  bool warm_start, accept_iteration_limit;
};

NmpcOptions NmpcOptionsOf(const NmpcOptionArguments& a) {
  NmpcOptions options;
  options.horizon_steps = a.horizon_steps;
  if (!a.Q.is_none()) options.output_weight = VectorArgument(a.Q, "Q").copy();
  if (!a.R.is_none()) options.input_change_weight = VectorArgument(a.R, "R").copy();
  if (!a.input_lower.is_none()) {
    options.input_lower = VectorArgument(a.input_lower, "input_lower").copy();
  }
  if (!a.input_upper.is_none()) {
    options.input_upper = VectorArgument(a.input_upper, "input_upper").copy();
  }
  options.terminal_weight = a.terminal_weight;
  options.tolerance = a.tolerance;
  options.time_budget = a.time_budget;
  options.max_iterations = a.max_iterations;
  options.hessian = a.hessian;
  options.warm_start = a.warm_start;
  options.accept_iteration_limit = a.accept_iteration_limit;
  return options;
}

constexpr const char* kNmpcDoc = R"doc(
The tracking NMPC baseline (lookahead::nmpc over IPOPT): at each sample t_0 it minimises
sum_{i=1}^{N} w_i ||h(x_i) - r(t_i)||^2_Q + sum_{i=0}^{N-1} ||u_i - u_{i-1}||^2_R by multiple
shooting over N = horizon_steps intervals of sample_period, each integrated by
interval_integrator (a fixed-step scheme: its exact discrete sensitivities are the NLP's
Jacobian), subject to the box input_lower <= u_i <= input_upper, warm-started from the previous
solution. Q, R: the diagonals (a number or one per output / input; default 1 and 0.01);
terminal_weight w_N; tolerance and max_iterations are IPOPT's; time_budget CPU seconds per
solve (inf: none); hessian "limited-memory" (L-BFGS), "gauss-newton" (exact for LTI plants)
or "exact" (the Lagrangian's Hessian: a plant with second derivatives, an euler or rk4
interval_integrator);
accept_iteration_limit applies the iterate of a solve stopped at max_iterations (RTI-like).
A solve that fails or exceeds its budget holds the previous input. ValueError names a bad
setting.
)doc";

void BindNmpcRun(py::module_& module) {
  py::class_<PythonNmpcRun>(module, "NmpcRun",
                            "An NMPC closed-loop run: result (a SimulationResult: time, states, "
                            "inputs, outputs, references, metrics), compute (CPU per control "
                            "step: median_cpu_us, p95_cpu_us, p99_cpu_us, max_cpu_us, "
                            "mean_iterations, failures, statuses, ...) and solves (one dict per "
                            "sample: cpu_seconds, iterations, applied, status).")
      .def_readonly("result", &PythonNmpcRun::result)
      .def_readonly("compute", &PythonNmpcRun::compute)
      .def_readonly("solves", &PythonNmpcRun::solves);
}

void BindNmpcController(py::module_& module) {
  py::class_<PythonNmpc>(module, "NmpcController", kNmpcDoc)
      .def(py::init([](std::shared_ptr<Plant> plant, std::shared_ptr<Reference> reference,
                       double sample_period, py::handle interval_integrator, int horizon_steps,
                       py::handle Q, py::handle R, double terminal_weight,
                       py::handle input_lower, py::handle input_upper, double tolerance,
                       int max_iterations, double time_budget, const std::string& hessian,
                       bool warm_start, bool accept_iteration_limit) {
             auto result = std::make_unique<PythonNmpc>();
             result->plant = std::move(plant);
             result->reference = std::move(reference);
             IntegratorConfig rk4;
             rk4.name = "rk4";
             rk4.step_count = 10;
             result->interval_integrator =
                 IntegratorArgument(interval_integrator, "interval_integrator", rk4);
             const NmpcOptions options = NmpcOptionsOf(
                 {horizon_steps, Q, R, input_lower, input_upper, terminal_weight, tolerance,
                  time_budget, max_iterations, hessian, warm_start, accept_iteration_limit});
             result->controller = std::make_unique<NmpcController>(
                 *result->plant, *result->reference, result->interval_integrator,
                 sample_period, options);
             return result;
           }),
           py::arg("plant"), py::arg("reference"), py::kw_only(), py::arg("sample_period"),
           py::arg("interval_integrator") = py::none(), py::arg("horizon_steps") = 10,
           py::arg("Q") = py::none(), py::arg("R") = py::none(),
           py::arg("terminal_weight") = 1.0, py::arg("input_lower") = py::none(),
           py::arg("input_upper") = py::none(), py::arg("tolerance") = 1e-8,
           py::arg("max_iterations") = 100,
           py::arg("time_budget") = std::numeric_limits<double>::infinity(),
           py::arg("hessian") = "limited-memory", py::arg("warm_start") = true,
           py::arg("accept_iteration_limit") = false)
      .def(
          "solve",
          [](PythonNmpc& self, double t, py::handle x, py::handle previous_input) {
            const VectorArgument state(x, "x");
            const VectorArgument input(previous_input, "previous_input");
            const auto lock = LockForUse(self.busy, "this NmpcController");
            py::gil_scoped_release release;
            const NmpcSolveReport& report =
                self.controller->Solve(t, state.view(), input.view());
            py::gil_scoped_acquire acquire;
            py::dict dict;
            dict["input"] = VectorCopy(report.input);
            dict["applied"] = report.applied;
            dict["status"] = report.status;
            dict["iterations"] = report.iterations;
            dict["cpu_seconds"] = report.cpu_seconds;
            dict["budget_exceeded"] = report.budget_exceeded;
            dict["iteration_limited"] = report.iteration_limited;
            dict["objective"] = report.objective;
            return dict;
          },
          py::arg("t"), py::arg("x"), py::arg("previous_input"),
          "One solve from x(t) with the input held before t: a dict with input (the u_0 to "
          "apply, or previous_input held on a failure), applied, status (IPOPT's), iterations, "
          "cpu_seconds, budget_exceeded, iteration_limited, objective.")
      .def("reset", [](PythonNmpc& self) { self.controller->Reset(); },
           "Forgets the previous solution: the next solve starts cold.")
      .def(
          "simulate",
          [](PythonNmpc& self, double t_final, py::handle x0, py::handle u0, py::handle loop,
             std::optional<double> output_step, py::handle error_window) {
            ClosedLoopCase spec;
            spec.label = "nmpc";
            spec.plant = self.plant;
            spec.reference = self.reference;
            spec.predictor.lookahead = self.interval_integrator;
            spec.simulation.sample_period = self.controller->sample_period();
            spec.simulation.output_step = output_step.value_or(*spec.simulation.sample_period);
            spec.simulation.t_final = t_final;
            spec.simulation.loop = IntegratorArgument(loop, "loop", self.interval_integrator);
            if (!x0.is_none()) spec.x0 = VectorArgument(x0, "x0").copy();
            if (!u0.is_none()) spec.u0 = VectorArgument(u0, "u0").copy();
            if (!error_window.is_none()) {
              const VectorArgument window(error_window, "error_window");
              RequireDimension("NmpcController.simulate", "error_window", window.size(), 2);
              spec.error_window = {window.view()(0), window.view()(1)};
            }
            const auto lock = LockForUse(self.busy, "this NmpcController");
            NmpcCaseRun run;
            {
              py::gil_scoped_release release;
              run = RunNmpcCase(spec, self.controller->options());
            }
            return WrapNmpcRun(std::move(run), py::cast(self.plant), py::cast(self.reference));
          },
          py::kw_only(), py::arg("t_final"), py::arg("x0") = py::none(),
          py::arg("u0") = py::none(), py::arg("loop") = py::none(),
          py::arg("output_step") = py::none(), py::arg("error_window") = py::none(),
          "The sampled-data loop (SimulateNmpc): a solve every sample_period, the input held "
          "while the loop integrator (default: interval_integrator) advances the plant; "
          "returns an NmpcRun. A fresh controller of the same settings runs it.")
      .def_property_readonly("sample_period",
                             [](const PythonNmpc& self) { return self.controller->sample_period(); });
}

}  // namespace

py::object RunNmpcCaseObject(const CaseFile& file, py::object plant_object,
                             py::object reference_object) {
  NmpcCaseRun run;
  {
    py::gil_scoped_release release;
    run = RunNmpcCase(file.closed_loop, file.nmpc);
  }
  return WrapNmpcRun(std::move(run), std::move(plant_object), std::move(reference_object));
}

void BindNmpc(py::module_& module) {
  BindNmpcRun(module);
  BindNmpcController(module);
}

}  // namespace lookahead::python
