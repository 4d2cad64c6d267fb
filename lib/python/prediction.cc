// Integrators by name with their config, their statistics, and the Predictor (g, dg/du, dg/dx).
#include <pybind11/stl.h>

#include <memory>
#include <mutex>
#include <optional>
#include <limits>
#include <string>

#include "bindings.h"
#include "conversions.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/integrators/integrator_statistics.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "python_controller.h"

namespace lookahead::python {

namespace {

PyObject* prediction_type = nullptr;

// A Predictor with the plant it references.
struct PythonPredictor {
  py::object plant_object;
  std::shared_ptr<const Plant> plant;
  std::unique_ptr<Predictor> predictor;
  std::mutex busy;
};

constexpr const char* kIntegratorConfigDoc = R"doc(
Settings of an integrator, chosen by name (integrator_names()): euler, rk4, cvodes-bdf,
cvodes-adams, odeint-rk4, odeint-dopri5, odeint-rk78, odeint-bulirsch-stoer, and reference-mp
(50 digits, for plants with an extended-precision model: InvertedPendulumPlant, LtiPlant and
expression plants; a Python plant is refused when the Predictor is built). Fixed-step schemes read step_size or step_count (at most
one may be set; for a lookahead neither means step_count = 100, the paper's; for the loop of
simulate(), steps of 0.01); adaptive schemes read rtol, atol, max_steps,
sensitivity_error_control. A setting the scheme does not read is refused, not ignored.
)doc";

void BindIntegratorConfig(py::module_& module) {
  py::class_<IntegratorConfig> type(module, "IntegratorConfig", kIntegratorConfigDoc);
  type
      .def(py::init([](std::string name, std::optional<Real> step_size,
                       std::optional<Integer> step_count, Real rtol, Real atol, Integer max_steps,
                       bool sensitivity_error_control) {
             IntegratorConfig config{
                 std::move(name),
                 OptionalRealArgument(step_size, "step_size"),
                 OptionalIntArgument(step_count, "step_count", 1),
                 RealArgument(rtol, "rtol"),
                 RealArgument(atol, "atol"),
                 static_cast<long>(IntegerArgument(max_steps.value, "max_steps", 1,
                                                   std::numeric_limits<long>::max())),
                 sensitivity_error_control};
             ValidateIntegratorConfig(config);
             return config;
           }),
           py::arg("name") = "euler", py::arg("step_size") = py::none(),
           py::arg("step_count") = py::none(), py::arg("rtol") = 1e-8, py::arg("atol") = 1e-10,
           py::arg("max_steps") = 100000, py::arg("sensitivity_error_control") = true,
           "Checked at once: ValueError naming the bad field and its value (an unknown name "
           "lists the valid ones; step_size or step_count on an adaptive scheme is refused).")
      .def_readwrite("name", &IntegratorConfig::name)
      .def_readwrite("sensitivity_error_control", &IntegratorConfig::sensitivity_error_control,
                     "Sensitivities under error control (CVODES, odeint).")
      .def("validate", &ValidateIntegratorConfig, "ValueError naming the bad field, if any.")
      .def("__repr__", [](const IntegratorConfig& config) {
        return "IntegratorConfig(" + DescribeIntegrator(config) + ")";
      });
  DefNumberField(type, "step_size", &IntegratorConfig::step_size,
                 "Fixed step h > 0: steps at t0 + i h, the last one shortened to land on t1.");
  DefNumberField(type, "step_count", &IntegratorConfig::step_count,
                 "Fixed step count N >= 1 per advance: h = (t1 - t0) / N.");
  DefNumberField(type, "rtol", &IntegratorConfig::rtol, "Relative tolerance, > 0.");
  DefNumberField(type, "atol", &IntegratorConfig::atol, "Absolute tolerance, > 0.");
  DefNumberField(type, "max_steps", &IntegratorConfig::max_steps,
                 "Internal step limit per advance, >= 1.");
  module.def("integrator_names", &IntegratorNames,
             "The valid integrator names: euler, rk4, cvodes-bdf, cvodes-adams, odeint-rk4, "
             "odeint-dopri5.");
  module.def("paper_lookahead", &ClosedLoopCase::PaperLookaheadIntegratorConfig,
             "The paper's lookahead: forward Euler with 100 steps (step 0.01 T).");
  module.def("paper_loop", &PaperLoopIntegratorConfig,
             "The paper's loop integrator: forward Euler with dt = 0.01.");
}

void BindIntegratorStatistics(py::module_& module) {
  py::class_<IntegratorStatistics>(module, "IntegratorStatistics",
                                   "Work counters of an integrator, accumulated over calls.")
      .def_readonly("calls", &IntegratorStatistics::calls,
                    "Advance calls over a non-empty interval.")
      .def_readonly("steps", &IntegratorStatistics::steps, "Accepted steps.")
      .def_readonly("rhs_evaluations", &IntegratorStatistics::rhs_evaluations,
                    "Evaluations of f (sensitivity right-hand sides counted apart).")
      .def_readonly("sensitivity_rhs_evaluations",
                    &IntegratorStatistics::sensitivity_rhs_evaluations,
                    "Evaluations of the variational right-hand side.")
      .def_readonly("jacobian_evaluations", &IntegratorStatistics::jacobian_evaluations,
                    "Evaluations of df/dx, df/du.")
      .def_readonly("rejected_steps", &IntegratorStatistics::rejected_steps,
                    "Steps rejected by error control.")
      .def("__repr__", [](const IntegratorStatistics& s) {
        return "IntegratorStatistics(calls=" + std::to_string(s.calls) +
               ", steps=" + std::to_string(s.steps) +
               ", rhs_evaluations=" + std::to_string(s.rhs_evaluations) + ")";
      });
}

constexpr const char* kPredictorDoc = R"doc(
The lookahead prediction of paper Eqs. 13-14: from the measured state x at time t, simulate the
plant over [t, t + T] with the input held at u and return g(u) = h(xi(t + T)) with its Jacobians
dg/du (the controller's) and dg/dx (the stability analysis'), by one of three methods:
- integrator: the lookahead integrator's own sensitivities (exact derivative of a fixed-step
  map, the variational equation for adaptive schemes);
- finite-difference: central differences of g, relative step finite_difference_step (default
  cbrt(eps)); a poor choice on an adaptive lookahead, whose g carries the tolerance's error;
- analytic: the LTI closed form g = C (e^{AT} x + Gamma_T u + gamma_T) (Eqs. 17-18), LtiPlant only.
Holds scratch: one thread at a time (another thread's call raises RuntimeError).
)doc";

std::unique_ptr<PythonPredictor> MakePredictor(std::shared_ptr<Plant> plant, Real T,
                                               py::object lookahead, std::string derivative_method,
                                               std::optional<Real> finite_difference_step) {
  auto result = std::make_unique<PythonPredictor>();
  result->plant_object = py::cast(plant);
  result->plant = std::move(plant);
  PredictorConfig config;
  config.horizon = RealArgument(T, "T");
  config.lookahead = IntegratorArgument(lookahead, "lookahead", config.lookahead);
  config.derivative_method = DerivativeMethodArgument(derivative_method, "derivative_method");
  config.finite_difference_step =
      OptionalRealArgument(finite_difference_step, "finite_difference_step");
  result->predictor = std::make_unique<Predictor>(*result->plant, config);
  return result;
}

py::object Predict(PythonPredictor& self, Real time, py::handle x, py::handle u,
                   bool with_state_jacobian) {
  const double t = RealArgument(time, "t");
  const VectorArgument state(x, "x"), input(u, "u");
  const Plant& plant = *self.plant;
  RequireVector("Predictor.predict", "x", state, plant.state_dimension());
  RequireVector("Predictor.predict", "u", input, plant.input_dimension());
  const auto lock = LockForUse(self.busy, "this Predictor");
  const Prediction* prediction = nullptr;
  {
    py::gil_scoped_release release;
    prediction = &self.predictor->Predict(t, state.view(), input.view(), with_state_jacobian);
  }
  return PredictionTuple(*prediction);
}

void BindPredictor(py::module_& module) {
  // Created once and never destroyed (the interpreter may be finalised before static
  // destructors run).
  prediction_type = py::module_::import("collections")
                        .attr("namedtuple")("Prediction", py::make_tuple("g", "dg_du", "dg_dx"))
                        .release()
                        .ptr();
  module.add_object("Prediction", py::handle(prediction_type));
  module.attr("Prediction").attr("__doc__") =
      "One prediction: g (p), dg_du (p x k), dg_dx (p x n), new NumPy arrays.";
  module.attr("Prediction").attr("__module__") = "lookahead";
  py::class_<PythonPredictor>(module, "Predictor", kPredictorDoc)
      .def(py::init(&MakePredictor), py::arg("plant"), py::arg("T") = 1.0,
           py::arg("lookahead") = py::none(), py::arg("derivative_method") = "integrator",
           py::arg("finite_difference_step") = py::none(),
           "plant: any Plant (kept alive by the predictor); T: the horizon > 0; lookahead: an\n"
           "IntegratorConfig or a scheme name (default euler, 100 steps, the paper's; a fixed step_size h\n"
           "becomes the step count T / h); derivative_method: integrator, finite-difference or\n"
           "analytic. ValueError naming the bad field: T <= 0, an unknown name, analytic on a\n"
           "plant that is not an LtiPlant, a plant with p != k or k = 0.")
      .def("predict", &Predict, py::arg("t"), py::arg("x"), py::arg("u"),
           py::arg("with_state_jacobian") = true,
           "Prediction(g, dg_du, dg_dx) at (t, x, u): new arrays (copies: the C++ buffers are\n"
           "overwritten by the next call). x and u are read in place when they are contiguous\n"
           "float64 arrays. With with_state_jacobian=False dg_dx is not computed and holds NaN.\n"
           "ValueError naming x or u on a wrong size or a non-finite entry; SolverError when an\n"
           "adaptive lookahead fails. The GIL is released while it runs.")
      .def_property_readonly("T",
                             [](const PythonPredictor& self) { return self.predictor->horizon(); })
      .def_property_readonly("plant", [](const PythonPredictor& self) { return self.plant_object; })
      .def_property_readonly(
          "lookahead_statistics",
          [](const PythonPredictor& self) { return self.predictor->lookahead_statistics(); },
          "The lookahead integrator's counters (a copy; zero for the analytic method).")
      .def(
          "reset_lookahead_statistics",
          [](PythonPredictor& self) { self.predictor->ResetLookaheadStatistics(); },
          "Sets the lookahead integrator's counters to zero.");
}

}  // namespace

py::object PredictionTuple(const Prediction& prediction) {
  return py::handle(prediction_type)(VectorCopy(prediction.g), MatrixCopy(prediction.dg_du),
                                     MatrixCopy(prediction.dg_dx));
}

void BindPrediction(py::module_& module) {
  BindIntegratorConfig(module);
  BindIntegratorStatistics(module);
  BindPredictor(module);
}

}  // namespace lookahead::python
