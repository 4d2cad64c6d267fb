#pragma once
// The [plant] table of a case file: a built-in plant by name with its parameters, or an
// expression plant (states, inputs, parameters, f, h).

#include <memory>
#include <string>

#include "lookahead/systems/memoryless_plant.h"
#include "lookahead/systems/plant.h"
#include "section_reader.h"

namespace lookahead::cases_internal {

/// What [plant] describes: a plant with state, or a memoryless plant y = g(u).
struct PlantSection {
  std::shared_ptr<const Plant> plant;
  std::shared_ptr<const MemorylessPlant> memoryless;
  std::string type;  ///< the [plant] type
};

/// The valid [plant] types.
const std::vector<std::string>& PlantTypes();

/// Reads [plant] (every key checked, unknown ones refused).
/// @throws CaseFileError at the offending key or expression.
PlantSection ReadPlantSection(SectionReader plant);

/// "expression" entries of [plant] and [reference] share this: the ExpressionError of H1's
/// library located at the entry it names (field f, h, states, inputs, parameters or r, its
/// index), with the symbol named. Declared here, used by both sections.
[[noreturn]] void ThrowExpressionErrorAt(const SectionReader& section, const std::string& field,
                                         const TomlNode* field_node, int index,
                                         const std::string& symbol, const std::string& message);

}  // namespace lookahead::cases_internal
