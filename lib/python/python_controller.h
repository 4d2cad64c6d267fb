#pragma once
/// @file
/// What the Python NewtonFlowController holds: the C++ controller with its predictor, the plant
/// and reference it references (kept alive as Python objects), and its settings as a case.

#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead::python {

namespace py = pybind11;

/// A NewtonFlowController and everything it references. `settings` holds plant, reference, T,
/// gain, preview, lookahead and sensitivity (a ClosedLoopCase without the run's settings).
struct PythonController {
  py::object plant_object;  ///< keeps a Python plant's Python half alive
  py::object reference_object;
  ClosedLoopCase settings;
  std::unique_ptr<Predictor> predictor;
  std::unique_ptr<NewtonFlowController> controller;
  /// The C++ controller holds scratch: one caller at a time (try_lock, never a wait, since a
  /// waiting thread would hold the GIL that a Python plant of the running one needs).
  std::mutex busy;
};

/// The controller's settings as given from Python.
struct ControllerArguments {
  std::shared_ptr<Plant> plant;
  std::shared_ptr<Reference> reference;
  double T = 1.0;
  py::handle alpha;      ///< a number or a GainSchedule
  std::string preview;   ///< "t+T" or "t"
  py::handle lookahead;  ///< an IntegratorConfig, a scheme name or None (the paper's)
  std::string sensitivity;
  double min_reciprocal_condition = 1e-12;
  std::optional<double> finite_difference_step;
};

/// Builds predictor and controller. @throws std::invalid_argument (ValueError) naming the bad
/// setting.
std::unique_ptr<PythonController> MakeController(const ControllerArguments& arguments);

/// alpha given as a number (the constant schedule) or a GainSchedule.
/// @throws py::value_error for another type; std::invalid_argument for alpha <= 0.
GainSchedule GainArgument(py::handle alpha);

/// Locks controller.busy or raises RuntimeError naming `what` when another thread uses it.
std::unique_lock<std::mutex> LockForUse(std::mutex& busy, std::string_view what);

}  // namespace lookahead::python
