#include "lookahead/prediction/derivative_method.h"

#include "lookahead/core/name_table.h"

namespace lookahead {

namespace {

constexpr NamedValue<DerivativeMethod> kDerivativeMethods[] = {
    {"integrator", DerivativeMethod::kIntegrator},
    {"finite-difference", DerivativeMethod::kFiniteDifference},
    {"analytic", DerivativeMethod::kAnalytic}};

}  // namespace

const std::vector<std::string>& DerivativeMethodNames() {
  static const std::vector<std::string> kNames = NamesOf(kDerivativeMethods);
  return kNames;
}

DerivativeMethod ParseDerivativeMethod(const std::string& name) {
  return ParseNamed(kDerivativeMethods, name, "derivative method", "name");
}

std::string DerivativeMethodName(DerivativeMethod method) {
  return NameOf(kDerivativeMethods, method);
}

}  // namespace lookahead
