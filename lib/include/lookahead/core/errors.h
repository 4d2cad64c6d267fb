#pragma once
/// @file
/// Project error types. Caller mistakes are std::invalid_argument (see validation.h); calls in
/// the wrong order are std::logic_error; numerical failures are the types below.

#include <stdexcept>
#include <string>

namespace lookahead {

/// A numerical solver failed: which scheme, the solver's flag, the time reached and the step.
class SolverError : public std::runtime_error {
 public:
  /// @param scheme integrator name, e.g. "cvodes-bdf".
  /// @param flag_name the solver's name for the failure, e.g. "CV_TOO_MUCH_WORK".
  /// @param flag the solver's numeric return flag (0 when the failure is not a solver flag).
  /// @param time the time the solver had reached.
  /// @param step the last step size the solver tried (0 when unknown).
  /// @param detail one line of context (which call failed).
  SolverError(std::string scheme, std::string flag_name, int flag, double time, double step,
              const std::string& detail);

  /// The integrator's name, e.g. "cvodes-bdf".
  const std::string& scheme() const { return scheme_; }
  /// The solver's name for the failure, e.g. "CV_TOO_MUCH_WORK".
  const std::string& flag_name() const { return flag_name_; }
  /// The solver's numeric return flag (0 when not a solver flag).
  int flag() const { return flag_; }
  /// The time the solver had reached.
  double time() const { return time_; }
  /// The last step size tried (0 when unknown).
  double step() const { return step_; }

 private:
  std::string scheme_;
  std::string flag_name_;
  int flag_;
  double time_;
  double step_;
};

/// The controller's Jacobian dg/du is singular to the working threshold: its estimated
/// reciprocal condition number is below the configured minimum (or not finite), so the
/// Newton-Raphson direction (dg/du)^{-1} (r - g) cannot be trusted. Carries the time and rcond.
class SingularJacobianError : public std::runtime_error {
 public:
  /// @param time the time t at which dg/du was evaluated.
  /// @param reciprocal_condition the estimate of 1 / cond(dg/du) (0 for an exact zero, NaN kept).
  /// @param threshold the minimum the controller accepts.
  SingularJacobianError(double time, double reciprocal_condition, double threshold);

  /// The time t at which dg/du was evaluated.
  double time() const { return time_; }
  /// The estimate of 1 / cond(dg/du) (0 for an exact zero, NaN kept).
  double reciprocal_condition() const { return reciprocal_condition_; }
  /// The least reciprocal condition number the controller accepts.
  double threshold() const { return threshold_; }

 private:
  double time_;
  double reciprocal_condition_;
  double threshold_;
};

}  // namespace lookahead
