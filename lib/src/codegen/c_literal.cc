#include "c_literal.h"

#include <cmath>
#include <cstdio>

namespace lookahead::codegen_internal {

std::string CLiteral(double value, CScalarType precision) {
  if (std::isinf(value)) {
    return std::string(value < 0 ? "-" : "") + (precision == CScalarType::kFloat ? "HUGE_VALF" : "HUGE_VAL");
  }
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", value);
  std::string text = buffer;
  if (precision == CScalarType::kFloat) text = "(float)" + text;
  return "(" + text + ")";
}

}  // namespace lookahead::codegen_internal
