#pragma once
// Private to lookahead_codegen: the pieces of a generated controller.

#include <string>

#include "lookahead/codegen/controller_c_source.h"
#include "lookahead/control/reference.h"

namespace lookahead::codegen_internal {

/// Everything the templates need, resolved from the case.
struct ControllerLayout {
  std::string prefix;
  CScalarType precision = CScalarType::kDouble;
  int n = 0, k = 0;
  bool feedforward = false;
  bool rk4_lookahead = false;
  long lookahead_steps = 0;
  double horizon = 0.0;
  bool preview_ahead = true;
  double alpha0 = 1.0, alpha = 1.0, ramp_time = 0.0;
  std::string newton = "lu";  // lu, damped, pinv
  double damping = 0.0, cutoff = 0.0;
  double min_reciprocal_condition = 1e-12;
  bool box = false;
  Vector lower, upper;
  double gamma = 20.0;
  double sample_period = 0.0;
  // The demo's loop.
  bool rk4_loop = false;
  long samples = 0;            // sample intervals over [0, t_final]
  long loop_steps = 1;         // loop steps per nominal interval
  long loop_steps_last = 1;    // in the last interval
  long stride = 1;             // record every stride-th sample
  double t_final = 0.0;
  std::array<double, 2> error_window{0.0, 0.0};
  Vector x0, u0;
  std::string label;
};

/// Replaces the templates' tokens: $P prefix, $R real type, LIT(v) a literal of that type,
/// FABS( / SQRT( the <math.h> function of that type.
std::string Instantiate(std::string text, const ControllerLayout& layout);

/// NAME.h.
std::string ControllerHeader(const ControllerLayout& layout);
/// NAME.c, with the plant's functions and the reference's; slope_functions, when not empty,
/// defines $P_lookahead_f_and_jacobians and $P_slope for the lookahead (SlopeFunctions), else
/// the dense kFixedStepCSlope and $P_plant_f_and_jacobians are used.
std::string ControllerSource(const ControllerLayout& layout, const std::string& plant_functions,
                             const std::string& reference_functions,
                             const std::string& slope_functions);
/// The reference's C: static $P_reference_value(t, r) and $P_reference_rate(t, r_dot).
/// @throws CodegenUnsupported ("reference.type") for a kind it does not know.
std::string ReferenceFunctions(const Reference& reference, const ControllerLayout& layout);
/// NAME_demo.c.
std::string DemoSource(const ControllerLayout& layout);
/// CMakeLists.txt.
std::string DemoCMakeLists(const ControllerLayout& layout);

}  // namespace lookahead::codegen_internal
