#include "lookahead/prediction/derivative_method.h"

#include "lookahead/core/validation.h"

namespace lookahead {

DerivativeMethod ParseDerivativeMethod(const std::string& name) {
  if (name == "integrator") return DerivativeMethod::kIntegrator;
  if (name == "finite-difference") return DerivativeMethod::kFiniteDifference;
  if (name == "analytic") return DerivativeMethod::kAnalytic;
  ThrowInvalidArgument("derivative method", "name", "\"" + name + "\"",
                       "one of integrator, finite-difference, analytic");
}

std::string DerivativeMethodName(DerivativeMethod method) {
  switch (method) {
    case DerivativeMethod::kIntegrator:
      return "integrator";
    case DerivativeMethod::kFiniteDifference:
      return "finite-difference";
    case DerivativeMethod::kAnalytic:
      return "analytic";
  }
  return "unknown";
}

}  // namespace lookahead
