#include "lookahead/simulation/platoon_geometry.h"

#include <cmath>

#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

// Checks both coordinates without forming a temporary matrix (called per robot per sample).
void RequireFinitePoint(const char* context, const char* name, const Eigen::Vector2d& point) {
  if (!std::isfinite(point.x()) || !std::isfinite(point.y())) {
    ThrowInvalidArgument(context, name,
                         "(" + FormatNumber(point.x()) + ", " + FormatNumber(point.y()) + ")",
                         "finite");
  }
}

}  // namespace

double ChordAngle(double radius, double chord) {
  constexpr const char* kContext = "ChordAngle";
  RequirePositive(kContext, "radius", radius);
  RequirePositive(kContext, "chord", chord);
  if (!(chord <= 2.0 * radius)) {
    ThrowInvalidArgument(kContext, "chord", FormatNumber(chord),
                         "<= 2 radius = " + FormatNumber(2.0 * radius));
  }
  // A chord d subtends the central angle phi with d = 2 R sin(phi / 2).
  return 2.0 * std::asin(chord / (2.0 * radius));
}

Eigen::Vector2d CirclePoint(const Eigen::Vector2d& center, double radius, double angle) {
  return center + radius * Eigen::Vector2d(std::cos(angle), std::sin(angle));
}

double PolarAngle(const Eigen::Vector2d& center, const Eigen::Vector2d& point) {
  const Eigen::Vector2d offset = point - center;
  return std::atan2(offset.y(), offset.x());
}

Eigen::Vector2d ProjectOntoCircle(const Eigen::Vector2d& center, double radius,
                                  const Eigen::Vector2d& point) {
  constexpr const char* kContext = "ProjectOntoCircle";
  RequirePositive(kContext, "radius", radius);
  RequireFinitePoint(kContext, "center", center);
  RequireFinitePoint(kContext, "point", point);
  // atan2(0, 0) = 0 picks C + R (1, 0) at the centre.
  return CirclePoint(center, radius, PolarAngle(center, point));
}

Eigen::Vector2d PointOnCircleBehind(const Eigen::Vector2d& center, double radius,
                                    const Eigen::Vector2d& point, double chord) {
  const double behind = ChordAngle(radius, chord);
  RequireFinitePoint("PointOnCircleBehind", "center", center);
  RequireFinitePoint("PointOnCircleBehind", "point", point);
  // Clockwise from the projection by the chord's central angle.
  return CirclePoint(center, radius, PolarAngle(center, point) - behind);
}

}  // namespace lookahead
