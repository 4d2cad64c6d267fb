#include "reference_section.h"

#include "lookahead/control/constant_reference.h"
#include "lookahead/control/ramp_reference.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/control/sum_reference.h"
#include "plant_section.h"
#ifdef LOOKAHEAD_CASES_WITH_EXPRESSIONS
#include "lookahead/expression/expression_reference.h"
#endif

namespace lookahead::cases_internal {
namespace {

const std::vector<std::string>& ReferenceTypes() {
  static const std::vector<std::string> kTypes = {"constant", "ramp", "sinusoid", "sum",
                                                  "expression"};
  return kTypes;
}

std::vector<std::string> ReferenceKeysOf(const std::string& type) {
  if (type == "constant") return {"type", "value"};
  if (type == "ramp") return {"type", "offset", "slope"};
  if (type == "sinusoid") return {"type", "offset", "amplitude", "omega", "phase"};
  if (type == "sum") return {"type", "terms"};
  if (type == "expression") return {"type", "r", "parameters"};
  return {"type"};
}

std::shared_ptr<const Reference> ReadSinusoid(SectionReader& reference, int k) {
  Vector offset = reference.VectorOf("offset", k);
  Vector amplitude = reference.NumberOrVector("amplitude", k);
  Vector omega = reference.NumberOrVector("omega", k);
  Vector phase = Vector::Zero(k);
  if (reference.Has("phase")) phase = reference.NumberOrVector("phase", k);
  return std::make_shared<SinusoidReference>(std::move(offset), std::move(amplitude),
                                             std::move(omega), std::move(phase));
}

std::shared_ptr<const Reference> ReadSum(SectionReader& reference, int k) {
  std::vector<std::shared_ptr<const Reference>> terms;
  for (SectionReader& term : reference.Tables("terms")) {
    terms.push_back(ReadReferenceSection(term, k).reference);
  }
  return std::make_shared<SumReference>(std::move(terms));
}

#ifdef LOOKAHEAD_CASES_WITH_EXPRESSIONS
std::shared_ptr<const Reference> ReadExpressionReference(SectionReader& reference, int k) {
  ExpressionReferenceSpec spec;
  spec.r = reference.Strings("r");
  const TomlNode* r_node = reference.Find("r");
  if (static_cast<int>(spec.r.size()) != k) {
    reference.Fail(*r_node, "r", "wrong dimension: " + std::to_string(spec.r.size()) +
                                     " expressions; must be " + std::to_string(k) +
                                     " (the plant's inputs)");
  }
  const TomlNode* parameters_node = nullptr;
  if (std::optional<SectionReader> parameters = reference.OptionalTable("parameters")) {
    parameters_node = reference.Find("parameters");
    for (const TomlNode::Member& member : parameters_node->members) {
      spec.parameters.emplace_back(member.key, parameters->Number(member.key));
    }
  }
  try {
    return MakeExpressionReference(spec);
  } catch (const ExpressionError& error) {
    const TomlNode* field = error.field() == "parameters" ? parameters_node : r_node;
    ThrowExpressionErrorAt(reference, error.field() == "parameters" ? "parameters" : "r", field,
                           error.index(), error.symbol(), error.what());
  }
}
#endif

}  // namespace

ReferenceSection ReadReferenceSection(SectionReader reference, int k) {
  ReferenceSection section;
  const std::string type = reference.Choice("type", ReferenceTypes());
  if (type == "constant") {
    section.constant_value = reference.VectorOf("value", k);
    section.reference = std::make_shared<ConstantReference>(*section.constant_value);
  } else if (type == "ramp") {
    Vector offset = reference.VectorOf("offset", k);
    section.reference = std::make_shared<RampReference>(std::move(offset),
                                                        reference.VectorOf("slope", k));
  } else if (type == "sinusoid") {
    section.reference = ReadSinusoid(reference, k);
  } else if (type == "sum") {
    section.reference = ReadSum(reference, k);
  } else {
#ifdef LOOKAHEAD_CASES_WITH_EXPRESSIONS
    section.reference = ReadExpressionReference(reference, k);
#else
    reference.FailAt("type", "expression references are not built in this toolkit (the target "
                             "lookahead_expression needs GiNaC and muParser)");
#endif
  }
  reference.Finish(ReferenceKeysOf(type));
  return section;
}

}  // namespace lookahead::cases_internal
