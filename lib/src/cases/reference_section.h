#pragma once
// The [reference] table of a case file: constant, ramp, sinusoid (per component), a sum of
// these, or expressions in t.

#include <memory>
#include <optional>

#include "lookahead/control/reference.h"
#include "section_reader.h"

namespace lookahead::cases_internal {

struct ReferenceSection {
  std::shared_ptr<const Reference> reference;
  std::optional<Vector> constant_value;  ///< set for type = "constant"
};

/// Reads [reference] (or one of its terms), of dimension k (the plant's input dimension).
/// @throws CaseFileError at the offending key or expression.
ReferenceSection ReadReferenceSection(SectionReader reference, int k);

}  // namespace lookahead::cases_internal
