// References r(t), the gain schedule alpha(t) and the Newton-Raphson flow controller.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.h"
#include "conversions.h"
#include "lookahead/control/constant_reference.h"
#include "lookahead/control/gain_schedule.h"
#include "lookahead/control/ramp_reference.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/control/sum_reference.h"
#include "lookahead/core/validation.h"
#include "python_controller.h"

namespace lookahead::python {

std::unique_lock<std::mutex> LockForUse(std::mutex& busy, std::string_view what) {
  std::unique_lock<std::mutex> lock(busy, std::try_to_lock);
  if (!lock.owns_lock()) {
    throw std::runtime_error(std::string(what) +
                             " is in use by another thread; give each thread its own");
  }
  return lock;
}

GainSchedule GainArgument(py::handle alpha) {
  if (py::isinstance<GainSchedule>(alpha)) return alpha.cast<GainSchedule>();
  if (py::isinstance<py::str>(alpha) || !PyNumber_Check(alpha.ptr())) {
    throw py::value_error("alpha must be a number or a GainSchedule; got " +
                          std::string(py::str(py::type::handle_of(alpha).attr("__name__"))));
  }
  return GainSchedule(RealArgument(alpha, "alpha"));
}

std::unique_ptr<PythonController> MakeController(const ControllerArguments& arguments) {
  auto result = std::make_unique<PythonController>();
  ClosedLoopCase& settings = result->settings;
  settings.plant = arguments.plant;
  settings.reference = arguments.reference;
  result->plant_object = py::cast(arguments.plant);
  result->reference_object = py::cast(arguments.reference);
  settings.predictor.horizon = arguments.T;
  settings.controller.gain = GainArgument(arguments.alpha);
  settings.controller.preview = ParseReferencePreview(arguments.preview);
  settings.predictor.lookahead = IntegratorArgument(arguments.lookahead, "lookahead",
                                          ClosedLoopCase::PaperLookaheadIntegratorConfig());
  settings.predictor.derivative_method =
      DerivativeMethodArgument(arguments.sensitivity, "sensitivity");
  settings.predictor.finite_difference_step = arguments.finite_difference_step;
  settings.controller.min_reciprocal_condition = arguments.min_reciprocal_condition;
  result->predictor = std::make_unique<Predictor>(*settings.plant, settings.predictor);
  result->controller = std::make_unique<NewtonFlowController>(
      *result->predictor, *settings.reference, settings.controller);
  return result;
}

namespace {

void BindReferences(py::module_& module) {
  py::class_<Reference, std::shared_ptr<Reference>>(
      module, "Reference",
      "A reference r: R -> R^k, continuously differentiable, with its derivative in closed form\n"
      "(ConstantReference, RampReference, SinusoidReference, SumReference).")
      .def_property_readonly("dimension", &Reference::dimension, "k.")
      .def(
          "value",
          [](const Reference& self, Real time) {
            const double t = RealArgument(time, "t");
            Vector r(self.dimension());
            self.Value(t, r);
            return r;
          },
          py::arg("t"), "r(t), a new array.")
      .def(
          "derivative",
          [](const Reference& self, Real time) {
            const double t = RealArgument(time, "t");
            Vector r_dot(self.dimension());
            self.Derivative(t, r_dot);
            return r_dot;
          },
          py::arg("t"), "r'(t), a new array.")
      .def("describe", &Reference::Describe, "One line for summaries.")
      .def("__repr__", &Reference::Describe);

  py::class_<ConstantReference, Reference, std::shared_ptr<ConstantReference>>(
      module, "ConstantReference", "r(t) = value, r'(t) = 0.")
      .def(py::init([](py::handle value) {
             return std::make_shared<ConstantReference>(VectorArgument(value, "value").copy());
           }),
           py::arg("value"), "ValueError when value is empty or not finite.");
  py::class_<RampReference, Reference, std::shared_ptr<RampReference>>(
      module, "RampReference", "r(t) = offset + slope t, r'(t) = slope.")
      .def(py::init([](py::handle offset, py::handle slope) {
             return std::make_shared<RampReference>(VectorArgument(offset, "offset").copy(),
                                                    VectorArgument(slope, "slope").copy());
           }),
           py::arg("offset"), py::arg("slope"),
           "ValueError when offset is empty, the sizes differ or an entry is not finite.");
  py::class_<SinusoidReference, Reference, std::shared_ptr<SinusoidReference>>(
      module, "SinusoidReference",
      "r_i(t) = offset_i + amplitude_i sin(omega_i t + phase_i), with its derivative; omega and\n"
      "phase are one number for every component or one per component.")
      .def(
          py::init([](py::handle offset, py::handle amplitude, py::handle omega, py::handle phase) {
            const Vector o = VectorArgument(offset, "offset").copy();
            const Vector a = VectorArgument(amplitude, "amplitude").copy();
            const Vector w = VectorArgument(omega, "omega").copy();
            const Vector p = VectorArgument(phase, "phase").copy();
            if (w.size() == 1 && p.size() == 1) {
              return std::make_shared<SinusoidReference>(o, a, w(0), p(0));
            }
            const Vector omegas = w.size() == 1 ? Vector(Vector::Constant(o.size(), w(0))) : w;
            const Vector phases = p.size() == 1 ? Vector(Vector::Constant(o.size(), p(0))) : p;
            return std::make_shared<SinusoidReference>(o, a, omegas, phases);
          }),
          py::arg("offset"), py::arg("amplitude"), py::arg("omega") = 1.0, py::arg("phase") = 0.0,
          "ValueError when offset is empty, the sizes differ (the vector named) or a value is "
          "not finite.");
  py::class_<SumReference, Reference, std::shared_ptr<SumReference>>(
      module, "SumReference",
      "r = sum of the terms, r' = sum of their derivatives. Holds one scratch vector: not for "
      "two threads at once.")
      .def(py::init([](const std::vector<std::shared_ptr<Reference>>& terms) {
             return std::make_shared<SumReference>(
                 std::vector<std::shared_ptr<const Reference>>(terms.begin(), terms.end()));
           }),
           py::arg("terms"), "ValueError on an empty list or differing dimensions.");
}

void BindGainSchedule(py::module_& module) {
  py::class_<GainSchedule>(
      module, "GainSchedule",
      "The speed-up alpha(t) of the controller (paper Eq. 9, Eq. 15 times alpha): constant, or\n"
      "a linear ramp alpha0 + (alpha - alpha0) t / ramp_time for 0 <= t <= ramp_time, alpha\n"
      "after, that softens the start-up jerk. Wherever alpha is asked for, a number means the\n"
      "constant schedule.")
      .def(py::init([](Real alpha) { return GainSchedule(RealArgument(alpha, "alpha")); }),
           py::arg("alpha") = 1.0, "The constant alpha > 0 (ValueError).")
      .def_static(
          "ramp",
          [](Real alpha0, Real alpha, Real ramp_time) {
            return GainSchedule::Ramp(RealArgument(alpha0, "alpha0"), RealArgument(alpha, "alpha"),
                                      RealArgument(ramp_time, "ramp_time"));
          },
          py::arg("alpha0"), py::arg("alpha"),
                  py::arg("ramp_time"),
                  "The ramp from alpha0 at t = 0 to alpha at t = ramp_time (all > 0).")
      .def(
          "value",
          [](const GainSchedule& self, Real t) { return self.Value(RealArgument(t, "t")); },
          py::arg("t"), "alpha(t).")
      .def_property_readonly("is_constant", &GainSchedule::is_constant)
      .def_property_readonly("final_alpha", &GainSchedule::final_alpha)
      .def_property_readonly("initial_alpha", &GainSchedule::initial_alpha)
      .def_property_readonly("ramp_time", &GainSchedule::ramp_time)
      .def("__repr__", &GainSchedule::Describe);
}

constexpr const char* kControllerDoc = R"doc(
The Newton-Raphson flow controller of paper Eq. 15 with the speed-up alpha:
u' = alpha(t) (dg/du)^{-1} (r(t + T) - g(u)), with r(t) in place of r(t + T) for preview "t".
k = 1 divides by dg/du; k > 1 solves with a partial-pivot LU. Before solving, the reciprocal
condition number of dg/du is estimated and a value below min_reciprocal_condition, zero or not
finite raises SingularJacobianError with the time and the estimate.

It owns its Predictor (T, lookahead, sensitivity) and keeps plant and reference alive. Holds
scratch: one thread at a time (another thread's call raises RuntimeError); simulate(controller)
runs the closed loop with it.
)doc";

py::array InputRate(PythonController& self, Real time, py::handle x, py::handle u) {
  const double t = RealArgument(time, "t");
  const VectorArgument state(x, "x"), input(u, "u");
  RequireVector("NewtonFlowController.input_rate", "x", state,
                self.settings.plant->state_dimension());
  RequireVector("NewtonFlowController.input_rate", "u", input,
                self.settings.plant->input_dimension());
  const auto lock = LockForUse(self.busy, "this NewtonFlowController");
  Vector u_dot(input.size());
  {
    py::gil_scoped_release release;
    self.controller->InputRate(t, state.view(), input.view(), u_dot);
  }
  return VectorCopy(u_dot);
}

void BindController(py::module_& module) {
  py::class_<PythonController>(module, "NewtonFlowController", kControllerDoc)
      .def(py::init([](std::shared_ptr<Plant> plant, std::shared_ptr<Reference> reference, Real T,
                       py::object alpha, std::string preview, py::object lookahead,
                       std::string sensitivity, Real min_reciprocal_condition,
                       std::optional<Real> finite_difference_step) {
             return MakeController(
                 {std::move(plant), std::move(reference), RealArgument(T, "T"), alpha,
                  std::move(preview), lookahead, std::move(sensitivity),
                  RealArgument(min_reciprocal_condition, "min_reciprocal_condition"),
                  OptionalRealArgument(finite_difference_step, "finite_difference_step")});
           }),
           py::arg("plant"), py::arg("reference"), py::arg("T") = 1.0, py::arg("alpha") = 1.0,
           py::arg("preview") = "t+T", py::arg("lookahead") = py::none(),
           py::arg("sensitivity") = "integrator", py::arg("min_reciprocal_condition") = 1e-12,
           py::arg("finite_difference_step") = py::none(),
           "plant, reference: kept alive; the reference's dimension must be k. T: the horizon.\n"
           "alpha: a number or a GainSchedule. preview: 't+T' (Eq. 15) or 't'. lookahead: an\n"
           "IntegratorConfig or a scheme name (default the paper's: Euler, 100 steps).\n"
           "sensitivity: integrator, finite-difference or analytic. ValueError naming the bad\n"
           "setting.")
      .def("input_rate", &InputRate, py::arg("t"), py::arg("x"), py::arg("u"),
           "u' at (t, x, u), a new array. SingularJacobianError as described above; a lookahead\n"
           "SolverError has time = t, the loop time of the prediction. The GIL is released.")
      .def(
          "preview_time",
          [](const PythonController& self, Real t) {
            return self.controller->PreviewTime(RealArgument(t, "t"));
          },
          py::arg("t"), "The time at which the reference is read for a prediction at t.")
      .def_property_readonly(
          "last_reciprocal_condition",
          [](const PythonController& self) { return self.controller->last_reciprocal_condition(); },
          "The last prediction's reciprocal condition estimate of dg/du.")
      .def_property_readonly("plant",
                             [](const PythonController& self) { return self.plant_object; })
      .def_property_readonly("reference",
                             [](const PythonController& self) { return self.reference_object; })
      .def_property_readonly(
          "T", [](const PythonController& self) { return self.settings.predictor.horizon; })
      .def_property_readonly(
          "alpha", [](const PythonController& self) { return self.settings.controller.gain; })
      .def_property_readonly("preview",
                             [](const PythonController& self) {
                               return ReferencePreviewName(self.settings.controller.preview);
                             })
      .def_property_readonly(
          "lookahead",
          [](const PythonController& self) { return self.settings.predictor.lookahead; })
      .def_property_readonly("derivative_method", [](const PythonController& self) {
        return self.settings.predictor.derivative_method;
      });
}

}  // namespace

void BindControl(py::module_& module) {
  BindReferences(module);
  BindGainSchedule(module);
  BindController(module);
}

}  // namespace lookahead::python
