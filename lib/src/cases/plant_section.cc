#include "plant_section.h"

#include <limits>

#include "lookahead/core/validation.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "lookahead/systems/unicycle_point_ahead_plant.h"
#ifdef LOOKAHEAD_CASES_WITH_EXPRESSIONS
#include "lookahead/expression/expression_plant.h"
#endif

namespace lookahead::cases_internal {
namespace {

// The keys of each type (for the "unknown key" message).
std::vector<std::string> PlantKeysOf(const std::string& type) {
  if (type == "lti") return {"type", "name", "A", "B", "C", "d"};
  if (type == "position") return {"type", "a", "ramp_slope"};
  if (type == "inverted-pendulum") return {"type", "a", "b"};
  if (type == "unicycle-point-ahead") return {"type", "lookahead_distance", "speed_limit"};
  if (type == "single-integrator") return {"type", "dimension"};
  if (type == "memoryless-cubic" || type == "memoryless-tanh") return {"type", "c"};
  if (type == "expression") return {"type", "name", "states", "inputs", "parameters", "f", "h",
                                    "evaluator"};
  return {"type"};
}

std::shared_ptr<const Plant> ReadLti(SectionReader& plant) {
  const Matrix A = plant.MatrixOf("A");
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n) {
    plant.FailAt("A", "wrong dimension: " + std::to_string(A.rows()) + " x " +
                          std::to_string(A.cols()) + "; A must be square (n x n)");
  }
  const Matrix B = plant.MatrixOf("B", n);
  const Matrix C = plant.MatrixOf("C", -1, n);
  const Vector d = plant.OptionalVector("d", n).value_or(Vector::Zero(n));
  const std::string name = plant.OptionalString("name").value_or("lti");
  return std::make_shared<LtiPlant>(A, B, C, d, name);
}

std::shared_ptr<const MemorylessPlant> ReadMemoryless(SectionReader& plant,
                                                      const std::string& type) {
  auto positive = [&](double fallback) {
    const double c = plant.Number("c", fallback);
    if (!(c > 0.0)) plant.FailAt("c", FormatNumber(c) + " must be > 0 (dg/du must not vanish)");
    return c;
  };
  if (type == "memoryless-cubic") {
    return std::make_shared<FunctionMemorylessPlant>(MakeCubicMemorylessPlant(positive(1.0)));
  }
  if (type == "memoryless-tanh") {
    return std::make_shared<FunctionMemorylessPlant>(MakeTanhMemorylessPlant(positive(0.5)));
  }
  return std::make_shared<FunctionMemorylessPlant>(MakeCoupledMemorylessPlant());
}

std::shared_ptr<const Plant> ReadUnicycle(SectionReader& plant) {
  const double distance = plant.Number("lookahead_distance", 0.03);
  if (!(distance > 0.0)) plant.FailAt("lookahead_distance", "must be > 0");
  const double limit = plant.Number("speed_limit", std::numeric_limits<double>::infinity());
  if (!(limit > 0.0)) plant.FailAt("speed_limit", "must be > 0");
  return std::make_shared<UnicyclePointAheadPlant>(distance, limit);
}

#ifdef LOOKAHEAD_CASES_WITH_EXPRESSIONS
std::shared_ptr<const Plant> ReadExpressionPlant(SectionReader& plant) {
  ExpressionPlantSpec spec;
  spec.name = plant.OptionalString("name").value_or("expression");
  spec.states = plant.Strings("states");
  spec.inputs = plant.Strings("inputs");
  spec.f = plant.Strings("f");
  spec.h = plant.Strings("h");
  spec.evaluator = plant.OptionalString("evaluator").value_or("tape");
  const TomlNode* parameters_node = nullptr;
  if (std::optional<SectionReader> parameters = plant.OptionalTable("parameters")) {
    parameters_node = plant.Find("parameters");
    for (const TomlNode::Member& member : parameters_node->members) {
      spec.parameters.emplace_back(member.key, parameters->Number(member.key));
    }
  }
  try {
    return MakeExpressionPlant(spec);
  } catch (const ExpressionError& error) {
    const TomlNode* field = error.field() == "parameters" ? parameters_node
                                                          : plant.Find(error.field());
    ThrowExpressionErrorAt(plant, error.field(), field, error.index(), error.symbol(),
                           error.what());
  }
}
#endif

std::shared_ptr<const Plant> ReadPlantWithState(SectionReader& plant, const std::string& type) {
  if (type == "lti") return ReadLti(plant);
  if (type == "position") {
    const double a = plant.Number("a");
    return std::make_shared<LtiPlant>(MakePositionWithDrag(a, plant.Number("ramp_slope", 0.0)));
  }
  if (type == "inverted-pendulum") {
    const double a = plant.Number("a", 1.0);
    return std::make_shared<InvertedPendulumPlant>(a, plant.Number("b", 0.2));
  }
  if (type == "unicycle-point-ahead") return ReadUnicycle(plant);
  if (type == "single-integrator") {
    return std::make_shared<LtiPlant>(
        MakeSingleIntegrator(plant.OptionalInteger("dimension", 1, 1000).value_or(1)));
  }
#ifdef LOOKAHEAD_CASES_WITH_EXPRESSIONS
  return ReadExpressionPlant(plant);
#else
  plant.FailAt("type", "expression plants are not built in this toolkit (the target "
                       "lookahead_expression needs GiNaC and muParser: apt-get install "
                       "libginac-dev libmuparser-dev, then configure again)");
#endif
}

}  // namespace

const std::vector<std::string>& PlantTypes() {
  static const std::vector<std::string> kTypes = {
      "lti",  "position", "inverted-pendulum", "unicycle-point-ahead", "single-integrator",
      "memoryless-cubic", "memoryless-tanh", "memoryless-coupled", "expression"};
  return kTypes;
}

PlantSection ReadPlantSection(SectionReader plant) {
  PlantSection section;
  section.type = plant.Choice("type", PlantTypes());
  if (section.type.rfind("memoryless-", 0) == 0) {
    section.memoryless = ReadMemoryless(plant, section.type);
  } else {
    section.plant = ReadPlantWithState(plant, section.type);
  }
  plant.Finish(PlantKeysOf(section.type));
  return section;
}

void ThrowExpressionErrorAt(const SectionReader& section, const std::string& field,
                            const TomlNode* field_node, int index, const std::string& symbol,
                            const std::string& message) {
  std::string key = field;
  const TomlNode* node = field_node;
  if (node && index >= 0) {
    if (node->kind == TomlNode::Kind::kArray && index < static_cast<int>(node->items.size())) {
      key += "[" + std::to_string(index) + "]";
      node = &node->items[static_cast<std::size_t>(index)];
    } else if (node->kind == TomlNode::Kind::kTable &&
               index < static_cast<int>(node->members.size())) {
      const TomlNode::Member& member = node->members[static_cast<std::size_t>(index)];
      key += "." + member.key;
      node = &member.value;
    }
  }
  std::string text = message;
  if (!symbol.empty() && text.find(symbol) == std::string::npos) {
    text += " (symbol \"" + symbol + "\")";
  }
  if (node) section.Fail(*node, key, text);
  section.FailAt(field, text);
}

}  // namespace lookahead::cases_internal
