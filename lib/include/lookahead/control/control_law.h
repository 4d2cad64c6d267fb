#pragma once
/// @file
/// Which flow law the controller integrates: the paper's Eq. 15 or the feed-forward
/// ("enhanced") law of the follow-up literature.

#include <string>
#include <vector>

namespace lookahead {

/// The law u' = ... of NewtonFlowController, with e = r(t + T) - g(x, u), G_u = dg/du and
/// G_x = dg/dx from the predictor.
enum class ControlLaw {
  /// Paper Eq. 15 with speed-up: u' = alpha G_u^{-1} e (default).
  kPaper,
  /// u' = G_u^{-1} (alpha e + r'(t + T) - G_x f(x, u)). Since d/dt g(x(t), u(t)) = G_x x' +
  /// G_u u', the prediction error then obeys e' = -alpha e exactly in continuous time. Costs
  /// dg/dx (n more sensitivity columns per lookahead) and one evaluation of f per rate.
  kFeedforward,
};

/// Parses "paper" or "feedforward". @throws std::invalid_argument otherwise.
ControlLaw ParseControlLaw(const std::string& name);

/// The law names, from the one table ParseControlLaw and ControlLawName read: paper,
/// feedforward.
const std::vector<std::string>& ControlLawNames();
/// "paper" or "feedforward".
std::string ControlLawName(ControlLaw law);

}  // namespace lookahead
