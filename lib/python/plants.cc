// Plant (subclassable from Python), the built-in plants and LtiPlant.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "bindings.h"
#include "conversions.h"
#include "lookahead/core/validation.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "lookahead/systems/unicycle_point_ahead_plant.h"
#include "python_plant.h"

namespace lookahead::python {

namespace {

constexpr const char* kPlantDoc = R"doc(
A plant of the method: x' = f(x, u), y = h(x) (paper Eqs. 11-12), x in R^n, u in R^k, y in R^p
(p = k for the controller, which inverts the square Jacobian dg/du).

The built-in plants (InvertedPendulumPlant, LtiPlant, UnicyclePointAheadPlant, the make_*
functions) are C++ objects. Subclass Plant to write one in Python, for prototyping:

    class Pendulum(lookahead.Plant):
        def __init__(self):
            super().__init__(state_dimension=2, input_dimension=1, name="py-pendulum")
        def f(self, t, x, u):
            return [x[1], math.sin(x[0]) - 0.2 * x[1] + u[0]]
        def h(self, x):
            return [x[0]]
        def jacobians(self, t, x, u):            # optional: else central differences
            return [[0, 1], [math.cos(x[0]), -0.2]], [[0], [1]]
        def output_jacobian(self, x):            # optional: else central differences
            return [[1, 0]]

f(t, x, u) returns n values, h(x) p values, jacobians(t, x, u) the pair (df/dx n x n,
df/du n x k), output_jacobian(x) dh/dx (p x n); a wrong shape raises ValueError naming the
method. x and u arrive as new NumPy arrays (copies of the integrator's scratch). Each call takes
the GIL, so such a plant works inside simulate() and the analyses (which release it), but it is
slow: one Python call per right-hand side, microseconds each, against nanoseconds for a C++
plant (lib/python/README.md gives the cost per lookahead).

The methods f, h, jacobians and output_jacobian can be called on every plant (they call the C++
plant for the built-in ones) and return new arrays.
)doc";

// A plant's f, h and Jacobians evaluated from Python, arguments checked by name.
void BindPlantEvaluation(py::class_<Plant, PythonPlant, std::shared_ptr<Plant>>& plant) {
  plant.def(
      "f",
      [](const Plant& self, Real time, py::handle x, py::handle u) {
        const double t = RealArgument(time, "t");
        const VectorArgument state(x, "x"), input(u, "u");
        RequireVector("Plant.f", "x", state, self.state_dimension());
        RequireVector("Plant.f", "u", input, self.input_dimension());
        Vector xdot(self.state_dimension());
        self.Dynamics(t, state.view(), input.view(), xdot);
        return xdot;
      },
      py::arg("t"), py::arg("x"), py::arg("u"), "The state derivative f(t, x, u) (n values, a new array).");
  plant.def(
      "h",
      [](const Plant& self, py::handle x) {
        const VectorArgument state(x, "x");
        RequireVector("Plant.h", "x", state, self.state_dimension());
        Vector y(self.output_dimension());
        self.Output(state.view(), y);
        return y;
      },
      py::arg("x"), "The output h(x) (p values, a new array).");
  plant.def(
      "jacobians",
      [](const Plant& self, Real time, py::handle x, py::handle u) {
        const double t = RealArgument(time, "t");
        const VectorArgument state(x, "x"), input(u, "u");
        RequireVector("Plant.jacobians", "x", state, self.state_dimension());
        RequireVector("Plant.jacobians", "u", input, self.input_dimension());
        Matrix dfdx(self.state_dimension(), self.state_dimension());
        Matrix dfdu(self.state_dimension(), self.input_dimension());
        self.DynamicsJacobians(t, state.view(), input.view(), dfdx, dfdu);
        return py::make_tuple(dfdx, dfdu);
      },
      py::arg("t"), py::arg("x"), py::arg("u"),
      "(df/dx (n x n), df/du (n x k)) at (t, x, u): exact when has_analytic_jacobians, else "
      "central differences with step cbrt(eps) max(1, |z_j|).");
  plant.def(
      "output_jacobian",
      [](const Plant& self, py::handle x) {
        const VectorArgument state(x, "x");
        RequireVector("Plant.output_jacobian", "x", state, self.state_dimension());
        Matrix dhdx(self.output_dimension(), self.state_dimension());
        self.OutputJacobian(state.view(), dhdx);
        return dhdx;
      },
      py::arg("x"),
      "dh/dx (p x n) at x: exact when has_analytic_output_jacobian, else central "
      "differences.");
}

void BindPlantBase(py::module_& module) {
  py::class_<Plant, PythonPlant, std::shared_ptr<Plant>> plant(module, "Plant", kPlantDoc);
  plant.def(py::init([](Integer n, Integer k, std::optional<Integer> p, std::string name) {
              return new PythonPlant(IntArgument(n, "state_dimension"),
                                     IntArgument(k, "input_dimension"),
                                     OptionalIntArgument(p, "output_dimension"), std::move(name));
            }),
            py::arg("state_dimension"),
            py::arg("input_dimension"), py::arg("output_dimension") = py::none(),
            py::arg("name") = "python-plant",
            "A Python plant with n = state_dimension, k = input_dimension and p = "
            "output_dimension (default k). Raises ValueError when n < 1, k < 0 or p < 0.");
  plant.def_property_readonly("name", &Plant::name, "A short name for summaries.");
  plant.def_property_readonly("state_dimension", &Plant::state_dimension, "n.");
  plant.def_property_readonly("input_dimension", &Plant::input_dimension, "k.");
  plant.def_property_readonly("output_dimension", &Plant::output_dimension, "p.");
  plant.def_property_readonly("has_analytic_jacobians", &Plant::has_analytic_jacobians,
                              "True when jacobians() is exact (not central differences).");
  plant.def_property_readonly("has_analytic_output_jacobian", &Plant::has_analytic_output_jacobian,
                              "True when output_jacobian() is exact.");
  plant.def("__repr__", [](const Plant& self) {
    return "<lookahead plant '" + self.name() + "' n=" + std::to_string(self.state_dimension()) +
           " k=" + std::to_string(self.input_dimension()) + ">";
  });
  BindPlantEvaluation(plant);
}

void BindLtiPlant(py::module_& module) {
  py::class_<LtiPlant, Plant, std::shared_ptr<LtiPlant>>(
      module, "LtiPlant",
      "Linear time-invariant plant with a constant offset: x' = A x + B u + d, y = C x (paper\n"
      "Eq. 16; d carries the ramp term of the position example, Eq. 26). A is n x n, B n x k,\n"
      "C p x n, d size n (zero by default). Analytic Jacobians; the 'analytic' derivative\n"
      "method (LTI closed form) is available for it.")
      .def(py::init([](py::handle A, py::handle B, py::handle C, py::handle d, std::string name) {
             Matrix a = MatrixArgument(A, "A"), b = MatrixArgument(B, "B");
             Matrix c = MatrixArgument(C, "C");
             Vector offset = d.is_none() ? Vector::Zero(a.rows()) : VectorArgument(d, "d").copy();
             return std::make_shared<LtiPlant>(std::move(a), std::move(b), std::move(c),
                                               std::move(offset), std::move(name));
           }),
           py::arg("A"), py::arg("B"), py::arg("C"), py::arg("d") = py::none(),
           py::arg("name") = "lti",
           "The matrices are copied into the plant (NumPy arrays in any layout or lists). "
           "Raises ValueError naming A, B, C or d on inconsistent shapes or non-finite entries.")
      .def_property_readonly("A", &LtiPlant::A, py::return_value_policy::reference_internal,
                             "A (n x n), a read-only view of the plant's copy.")
      .def_property_readonly("B", &LtiPlant::B, py::return_value_policy::reference_internal,
                             "B (n x k), a read-only view.")
      .def_property_readonly("C", &LtiPlant::C, py::return_value_policy::reference_internal,
                             "C (p x n), a read-only view.")
      .def_property_readonly("d", &LtiPlant::d, py::return_value_policy::reference_internal,
                             "d (n), a read-only view.");

  module.def(
      "make_position_with_drag",
      [](Real a, Real ramp_slope) {
        return std::make_shared<LtiPlant>(
            MakePositionWithDrag(RealArgument(a, "a"), RealArgument(ramp_slope, "ramp_slope")));
      },
      py::arg("a"), py::arg("ramp_slope") = 0.0,
      "Position control with drag in the paper's ramp coordinates (Eq. 26): x1' = x2 - r,\n"
      "x2' = a x2 + u, y = x1 = position - r t, r = ramp_slope (0: the untransformed plant\n"
      "y' = v, v' = a v + u with y = position). An LtiPlant. ValueError when a or ramp_slope\n"
      "is not finite.");
  module.def(
      "make_single_integrator",
      [](Integer dimension) {
        return std::make_shared<LtiPlant>(MakeSingleIntegrator(IntArgument(dimension, "dimension")));
      },
      py::arg("dimension"),
      "Single integrator p' = u, y = p in R^dimension (the platoon's point-ahead model, Eq. 33).\n"
      "An LtiPlant. ValueError when dimension < 1.");
  module.def(
      "make_random_stable_lti",
      [](Integer n, Integer k, Integer seed) {
        return std::make_shared<LtiPlant>(MakeRandomStableLti(
            IntArgument(n, "n"), IntArgument(k, "k"),
            static_cast<unsigned>(
                IntegerArgument(seed.value, "seed", 0, std::numeric_limits<unsigned>::max()))));
      },
      py::arg("n"), py::arg("k"), py::arg("seed"),
      "A seeded random stable LtiPlant: A = Q D Q^T (Q orthogonal, D real block-diagonal) with\n"
      "eigenvalues' real parts in [-3, -0.5], B and C with standard normal entries. ValueError\n"
      "when n < 1 or k < 1 or k > n.");
}

void BindNonlinearPlants(py::module_& module) {
  py::class_<InvertedPendulumPlant, Plant, std::shared_ptr<InvertedPendulumPlant>>(
      module, "InvertedPendulumPlant",
      "Inverted pendulum of paper Sec. III.B: x1' = x2, x2' = a sin(x1) - b x2 + u, y = x1.\n"
      "x1 is the angle from the upper equilibrium, x2 the angular velocity (paper: a = 1,\n"
      "b = 0.2). Analytic Jacobians; a compiled fixed-size plant (the Euler and RK4 lookaheads\n"
      "run without a virtual call per stage).")
      .def(py::init([](Real a, Real b) {
             return std::make_shared<InvertedPendulumPlant>(RealArgument(a, "a"),
                                                            RealArgument(b, "b"));
           }),
           py::arg("a") = 1.0, py::arg("b") = 0.2,
           "ValueError when a or b is not finite.")
      .def_property_readonly("a", &InvertedPendulumPlant::a)
      .def_property_readonly("b", &InvertedPendulumPlant::b);

  py::class_<UnicyclePointAheadPlant, Plant, std::shared_ptr<UnicyclePointAheadPlant>>(
      module, "UnicyclePointAheadPlant",
      "A unicycle robot steered through a point ahead of it (platoon, paper Sec. III.C, Eq. 33).\n"
      "State (px, py, theta); input u = (ux, uy), the commanded velocity of the point\n"
      "p = (px + l cos theta, py + l sin theta) a distance l ahead; output y = p. With a speed\n"
      "limit, v is clipped to [-v_max, v_max].")
      .def(py::init([](Real distance, Real speed_limit) {
             return std::make_shared<UnicyclePointAheadPlant>(
                 RealArgument(distance, "lookahead_distance"),
                 RealArgument(speed_limit, "speed_limit"));
           }),
           py::arg("lookahead_distance") = 0.03,
           py::arg("speed_limit") = std::numeric_limits<double>::infinity(),
           "l > 0 in metres (0.03 in the paper), v_max > 0 in m/s or inf. ValueError otherwise.")
      .def_property_readonly("lookahead_distance", &UnicyclePointAheadPlant::lookahead_distance)
      .def_property_readonly("speed_limit", &UnicyclePointAheadPlant::speed_limit);
}

}  // namespace

void BindPlants(py::module_& module) {
  BindPlantBase(module);
  BindLtiPlant(module);
  BindNonlinearPlants(module);
}

}  // namespace lookahead::python
