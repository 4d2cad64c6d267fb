#include "lookahead/control/control_law.h"

#include "lookahead/core/name_table.h"

namespace lookahead {

namespace {

constexpr NamedValue<ControlLaw> kControlLaws[] = {{"paper", ControlLaw::kPaper},
                                                   {"feedforward", ControlLaw::kFeedforward}};

}  // namespace

const std::vector<std::string>& ControlLawNames() {
  static const std::vector<std::string> kNames = NamesOf(kControlLaws);
  return kNames;
}

ControlLaw ParseControlLaw(const std::string& name) {
  return ParseNamed(kControlLaws, name, "ControllerConfig", "law");
}

std::string ControlLawName(ControlLaw law) { return NameOf(kControlLaws, law); }

}  // namespace lookahead
