#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rteb/core/pose2.hpp"

namespace rteb {

/// Driving direction of a motion.
enum class Direction : std::int8_t { kForward = 1, kReverse = -1 };

inline const char* ToString(Direction d) { return d == Direction::kForward ? "forward" : "reverse"; }

/// One pose of a geometric path (no timing), with the direction in which the vehicle drives
/// when it leaves this pose towards the next one. The last pose repeats the direction of the
/// segment that arrives at it.
struct PathPose {
  Pose2 pose;
  Direction direction = Direction::kForward;
};

/// A geometric path of rear-axle poses in the map frame, as hybrid A* returns it, the smoother
/// refines it and the band is initialised from it. A cusp is an index i (0 < i < size-1) where
/// the driving direction changes: poses[i-1].direction != poses[i].direction.
struct Path {
  std::vector<PathPose> poses;

  bool empty() const { return poses.empty(); }
  std::size_t size() const { return poses.size(); }

  /// Sum of straight-line distances between consecutive poses, metres.
  double Length() const {
    double len = 0.0;
    for (std::size_t i = 1; i < poses.size(); ++i) len += Distance(poses[i - 1].pose, poses[i].pose);
    return len;
  }
  /// Indices of the cusps, in order.
  std::vector<std::size_t> Cusps() const {
    std::vector<std::size_t> cusps;
    for (std::size_t i = 1; i + 1 < poses.size(); ++i)
      if (poses[i].direction != poses[i - 1].direction) cusps.push_back(i);
    return cusps;
  }
};

}  // namespace rteb
