#pragma once
// Private to lookahead_codegen: expressions as text -> C statements through GiNaC's C printer.
// GiNaC is included only by ginac_c_printer.cc.

#include <string>
#include <utility>
#include <vector>

#include "lookahead/codegen/plant_c_source.h"

namespace lookahead::codegen_internal {

/// One block of C assignments `target[i] = <expression i>;` from expressions in the variables
/// (each printed as its C text, e.g. "x[0]") and the parameters (local constants).
class GinacCPrinter {
 public:
  /// @param variables (name in the expressions, C text), e.g. {"x1", "x[0]"}
  /// @param parameters (name, value): emitted as `const R p_NAME = <hex>;`
  GinacCPrinter(std::vector<std::pair<std::string, std::string>> variables,
                std::vector<std::pair<std::string, double>> parameters, CScalarType precision);

  /// The parameters' declarations (one line each, indented by two spaces).
  std::string ParameterDeclarations() const;

  /// `  target[i] = e_i;` for every expression (parsed strictly).
  std::string Assignments(const std::vector<std::string>& expressions,
                          const std::string& target) const;

  /// `  target[i * v + j] = d e_i / d variable_j;` over the given variables (indices into the
  /// constructor's list), row-major.
  std::string JacobianAssignments(const std::vector<std::string>& expressions,
                                  const std::vector<int>& variables,
                                  const std::string& target) const;

 private:
  std::vector<std::pair<std::string, std::string>> variables_;
  std::vector<std::pair<std::string, double>> parameters_;
  CScalarType precision_;
};

/// A double as a C literal: hexadecimal (exact), with an `f` suffix for float.
std::string CLiteral(double value, CScalarType precision);

}  // namespace lookahead::codegen_internal
