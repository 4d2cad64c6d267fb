#pragma once
/// @file
/// How the controller turns dg/du and a right-hand side b into the Newton-Raphson direction:
/// the LU solve of the paper, damped least squares, or a pseudo-inverse with a cut-off.

#include <optional>
#include <string>
#include <vector>

namespace lookahead {

/// Settings of the Newton direction d from G = dg/du (k x k) and b (k).
struct NewtonStepConfig {
  /// How the direction is solved.
  enum class Method {
    /// d = G^{-1} b by a partial-pivot LU (default, the paper's); a G whose estimated
    /// reciprocal condition number is below ControllerConfig::min_reciprocal_condition stops
    /// the run (SingularJacobianError).
    kLu,
    /// Damped least squares d = (G^T G + lambda^2 I)^{-1} G^T b = sum_i s_i / (s_i^2 +
    /// lambda^2) v_i u_i^T b over the singular triplets of G: near a singular G the direction
    /// shrinks instead of blowing up. Differs from the LU solve by a relative O(lambda^2 /
    /// s_min^2) on a well-conditioned G.
    kDamped,
    /// d = G^+ b with the singular values s_i < cutoff s_max treated as zero (the
    /// minimum-norm least-squares direction of the kept part). Equal to the LU solve to
    /// rounding when no singular value is cut.
    kPseudoInverse,
  };
  /// The method (default kLu, the paper's).
  Method method = Method::kLu;
  /// lambda > 0, kDamped only (unset: kDefaultDamping); set with another method it is refused.
  std::optional<double> damping;
  /// The relative cut-off in (0, 1), kPseudoInverse only (unset: kDefaultSingularValueCutoff).
  std::optional<double> singular_value_cutoff;

  /// The damping lambda used (damping or the default).
  double damping_or_default() const;
  /// The cut-off used (singular_value_cutoff or the default).
  double cutoff_or_default() const;
};

/// lambda = 1e-3 in the units of dg/du: the direction changes by about 1e-6 / s_min^2
/// relative where G is well conditioned.
inline constexpr double kDefaultDamping = 1e-3;
/// 1e-8: singular values below 1e-8 s_max (about sqrt(eps)) carry no trustworthy direction.
inline constexpr double kDefaultSingularValueCutoff = 1e-8;

/// Parses "lu", "damped" or "pinv". @throws std::invalid_argument otherwise.
NewtonStepConfig::Method ParseNewtonStepMethod(const std::string& name);

/// The Newton step names, from the one table ParseNewtonStepMethod and NewtonStepMethodName
/// read: lu, damped, pinv.
const std::vector<std::string>& NewtonStepMethodNames();
/// "lu", "damped" or "pinv".
std::string NewtonStepMethodName(NewtonStepConfig::Method method);

/// @throws std::invalid_argument naming the field: damping set unless the method is kDamped,
///   or not finite and > 0; singular_value_cutoff set unless kPseudoInverse, or outside (0, 1).
void ValidateNewtonStepConfig(const NewtonStepConfig& config);

}  // namespace lookahead
