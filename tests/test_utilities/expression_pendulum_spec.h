#pragma once
/// @file
/// The pendulum of paper Sec. III.B as text, for the expression-plant tests: x1' = x2,
/// x2' = a sin(x1) - b x2 + u, y = x1 (InvertedPendulumPlant(a, b) written as an expression plant).

#include <string>

#include "lookahead/expression/expression_plant.h"

namespace lookahead::test {

inline ExpressionPlantSpec PendulumSpec(double a, double b, const std::string& evaluator = "tape") {
  ExpressionPlantSpec spec;
  spec.evaluator = evaluator;
  spec.name = "expression-pendulum";
  spec.states = {"x1", "x2"};
  spec.inputs = {"u1"};
  spec.parameters = {{"a", a}, {"b", b}};
  spec.f = {"x2", "a*sin(x1) - b*x2 + u1"};
  spec.h = {"x1"};
  return spec;
}

}  // namespace lookahead::test
