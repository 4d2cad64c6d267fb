#pragma once
/// @file
/// The parts of the module `lookahead`, one per area of the library, each adding its classes and
/// functions to the module (module.cc calls them in this order: later parts use earlier types).

#include <pybind11/pybind11.h>

#include "lookahead/prediction/predictor.h"

namespace lookahead {
struct ClosedLoopCaseRun;
struct CaseFile;
}  // namespace lookahead

namespace lookahead::python {

namespace py = pybind11;

/// SolverError and SingularJacobianError as Python exceptions with their attributes.
void BindErrors(py::module_& module);
/// Plant (subclassable in Python), the built-in plants and LtiPlant.
void BindPlants(py::module_& module);
/// IntegratorConfig, IntegratorStatistics, integrator_names, Prediction and Predictor.
void BindPrediction(py::module_& module);
/// References, GainSchedule and NewtonFlowController.
void BindControl(py::module_& module);
/// simulate() and its result.
void BindSimulation(py::module_& module);
/// The stability boundary of a case and the lookahead comparison.
void BindAnalysis(py::module_& module);
/// ExpressionPlant, ExpressionReference and ExpressionError (built with lookahead::expression).
void BindExpressions(py::module_& module);
/// load_case, run_case, Case and CaseFileError (built with lookahead::cases).
void BindCases(py::module_& module);

/// NmpcController and NmpcRun (built with lookahead::nmpc).
void BindNmpc(py::module_& module);
/// Runs a case file of controller.kind = "nmpc" (RunNmpcCase) into a lookahead.NmpcRun, the GIL
/// released while it runs. BindNmpc and BindSimulation must have run.
py::object RunNmpcCaseObject(const CaseFile& file, py::object plant_object,
                             py::object reference_object);

/// lookahead.Prediction(g, dg_du, dg_dx), a named tuple of new arrays (copies). BindPrediction
/// must have run.
py::object PredictionTuple(const Prediction& prediction);

/// A lookahead.SimulationResult owning `run`, keeping plant and reference (the Python objects of
/// run.spec's) alive. BindSimulation must have run.
py::object WrapSimulationRun(ClosedLoopCaseRun&& run, py::object plant_object,
                             py::object reference_object);

}  // namespace lookahead::python
