#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "rteb/core/pose2.hpp"

namespace rteb {

/// One sample of a timed trajectory.
struct TrajectoryPoint {
  /// Pose of the rear-axle centre, in the planning frame.
  Pose2 pose;
  /// Time since the trajectory's start, seconds.
  double time_s = 0.0;
  /// Signed longitudinal speed (negative = reversing), m/s.
  double v_mps = 0.0;
  /// Yaw rate, rad/s.
  double omega_radps = 0.0;
};

/// A timed sequence of poses with velocities, ordered by time.
struct Trajectory {
  std::vector<TrajectoryPoint> points;

  bool empty() const { return points.empty(); }
  std::size_t size() const { return points.size(); }
  /// Time from the first to the last point, seconds (0 when fewer than two points).
  double Duration() const { return points.size() < 2 ? 0.0 : points.back().time_s - points.front().time_s; }
  /// Sum of straight-line distances between consecutive poses, metres.
  double Length() const {
    double len = 0.0;
    for (std::size_t i = 1; i < points.size(); ++i) len += Distance(points[i - 1].pose, points[i].pose);
    return len;
  }
};

}  // namespace rteb
