#pragma once
// Private to lookahead_codegen: a double as an exact C literal of the generated scalar type.

#include <string>

#include "lookahead/codegen/plant_c_source.h"

namespace lookahead::codegen_internal {

/// A double as a C literal: hexadecimal (exact), with a `(float)` cast for float; HUGE_VAL
/// (HUGE_VALF) for an infinity.
std::string CLiteral(double value, CScalarType precision);

}  // namespace lookahead::codegen_internal
