#pragma once
/// @file
/// The observed order of convergence with the next term of the error expansion: a scheme of
/// order p has the error e(h) = C h^p + D h^(p+1) + O(h^(p+2)) = C h^p (1 + d h) + ..., and a
/// straight line through (log h, log e) measures p only where d h is negligible. Fitting
/// log|e| = log|C| + p log h + log(1 + d h) by least squares keeps the same points and removes
/// the first pre-asymptotic term (the generalised Richardson model of code verification).

#include <optional>
#include <vector>

namespace lookahead {

/// |e| ~ |C| h^p (1 + d h) over the points used.
struct LeadingOrderFit {
  double order = 0.0;                  ///< p
  double log_coefficient = 0.0;        ///< log |C|
  double next_term_coefficient = 0.0;  ///< d = D / C, in the units of 1 / h
  double residual = 0.0;               ///< root mean square of the log residuals
  /// The points the fit used.
  int points = 0;
};

/// Least squares of log|e_i| = log|C| + p log h_i + log(1 + d h_i) over the points with h_i > 0
/// and finite |e_i| > 0: for each d the best (log|C|, p) is a straight-line fit, and d is found
/// by a scan and Brent's method over d h_max in [-0.99, 4], h_max the largest step (1 + d h > 0
/// at every point; a correction larger than 4 times the leading term is no expansion).
/// Empty with fewer than 4 points (three parameters and one degree of freedom), when the steps
/// do not differ, or when the best d lies at an end of that range (the model does not describe
/// the data). @throws std::invalid_argument when the sizes differ.
std::optional<LeadingOrderFit> FitLeadingOrderWithNextTerm(const std::vector<double>& h,
                                                           const std::vector<double>& error);

}  // namespace lookahead
