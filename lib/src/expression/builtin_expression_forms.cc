#include "lookahead/expression/builtin_expression_forms.h"

#include <cmath>
#include <string>

#include "lookahead/core/validation.h"

namespace lookahead {

namespace {

std::string FormIndexed(const std::string& stem, Eigen::Index i) { return stem + std::to_string(i + 1); }

std::string FormEntry(const std::string& matrix, Eigen::Index i, Eigen::Index j) {
  return matrix + "_" + std::to_string(i + 1) + "_" + std::to_string(j + 1);
}

// Appends "+ M_i_j*v_j" for each non-zero entry of row i of M (its parameters to spec).
void AppendFormTerms(const Matrix& m, Eigen::Index i, const std::string& matrix,
                 const std::string& variable, ExpressionPlantSpec& spec, std::string& sum) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    if (m(i, j) == 0.0) continue;
    spec.parameters.emplace_back(FormEntry(matrix, i, j), m(i, j));
    sum += (sum.empty() ? "" : " + ") + FormEntry(matrix, i, j) + "*" + FormIndexed(variable, j);
  }
}

}  // namespace

ExpressionPlantSpec LtiExpressionForm(const LtiPlant& plant) {
  ExpressionPlantSpec spec;
  spec.name = plant.name();
  for (Eigen::Index i = 0; i < plant.A().rows(); ++i) spec.states.push_back(FormIndexed("x", i));
  for (Eigen::Index j = 0; j < plant.B().cols(); ++j) spec.inputs.push_back(FormIndexed("u", j));
  for (Eigen::Index i = 0; i < plant.A().rows(); ++i) {
    std::string sum;
    AppendFormTerms(plant.A(), i, "A", "x", spec, sum);
    AppendFormTerms(plant.B(), i, "B", "u", spec, sum);
    if (plant.d()(i) != 0.0) {
      spec.parameters.emplace_back(FormIndexed("d_", i), plant.d()(i));
      sum += (sum.empty() ? "" : " + ") + FormIndexed("d_", i);
    }
    spec.f.push_back(sum.empty() ? "0" : sum);
  }
  for (Eigen::Index i = 0; i < plant.C().rows(); ++i) {
    std::string sum;
    AppendFormTerms(plant.C(), i, "C", "x", spec, sum);
    spec.h.push_back(sum.empty() ? "0" : sum);
  }
  return spec;
}

ExpressionPlantSpec InvertedPendulumExpressionForm(const InvertedPendulumPlant& plant) {
  ExpressionPlantSpec spec;
  spec.name = plant.name();
  spec.states = {"x1", "x2"};
  spec.inputs = {"u"};
  spec.parameters = {{"a", plant.a()}, {"b", plant.b()}};
  spec.f = {"x2", "a*sin(x1) - b*x2 + u"};
  spec.h = {"x1"};
  return spec;
}

ExpressionPlantSpec QuadrotorExpressionForm(const QuadrotorPlant& plant) {
  ExpressionPlantSpec spec;
  spec.name = plant.name();
  spec.states = {"px", "py", "pz", "vx", "vy", "vz", "roll", "pitch", "yaw"};
  spec.inputs = {"F", "p", "q", "r"};
  spec.parameters = {{"m", plant.mass()}, {"g", plant.gravity()}, {"d", plant.drag()}};
  // v' = (F / m) R e3 - g e3 - d v; eta' = W(roll, pitch) omega. tan(pitch) written as
  // sin(pitch)/cos(pitch), as QuadrotorPlant computes it: no tan call beside the sincos.
  const std::string turn = "(sin(roll)*q + cos(roll)*r)";
  spec.f = {"vx",
            "vy",
            "vz",
            "F/m*(cos(yaw)*sin(pitch)*cos(roll) + sin(yaw)*sin(roll)) - d*vx",
            "F/m*(sin(yaw)*sin(pitch)*cos(roll) - cos(yaw)*sin(roll)) - d*vy",
            "F/m*cos(pitch)*cos(roll) - g - d*vz",
            "p + " + turn + "*(sin(pitch)/cos(pitch))",
            "cos(roll)*q - sin(roll)*r",
            turn + "/cos(pitch)"};
  spec.h = {"px", "py", "pz", "yaw"};
  return spec;
}

ExpressionPlantSpec UnicyclePointAheadExpressionForm(const UnicyclePointAheadPlant& plant) {
  if (std::isfinite(plant.speed_limit())) {
    ThrowInvalidArgument("unicycle-point-ahead expression form", "speed_limit",
                         FormatNumber(plant.speed_limit()),
                         "infinite (the clipped speed is not smooth: no exact expression form)");
  }
  ExpressionPlantSpec spec;
  spec.name = plant.name();
  spec.states = {"px", "py", "theta"};
  spec.inputs = {"ux", "uy"};
  spec.parameters = {{"l", plant.lookahead_distance()}};
  const std::string speed = "(cos(theta)*ux + sin(theta)*uy)";
  spec.f = {speed + "*cos(theta)", speed + "*sin(theta)", "(-sin(theta)*ux + cos(theta)*uy)/l"};
  spec.h = {"px + l*cos(theta)", "py + l*sin(theta)"};
  return spec;
}

std::optional<ExpressionPlantSpec> BuiltinExpressionForm(const Plant& plant) {
  if (const auto* lti = dynamic_cast<const LtiPlant*>(&plant)) return LtiExpressionForm(*lti);
  if (const auto* pendulum = dynamic_cast<const InvertedPendulumPlant*>(&plant)) {
    return InvertedPendulumExpressionForm(*pendulum);
  }
  if (const auto* quadrotor = dynamic_cast<const QuadrotorPlant*>(&plant)) {
    return QuadrotorExpressionForm(*quadrotor);
  }
  if (const auto* unicycle = dynamic_cast<const UnicyclePointAheadPlant*>(&plant)) {
    return UnicyclePointAheadExpressionForm(*unicycle);
  }
  return std::nullopt;
}

}  // namespace lookahead
