#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Core>

#include "rteb/core/footprint.hpp"
#include "rteb/core/occupancy_grid.hpp"

namespace rteb {

/// How cells that are not plainly free count in exact collision checks.
struct CollisionPolicy {
  /// Unknown cells block the robot.
  bool unknown_is_occupied = false;
  /// Space outside the grid blocks the robot.
  bool outside_is_occupied = true;
};

namespace detail {

// Projection of four points onto an axis.
inline void Project(const std::array<Eigen::Vector2d, 4>& pts, const Eigen::Vector2d& axis, double* lo,
                    double* hi) {
  *lo = *hi = pts[0].dot(axis);
  for (int i = 1; i < 4; ++i) {
    const double d = pts[static_cast<std::size_t>(i)].dot(axis);
    *lo = std::min(*lo, d);
    *hi = std::max(*hi, d);
  }
}

// Separating-axis test between a rectangle (corners in grid units, in order) and the unit cell
// [cx, cx+1] x [cy, cy+1]. Touching (overlap below 1e-9 cells) does not count.
inline bool RectOverlapsCell(const std::array<Eigen::Vector2d, 4>& rect, int cx, int cy) {
  constexpr double kEps = 1e-9;
  const std::array<Eigen::Vector2d, 4> cell = {Eigen::Vector2d(cx, cy), Eigen::Vector2d(cx + 1, cy),
                                               Eigen::Vector2d(cx + 1, cy + 1), Eigen::Vector2d(cx, cy + 1)};
  const Eigen::Vector2d e0 = (rect[1] - rect[0]).normalized();
  const Eigen::Vector2d e1 = (rect[3] - rect[0]).normalized();
  const std::array<Eigen::Vector2d, 4> axes = {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1), e0, e1};
  for (const auto& axis : axes) {
    double a_lo, a_hi, b_lo, b_hi;
    Project(rect, axis, &a_lo, &a_hi);
    Project(cell, axis, &b_lo, &b_hi);
    if (a_hi <= b_lo + kEps || b_hi <= a_lo + kEps) return false;
  }
  return true;
}

}  // namespace detail

/// Exact check of the footprint rectangle at `pose` (in the grid's frame) against the grid:
/// true when the rectangle overlaps the interior of any blocking cell (occupied, or unknown /
/// outside as `policy` says). Cost: the cells under the rectangle's bounding box.
inline bool FootprintCollides(const OccupancyGrid& grid, const Footprint& footprint, const Pose2& pose,
                              const CollisionPolicy& policy = CollisionPolicy()) {
  if (grid.empty() || !pose.IsFinite()) return true;
  std::array<Eigen::Vector2d, 4> rect = footprint.Corners(pose);
  double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
  for (auto& p : rect) {
    p = grid.WorldToGrid(p);
    min_x = std::min(min_x, p.x());
    min_y = std::min(min_y, p.y());
    max_x = std::max(max_x, p.x());
    max_y = std::max(max_y, p.y());
  }
  const int x0 = static_cast<int>(std::floor(min_x)), x1 = static_cast<int>(std::floor(max_x));
  const int y0 = static_cast<int>(std::floor(min_y)), y1 = static_cast<int>(std::floor(max_y));
  const bool outside_blocks = policy.outside_is_occupied;
  for (int cy = y0; cy <= y1; ++cy) {
    for (int cx = x0; cx <= x1; ++cx) {
      bool blocks;
      if (!grid.InBounds(cx, cy)) {
        blocks = outside_blocks;
      } else {
        const CellState s = grid.At(cx, cy);
        blocks = s == CellState::kOccupied || (s == CellState::kUnknown && policy.unknown_is_occupied);
      }
      if (blocks && detail::RectOverlapsCell(rect, cx, cy)) return true;
    }
  }
  return false;
}

}  // namespace rteb
