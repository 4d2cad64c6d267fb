#include "lookahead/control/integral_barrier_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"

namespace lookahead {

IntegralBarrierFilter::IntegralBarrierFilter(InputLimits limits, int state_dimension,
                                             int input_dimension)
    : limits_(std::move(limits)), n_(state_dimension), k_(input_dimension) {
  ValidateInputLimits(limits_, k_);
  dc_dx_.resize(n_);
  dc_du_.resize(k_);
  nominal_.resize(k_);
  solution_.resize(k_);
}

void IntegralBarrierFilter::Apply(double t, const VectorConstRef& x, const VectorConstRef& u,
                                  const VectorConstRef& f, VectorRef rate) {
  last_active_count_ = 0;
  if (limits_.constraints.empty()) {
    if (limits_.has_box()) ClipToBox(u, rate);
    return;
  }
  if (!limits_.has_box() && limits_.constraints.size() == 1) {
    ApplyOneConstraint(x, u, f, rate);
    return;
  }
  ApplyGeneral(t, x, u, f, rate);
}

// c = upper_i - u_i gives -v_i >= -gamma (upper_i - u_i); c = u_i - lower_i gives
// v_i >= -gamma (u_i - lower_i): each component's interval, independent of the others.
void IntegralBarrierFilter::ClipToBox(const VectorConstRef& u, VectorRef rate) {
  const double gamma = limits_.gamma;
  for (Eigen::Index i = 0; i < k_; ++i) {
    const double low = -gamma * (u(i) - limits_.lower(i));
    const double high = gamma * (limits_.upper(i) - u(i));
    const double clipped = std::min(std::max(rate(i), low), high);
    if (clipped != rate(i)) ++last_active_count_;
    rate(i) = clipped;
  }
}

// a^T v >= beta with a = dc/du, beta = -gamma c - dc/dx f: the projection onto one half-space.
void IntegralBarrierFilter::ApplyOneConstraint(const VectorConstRef& x, const VectorConstRef& u,
                                               const VectorConstRef& f, VectorRef rate) {
  const InputConstraint& constraint = *limits_.constraints.front();
  constraint.Gradients(x, u, dc_dx_, dc_du_);
  const double beta = -limits_.gamma * constraint.Value(x, u) - dc_dx_.dot(f);
  const double excess = beta - dc_du_.dot(rate);
  const double norm2 = dc_du_.squaredNorm();
  if (excess <= 0.0 || norm2 == 0.0) return;
  rate += (excess / norm2) * dc_du_;
  last_active_count_ = 1;
}

void IntegralBarrierFilter::ApplyGeneral(double t, const VectorConstRef& x,
                                         const VectorConstRef& u, const VectorConstRef& f,
                                         VectorRef rate) {
  const double gamma = limits_.gamma;
  const Eigen::Index box_rows = limits_.has_box() ? 2 * k_ : 0;
  const auto m = box_rows + static_cast<Eigen::Index>(limits_.constraints.size());
  rows_.setZero(m, k_);
  bounds_.resize(m);
  Eigen::Index row = 0;
  for (Eigen::Index i = 0; i < box_rows / 2; ++i) {
    // An infinite bound gives a row 0 v >= -inf, never active.
    rows_(row, i) = -1.0;
    bounds_(row++) = -gamma * (limits_.upper(i) - u(i));
    rows_(row, i) = 1.0;
    bounds_(row++) = -gamma * (u(i) - limits_.lower(i));
  }
  for (const auto& constraint : limits_.constraints) {
    constraint->Gradients(x, u, dc_dx_, dc_du_);
    rows_.row(row) = dc_du_.transpose();
    // A row without dc/du is not steerable by the rate: left out (an always-true 0 >= -inf).
    bounds_(row++) = dc_du_.squaredNorm() == 0.0
                         ? -std::numeric_limits<double>::infinity()
                         : -gamma * constraint->Value(x, u) - dc_dx_.dot(f);
  }
  // Rows with an infinite bound are dropped before solving (they would make the sums inf).
  Eigen::Index kept = 0;
  for (Eigen::Index r = 0; r < m; ++r) {
    if (!std::isfinite(bounds_(r))) continue;
    rows_.row(kept) = rows_.row(r);
    bounds_(kept++) = bounds_(r);
  }
  nominal_ = rate;
  const HalfspaceProjectionResult result =
      projection_.Solve(rows_.topRows(kept), bounds_.head(kept), nominal_, solution_);
  if (!result.feasible) {
    throw SolverError("input-limits", "INFEASIBLE_INPUT_LIMITS", 0, t, 0.0,
                      "the barrier constraints on u' have no common point (" +
                          DescribeInputLimits(limits_) + ")");
  }
  last_active_count_ = result.active_count;
  rate = solution_;
}

}  // namespace lookahead
