#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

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

// Separating-axis test between one rectangle (corners in grid units, in order) and unit cells
// [cx, cx+1] x [cy, cy+1], with everything about the rectangle computed once: its bounding box
// (the grid axes) and its extent along its own two edge directions, on which a cell's extent is
// its corner's projection plus fixed offsets (the same test as projecting the cell's four
// corners, up to rounding at the 1e-9 tolerance). Touching (overlap below 1e-9 cells) does not
// count.
class RectCellTest {
 public:
  explicit RectCellTest(const std::array<Eigen::Vector2d, 4>& rect) {
    lo_[0] = hi_[0] = rect[0].x();
    lo_[1] = hi_[1] = rect[0].y();
    for (std::size_t i = 1; i < 4; ++i) {
      lo_[0] = std::min(lo_[0], rect[i].x());
      hi_[0] = std::max(hi_[0], rect[i].x());
      lo_[1] = std::min(lo_[1], rect[i].y());
      hi_[1] = std::max(hi_[1], rect[i].y());
    }
    axes_[0] = (rect[1] - rect[0]).normalized();
    axes_[1] = (rect[3] - rect[0]).normalized();
    for (std::size_t a = 0; a < 2; ++a) {
      const Eigen::Vector2d& e = axes_[a];
      lo_[2 + a] = hi_[2 + a] = rect[0].dot(e);
      for (std::size_t i = 1; i < 4; ++i) {
        const double d = rect[i].dot(e);
        lo_[2 + a] = std::min(lo_[2 + a], d);
        hi_[2 + a] = std::max(hi_[2 + a], d);
      }
      // A unit cell's corners project to its lower-left corner's projection plus these.
      cell_lo_[a] = std::min({0.0, e.x(), e.y(), e.x() + e.y()});
      cell_hi_[a] = std::max({0.0, e.x(), e.y(), e.x() + e.y()});
    }
  }

  bool Overlaps(int cx, int cy) const {
    constexpr double kEps = 1e-9;
    const double x = cx, y = cy;
    if (hi_[0] <= x + kEps || x + 1.0 <= lo_[0] + kEps) return false;
    if (hi_[1] <= y + kEps || y + 1.0 <= lo_[1] + kEps) return false;
    for (std::size_t a = 0; a < 2; ++a) {
      const double base = x * axes_[a].x() + y * axes_[a].y();
      if (hi_[2 + a] <= base + cell_lo_[a] + kEps || base + cell_hi_[a] <= lo_[2 + a] + kEps) return false;
    }
    return true;
  }

 private:
  std::array<Eigen::Vector2d, 2> axes_;
  std::array<double, 4> lo_{}, hi_{};  // along x, y, axes_[0], axes_[1]
  std::array<double, 2> cell_lo_{}, cell_hi_{};
};

}  // namespace detail

/// Exact check of the footprint rectangle at `pose` (in the grid's frame) against the grid:
/// true when the rectangle overlaps the interior of any blocking cell (occupied, or unknown /
/// outside as `policy` says). Cost: a pass over the cells under the rectangle's bounding box, and a
/// separating-axis test (precomputed for the rectangle) for each blocking one.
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
  const detail::RectCellTest overlaps(rect);
  const bool unknown_blocks = policy.unknown_is_occupied;
  const int w = grid.width(), h = grid.height();
  // Cells beyond the grid block as the policy says; inside, a row of the grid at a time.
  auto outside_overlaps = [&](int from, int to, int cy) {
    for (int cx = from; cx <= to; ++cx) {
      if (overlaps.Overlaps(cx, cy)) return true;
    }
    return false;
  };
  for (int cy = y0; cy <= y1; ++cy) {
    if (cy < 0 || cy >= h) {
      if (outside_blocks && outside_overlaps(x0, x1, cy)) return true;
      continue;
    }
    const int in0 = std::max(x0, 0), in1 = std::min(x1, w - 1);
    if (outside_blocks && (outside_overlaps(x0, std::min(x1, -1), cy) || outside_overlaps(std::max(x0, w), x1, cy)))
      return true;
    const CellState* row = grid.cells().data() + grid.Index(0, cy);
    for (int cx = in0; cx <= in1; ++cx) {
      const CellState s = row[cx];
      const bool blocks = s == CellState::kOccupied || (s == CellState::kUnknown && unknown_blocks);
      if (blocks && overlaps.Overlaps(cx, cy)) return true;
    }
  }
  return false;
}

}  // namespace rteb
