#pragma once

#include <algorithm>
#include <cmath>

#include "rteb/core/angle.hpp"
#include "rteb/core/occupancy_grid.hpp"
#include "rteb/core/pose2.hpp"

namespace rteb::sim {

/// A planar range sensor on the robot: rays cast over 360 degrees through the ground truth.
/// Each ray marks the cells it crosses as free up to the first occupied cell, which it marks
/// occupied; nothing behind an obstacle is revealed (occlusion), nothing beyond the range.
class RangeSensor {
 public:
  struct Options {
    /// Range, metres (default 8 m: the "unknown environment" of the issue).
    double range_m = 8.0;
    /// Rays per revolution.
    int rays = 1440;
  };

  explicit RangeSensor(const Options& options) : options_(options) {}

  /// Reveals what the sensor at `origin` sees of `truth` into `known` (same geometry as truth).
  /// Returns the number of newly revealed occupied cells.
  int Observe(const OccupancyGrid& truth, const Eigen::Vector2d& origin, OccupancyGrid* known) const {
    int revealed = 0;
    const Eigen::Vector2d g0 = truth.WorldToGrid(origin);
    for (int k = 0; k < options_.rays; ++k) {
      const double a = kTwoPi * k / options_.rays;
      // Direction in grid coordinates (the grid's origin may be rotated).
      const Eigen::Vector2d dir = truth.WorldToGrid(origin + Eigen::Vector2d(std::cos(a), std::sin(a))) - g0;
      revealed += CastRay(truth, g0, dir, options_.range_m, known);
    }
    return revealed;
  }

 private:
  // Amanatides & Woo grid traversal from g0 along dir (one metre long in grid units) for up to
  // `range` metres.
  static int CastRay(const OccupancyGrid& truth, const Eigen::Vector2d& g0, const Eigen::Vector2d& dir, double range,
                     OccupancyGrid* known) {
    int x = static_cast<int>(std::floor(g0.x())), y = static_cast<int>(std::floor(g0.y()));
    const int step_x = dir.x() > 0 ? 1 : -1, step_y = dir.y() > 0 ? 1 : -1;
    const double inf = 1e300;
    const double t_dx = dir.x() != 0.0 ? std::abs(1.0 / dir.x()) : inf;
    const double t_dy = dir.y() != 0.0 ? std::abs(1.0 / dir.y()) : inf;
    double t_x = dir.x() != 0.0 ? ((dir.x() > 0 ? (x + 1 - g0.x()) : (g0.x() - x)) * t_dx) : inf;
    double t_y = dir.y() != 0.0 ? ((dir.y() > 0 ? (y + 1 - g0.y()) : (g0.y() - y)) * t_dy) : inf;
    double t = 0.0;
    while (t <= range && truth.InBounds(x, y)) {
      if (truth.IsOccupied(x, y)) {
        const bool is_new = known->At(x, y) != CellState::kOccupied;
        known->Set(x, y, CellState::kOccupied);
        return is_new ? 1 : 0;
      }
      known->Set(x, y, CellState::kFree);
      if (t_x < t_y) {
        t = t_x;
        t_x += t_dx;
        x += step_x;
      } else {
        t = t_y;
        t_y += t_dy;
        y += step_y;
      }
    }
    return 0;
  }

  Options options_;
};

/// Copies the square window of side `size_m` centred on `center` (axis-aligned with `map`,
/// snapped to its cells) into a new grid; cells outside `map` become `outside`.
inline OccupancyGrid ExtractWindow(const OccupancyGrid& map, const Eigen::Vector2d& center, double size_m,
                                   CellState outside = CellState::kUnknown) {
  const int n = std::max(1, static_cast<int>(std::lround(size_m / map.resolution())));
  const Eigen::Vector2d g = map.WorldToGrid(center);
  const int x0 = static_cast<int>(std::floor(g.x())) - n / 2, y0 = static_cast<int>(std::floor(g.y())) - n / 2;
  const Eigen::Vector2d corner = map.GridToWorld(Eigen::Vector2d(x0, y0));
  OccupancyGrid window(n, n, map.resolution(), Pose2(corner, map.origin().theta()), outside, map.frame_id());
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      if (map.InBounds(x0 + x, y0 + y)) window.Set(x, y, map.At(x0 + x, y0 + y));
  return window;
}

}  // namespace rteb::sim
