#pragma once
/// @file
/// A tracking case of the Duffing plant (duffing_plant.h), which the toolkit does not ship: the
/// cases the closed-loop case's, the overrides' and the settings schema's tests start from.

#include <string>

#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead::test {

/// DuffingPlant tracking the constant 0.3 with T = 0.5 over a 2 s run, the error window the
/// whole run, every other setting the paper's default.
ClosedLoopCase DuffingTrackingCase(const std::string& label = "duffing");

}  // namespace lookahead::test
