#include "lookahead/control/control_law.h"

#include "lookahead/core/validation.h"

namespace lookahead {

ControlLaw ParseControlLaw(const std::string& name) {
  if (name == "paper") return ControlLaw::kPaper;
  if (name == "feedforward") return ControlLaw::kFeedforward;
  ThrowInvalidArgument("ControllerConfig", "law", "\"" + name + "\"", "one of paper, feedforward");
}

std::string ControlLawName(ControlLaw law) {
  return law == ControlLaw::kPaper ? "paper" : "feedforward";
}

}  // namespace lookahead
