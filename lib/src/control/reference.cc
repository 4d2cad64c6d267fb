#include "lookahead/control/reference.h"

#include "lookahead/core/validation.h"

namespace lookahead {

std::string FormatVector(const VectorConstRef& v) {
  std::string text = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i > 0) text += ", ";
    text += FormatNumber(v(i));
  }
  return text + "]";
}

}  // namespace lookahead
