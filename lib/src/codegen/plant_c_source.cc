#include "lookahead/codegen/plant_c_source.h"

#include <stdexcept>

#include "../expression/plant_tape.h"
#include "../expression/tape_c_source.h"

namespace lookahead {
namespace {

bool IsCIdentifier(const std::string& text) {
  if (text.empty() || text.size() > 64) return false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    if (!letter && !(i > 0 && c >= '0' && c <= '9')) return false;
  }
  return true;
}

}  // namespace

PlantCSource EmitPlantC(const ExpressionPlant& plant, const PlantCOptions& options) {
  if (!IsCIdentifier(options.prefix)) {
    throw std::invalid_argument("EmitPlantC: prefix '" + options.prefix +
                                "' is not a C identifier ([A-Za-z_][A-Za-z0-9_]*, at most 64 "
                                "characters)");
  }
  expression_internal::TapeCOptions tape_options;
  tape_options.prefix = options.prefix;
  tape_options.single_precision = options.scalar == CScalarType::kFloat;
  tape_options.row_major = options.layout == CMatrixLayout::kRowMajor;
  tape_options.n = plant.state_dimension();
  tape_options.k = plant.input_dimension();
  tape_options.p = plant.output_dimension();
  const expression_internal::TapeCSource source =
      expression_internal::EmitTapeC(expression_internal::PlantTape(plant), tape_options);
  return {source.declarations, source.definitions};
}

}  // namespace lookahead
