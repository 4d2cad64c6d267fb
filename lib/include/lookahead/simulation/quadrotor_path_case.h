#pragma once
/// @file
/// The quadrotor flights of the follow-up papers as closed-loop cases: a QuadrotorPlant flying
/// a horizontal circle, a vertical circle or a figure-eight at a given speed, starting on the
/// path with the path's velocity, hovering (the cases of the `variants` and `nmpc_comparison`
/// studies).

#include <memory>
#include <string>

#include "lookahead/control/reference.h"
#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead {

/// The paths: centre (0, 0, height), radius R, omega = speed / R.
enum class QuadrotorPath {
  kHorizontalCircle,  ///< (R cos wt, R sin wt, h)
  kVerticalCircle,    ///< (R cos wt, 0, h + R sin wt)
  kFigureEight,       ///< (R sin wt, (R / 2) sin 2wt, h)
};

/// "horizontal circle", "vertical circle", "figure-eight".
std::string QuadrotorPathName(QuadrotorPath path);

/// The settings of a flight; defaults are the `variants` study's.
struct QuadrotorPathSettings {
  QuadrotorPath path = QuadrotorPath::kHorizontalCircle;  ///< which path
  double speed = 1.0;            ///< m/s along the circles (the figure-eight's mean is lower)
  double radius = 2.0;           ///< m
  double height = 1.0;           ///< m, the path's centre height
  double T = 0.5;                ///< s, the NR lookahead horizon
  double alpha = 10.0;           ///< > 3 / T (stability of the paper law at hover)
  double sample_period = 0.01;   ///< s: 100 Hz, RK4 plant steps between samples
  int lookahead_steps = 20;      ///< RK4 lookahead steps over T
  double t_final = 10.0;         ///< s
  double window_start = 2.0;     ///< s, start of the error window (which ends at t_final)
};

/// The target (x, y, z, yaw = 0) of a path at a speed.
/// @throws std::invalid_argument unless radius > 0 and speed, height are finite.
std::shared_ptr<const Reference> QuadrotorPathReference(QuadrotorPath path, double speed,
                                                        double radius, double height);

/// The case (1 kg QuadrotorPlant, paper law, no input limits) labelled "<path> <speed> m/s":
/// x0 on the path with its velocity, level, yaw of the target; u0 = hover thrust, zero rates.
/// @throws std::invalid_argument as QuadrotorPathReference.
ClosedLoopCase QuadrotorPathCase(const QuadrotorPathSettings& settings);

}  // namespace lookahead
