#pragma once
/// @file
/// C source of an expression plant's f, df/dx, df/du, h and dh/dx, printed by GiNaC from the
/// plant's expressions (its C printer), for generated controllers (controller_c_source.h).

#include <string>

#include "lookahead/expression/expression_plant.h"

namespace lookahead {

/// The floating-point type of generated C: `double`, or `float` (constants, variables and the
/// <math.h> functions in float: sinf, sqrtf, ...).
enum class CPrecision { kDouble, kFloat };

/// "double" or "float".
std::string CPrecisionName(CPrecision precision);

/// CPrecision from "double" or "float". @throws std::invalid_argument naming the value.
CPrecision ParseCPrecision(const std::string& name);

/// The C functions of a plant, every one `static`, names starting with `prefix`:
///   PREFIX_f(const R* x, const R* u, R* xdot)                       xdot = f(x, u)
///   PREFIX_f_jac(const R* x, const R* u, R* xdot, R* dfdx, R* dfdu) f, df/dx (n x n), df/du
///   PREFIX_h(const R* x, R* y)                                      y = h(x)
///   PREFIX_h_jac(const R* x, R* dhdx)                               dh/dx (p x n)
/// with R the type of `precision`, matrices row-major. Parameters are constants (hexadecimal
/// literals: the double exactly). Uses only <math.h>.
/// @throws std::invalid_argument for an expression GiNaC cannot print as C.
std::string EmitPlantC(const ExpressionPlant& plant, const std::string& prefix,
                       CPrecision precision);

}  // namespace lookahead
