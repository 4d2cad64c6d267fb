#include "test_utilities/duffing_case.h"

#include <array>
#include <memory>

#include "lookahead/control/constant_reference.h"
#include "test_utilities/duffing_plant.h"
#include "test_utilities/vector_literal.h"

namespace lookahead::test {

ClosedLoopCase DuffingTrackingCase(const std::string& label) {
  ClosedLoopCase c;
  c.label = label;
  c.plant = std::make_shared<DuffingPlant>();
  c.reference = std::make_shared<ConstantReference>(V({0.3}));
  c.predictor.horizon = 0.5;
  c.simulation.t_final = 2.0;
  c.error_window = std::array<double, 2>{0.0, 2.0};
  return c;
}

}  // namespace lookahead::test
