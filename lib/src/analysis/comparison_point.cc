#include "lookahead/analysis/comparison_point.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

// "(0.5, 0)"
std::string Tuple(const Vector& v) {
  std::string text = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) text += (i ? ", " : "") + FormatNumber(v(i));
  return text + ")";
}

std::string DescribePoint(const LookaheadPoint& p) {
  return "t = " + FormatNumber(p.t) + ", x = " + Tuple(p.x) + ", u = " + Tuple(p.u);
}

}  // namespace

double RelativeMotionOverHorizon(const Plant& plant, const LookaheadPoint& point) {
  Vector xdot(plant.state_dimension());
  plant.Dynamics(point.t, point.x, point.u, xdot);
  const double size = std::max(1.0, point.x.cwiseAbs().maxCoeff());
  return point.T * xdot.cwiseAbs().maxCoeff() / size;
}

ComparisonPointChoice ChooseComparisonPoint(const Plant& plant, const LookaheadPoint& initial,
                                            const SimulationResult* run, double rest_motion) {
  ComparisonPointChoice choice;
  choice.point = initial;
  choice.source = "initial point";
  choice.initial_motion = RelativeMotionOverHorizon(plant, initial);
  choice.motion = choice.initial_motion;
  if (choice.initial_motion > rest_motion) return choice;
  choice.initial_at_rest = true;
  const std::string at_rest = "the initial point (" + DescribePoint(initial) +
                              ") is a rest point: the state moves by " +
                              FormatNumber(choice.initial_motion) +
                              " (relative) over the horizon and every error of g would be 0";
  auto take = [&](const LookaheadPoint& p, const std::string& source) {
    const double motion = RelativeMotionOverHorizon(plant, p);
    if (!(motion > rest_motion)) return false;
    choice.point = p;
    choice.source = source;
    choice.motion = motion;
    choice.note = at_rest + "; compared instead at the " + source + ": " + DescribePoint(p);
    return true;
  };
  if (run) {
    for (std::size_t i = 0; i < run->sample_count(); ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      LookaheadPoint p = initial;
      p.t = run->time[i];
      p.x = run->states.row(row).transpose();
      p.u = run->inputs.row(row).transpose();
      if (p.x.allFinite() && p.u.allFinite() && take(p, "closed-loop sample")) return choice;
    }
  }
  LookaheadPoint moved = initial;
  for (Eigen::Index j = 0; j < moved.u.size(); ++j) {
    moved.u(j) += 0.1 * std::max(1.0, std::abs(moved.u(j)));
  }
  if (take(moved, "initial state with the input moved")) return choice;
  choice.note = at_rest + "; no point where the state moves was found, compared there anyway";
  return choice;
}

bool ErrorsOfGAtRoundingLevel(const LookaheadComparison& comparison, double floor) {
  bool any = false;
  for (const WorkPrecisionRow& row : comparison.work_precision) {
    if (row.diverged) continue;
    if (!(row.error_g <= floor)) return false;
    any = true;
  }
  return any;
}

}  // namespace lookahead
