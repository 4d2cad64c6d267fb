#pragma once
/// @file
/// Circle geometry of the platoon's references: projection onto the reference circle and the
/// point at a chord distance behind a point on it.

#include <Eigen/Dense>

namespace lookahead {

/// The central angle 2 asin(d / (2R)) subtended by a chord of length d on a circle of radius R.
/// @throws std::invalid_argument unless R > 0 and 0 < d <= 2R (finite).
double ChordAngle(double radius, double chord);

/// C + R (cos angle, sin angle).
Eigen::Vector2d CirclePoint(const Eigen::Vector2d& center, double radius, double angle);

/// The polar angle of point about center, atan2 in (-pi, pi]; 0 at the centre itself.
double PolarAngle(const Eigen::Vector2d& center, const Eigen::Vector2d& point);

/// The nearest point of the circle B(C, R) to `point`: C + R (p - C) / |p - C|. At the centre,
/// where every point of the circle is nearest, returns C + R (1, 0).
/// @throws std::invalid_argument unless R > 0 and everything is finite.
Eigen::Vector2d ProjectOntoCircle(const Eigen::Vector2d& center, double radius,
                                  const Eigen::Vector2d& point);

/// The point on B(C, R) at chord distance d behind (clockwise from) the projection of `point`
/// onto the circle: the projection rotated about C by -2 asin(d / (2R)). "Behind" refers to
/// counter-clockwise motion, the platoon's direction.
/// @throws std::invalid_argument as ChordAngle and ProjectOntoCircle.
Eigen::Vector2d PointOnCircleBehind(const Eigen::Vector2d& center, double radius,
                                    const Eigen::Vector2d& point, double chord);

}  // namespace lookahead
