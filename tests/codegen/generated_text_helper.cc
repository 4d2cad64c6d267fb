// generated_text_helper [perturb]: prints the generated C of the quadrotor figure-eight
// controller (a built-in plant through its expression form) and of the controller of an
// unshipped expression plant with an expression reference, for the test that compares the text
// of two processes (GeneratedControllerTest.TheGeneratedTextIsTheSameInEveryProcess).
// With "perturb", an unrelated expression plant is built first, so GiNaC's symbol serials and
// the heap differ from a run without it.
#include <cstdio>
#include <string>

#include "lookahead/codegen/controller_c_source.h"
#include "lookahead/expression/expression_plant.h"
#include "lookahead/expression/expression_reference.h"
#include "lookahead/simulation/quadrotor_path_case.h"

int main(int argc, char** argv) {
  using namespace lookahead;
  if (argc > 1 && std::string(argv[1]) == "perturb") {
    ExpressionPlantSpec other;
    other.states = {"a", "b", "c"};
    other.inputs = {"w"};
    other.f = {"b*c + sin(a)", "w - a*b", "cos(c)*w"};
    other.h = {"a + c"};
    const ExpressionPlant plant(other);
    std::printf("/* perturbed by a plant of %d states */\n", plant.state_dimension());
  }
  QuadrotorPathSettings settings;
  settings.path = QuadrotorPath::kFigureEight;
  const GeneratedController quadrotor = GenerateController(QuadrotorPathCase(settings), {});
  for (const GeneratedFile& file : quadrotor.files) {
    std::printf("=== %s\n%s", file.name.c_str(), file.text.c_str());
  }
  ExpressionPlantSpec spec;
  spec.states = {"theta", "omega", "z"};
  spec.inputs = {"u1", "u2"};
  spec.parameters = {{"k", 0.7}, {"c", 1.3}};
  spec.f = {"omega", "-k*sin(theta)*cos(theta) + c*(u1 - z)*(omega + u2)",
            "exp(-z)*(theta - omega)^2 + u2*u1/(1 + theta^2)"};
  spec.h = {"theta*cos(z) - omega", "z"};
  ClosedLoopCase own;
  own.label = "an unshipped plant with an expression reference";
  own.plant = std::make_shared<ExpressionPlant>(spec);
  ExpressionReferenceSpec reference;
  reference.r = {"a + 0.2*sin(w*t)*cos(t) - t/(1 + t^2)", "0.5*(t - a)^2/(2 + t)"};
  reference.parameters = {{"a", 0.4}, {"w", 1.7}};
  own.reference = std::make_shared<ExpressionReference>(reference);
  own.predictor.horizon = 0.2;
  own.simulation.t_final = 1.0;
  own.simulation.sample_period = 0.01;
  own.simulation.output_step = 0.01;
  own.x0 = Vector::Zero(3);
  own.u0 = Vector::Zero(2);
  for (const GeneratedFile& file : GenerateController(own, {}).files) {
    std::printf("=== %s\n%s", file.name.c_str(), file.text.c_str());
  }
  return 0;
}
