// The module `lookahead`: the toolkit's C++ objects from Python (pybind11), NumPy arrays in and
// out, the GIL released while C++ runs.
#include "bindings.h"
#include "case_keywords.h"
#include "lookahead/version.h"

namespace {

constexpr const char* kModuleDoc = R"doc(
lookahead: tracking control by lookahead simulation (the Newton-Raphson flow controller of
Wardi, Seatzu, Egerstedt and Buckley), the C++ toolkit from Python.

The controller predicts the output T seconds ahead by simulating the plant with the input held,
g(u) = h(x(t+T)), and steers u' = alpha (dg/du)^{-1} (r(t+T) - g(u)). Plants: the built-in ones
(InvertedPendulumPlant, LtiPlant, make_position_with_drag, ...) or a Python subclass of Plant
(slow, for prototyping). Integrators by name (integrator_names(), IntegratorConfig). Predictor
gives g, dg/du and dg/dx; NewtonFlowController the input rate; simulate() runs a closed loop and
returns NumPy arrays with the tracking metrics; find_case_boundaries and compare_lookaheads are
the analysis calls.

Fig. 5 of the paper (inverted pendulum, T = 0.15, alpha = 20, the paper's settings):

    import math, lookahead
    plant = lookahead.InvertedPendulumPlant(a=1.0, b=0.2)
    target = lookahead.SinusoidReference(offset=math.pi / 6, amplitude=math.pi / 8, omega=1.0)
    run = lookahead.simulate(plant, target, T=0.15, alpha=20, t_final=35, error_window=(5, 35))
    run.metrics.error_integral, run.time, run.outputs[:, 0]

Errors: ValueError (bad arguments, the C++ message naming the argument), SolverError and
SingularJacobianError (numerical failures, with time and flag attributes).
)doc";

}  // namespace

PYBIND11_MODULE(lookahead, module) {
  using namespace lookahead::python;
  module.doc() = kModuleDoc;
  module.attr("__version__") = LOOKAHEAD_VERSION;
  BindErrors(module);
  BindPlants(module);
  BindPrediction(module);
  BindControl(module);
#ifdef LOOKAHEAD_PYTHON_EXPRESSIONS
  BindExpressions(module);
#endif
  BindSimulation(module);
#ifdef LOOKAHEAD_PYTHON_NMPC
  BindNmpc(module);
#endif
  BindAnalysis(module);
  BindCaseSettings(module);
#ifdef LOOKAHEAD_PYTHON_CASES
  BindCases(module);
#endif
}
