#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rteb/core/pose2.hpp"

namespace rteb {

/// The state of one grid cell.
enum class CellState : std::uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };

inline const char* ToString(CellState s) {
  switch (s) {
    case CellState::kFree: return "free";
    case CellState::kOccupied: return "occupied";
    case CellState::kUnknown: return "unknown";
  }
  return "invalid";
}

/// Integer cell coordinates: column `x` (grows along the grid's x axis) and row `y` (grows along
/// its y axis; row 0 is the one at the origin, i.e. the bottom row as in ROS maps).
struct CellIndex {
  int x = 0;
  int y = 0;
  bool operator==(const CellIndex& o) const { return x == o.x && y == o.y; }
  bool operator!=(const CellIndex& o) const { return !(*this == o); }
};

/// A 2-D occupancy grid with three cell states, in a named frame.
///
/// Cell (i, j) covers [i, i+1) x [j, j+1) in grid coordinates (units of cells); grid coordinates
/// map to the world (the frame `frame_id`) by scaling with `resolution_m` and applying the
/// `origin` pose, which is the world pose of the grid's corner (0, 0) — the ROS convention.
/// Cells are stored row-major, row 0 first: index = y * width + x.
///
/// Thread-safety: const methods may be called concurrently; mutation needs exclusive access.
class OccupancyGrid {
 public:
  /// Largest number of cells a grid may hold (guards against absurd file headers).
  static constexpr std::size_t kMaxCells = std::size_t{1} << 28;

  /// An empty grid (0 x 0).
  OccupancyGrid() = default;

  /// A `width` x `height` grid of cells `resolution_m` wide, filled with `fill`. Throws
  /// std::invalid_argument for non-positive sizes, more than kMaxCells cells, a resolution that is
  /// not finite and > 0, or a non-finite origin (programmer errors; loaders validate first).
  OccupancyGrid(int width, int height, double resolution_m, const Pose2& origin = Pose2(),
                CellState fill = CellState::kFree, std::string frame_id = "map")
      : width_(width), height_(height), resolution_(resolution_m), origin_(origin),
        frame_id_(std::move(frame_id)) {
    if (width <= 0 || height <= 0) throw std::invalid_argument("OccupancyGrid: width and height must be > 0");
    if (static_cast<std::size_t>(width) * static_cast<std::size_t>(height) > kMaxCells)
      throw std::invalid_argument("OccupancyGrid: more than kMaxCells cells");
    if (!(std::isfinite(resolution_m) && resolution_m > 0.0))
      throw std::invalid_argument("OccupancyGrid: resolution_m must be finite and > 0");
    if (!origin.IsFinite()) throw std::invalid_argument("OccupancyGrid: origin must be finite");
    cells_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return cells_.empty(); }
  std::size_t size() const { return cells_.size(); }
  /// Edge length of a cell, metres.
  double resolution() const { return resolution_; }
  /// World pose of the grid's corner (0, 0).
  const Pose2& origin() const { return origin_; }
  /// Name of the world frame the origin is given in.
  const std::string& frame_id() const { return frame_id_; }
  void set_frame_id(std::string frame_id) { frame_id_ = std::move(frame_id); }

  bool InBounds(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  bool InBounds(const CellIndex& c) const { return InBounds(c.x, c.y); }
  std::size_t Index(int x, int y) const { return static_cast<std::size_t>(y) * width_ + x; }

  /// The state of an in-bounds cell (unchecked but for a debug assertion: test InBounds first).
  CellState At(int x, int y) const { return cells_[Index(x, y)]; }
  CellState At(const CellIndex& c) const { return At(c.x, c.y); }
  /// The state of a cell, or `outside` when (x, y) is out of bounds.
  CellState AtOr(int x, int y, CellState outside) const { return InBounds(x, y) ? At(x, y) : outside; }
  bool IsOccupied(int x, int y) const { return At(x, y) == CellState::kOccupied; }

  /// Sets an in-bounds cell; throws std::out_of_range otherwise.
  void Set(int x, int y, CellState s) {
    if (!InBounds(x, y)) throw std::out_of_range("OccupancyGrid::Set: cell out of range");
    cells_[Index(x, y)] = s;
  }
  void Set(const CellIndex& c, CellState s) { Set(c.x, c.y, s); }
  /// Sets every cell.
  void Fill(CellState s) { cells_.assign(cells_.size(), s); }

  /// Raw cells, row-major from row 0.
  const std::vector<CellState>& cells() const { return cells_; }
  std::vector<CellState>& mutable_cells() { return cells_; }

  /// World point (metres, frame_id) -> continuous grid coordinates (cells).
  Eigen::Vector2d WorldToGrid(const Eigen::Vector2d& p_world) const {
    return origin_.InverseTransform(p_world) / resolution_;
  }
  /// Continuous grid coordinates (cells) -> world point.
  Eigen::Vector2d GridToWorld(const Eigen::Vector2d& p_grid) const {
    return origin_.Transform(p_grid * resolution_);
  }
  /// The cell containing a world point (may be out of bounds; check InBounds).
  CellIndex WorldToCell(const Eigen::Vector2d& p_world) const {
    const Eigen::Vector2d g = WorldToGrid(p_world);
    return {static_cast<int>(std::floor(g.x())), static_cast<int>(std::floor(g.y()))};
  }
  /// The world position of a cell's centre.
  Eigen::Vector2d CellCenter(int x, int y) const { return GridToWorld({x + 0.5, y + 0.5}); }
  Eigen::Vector2d CellCenter(const CellIndex& c) const { return CellCenter(c.x, c.y); }
  /// True when the world point lies inside the grid's extent.
  bool ContainsWorld(const Eigen::Vector2d& p_world) const {
    const Eigen::Vector2d g = WorldToGrid(p_world);
    return g.x() >= 0.0 && g.y() >= 0.0 && g.x() < width_ && g.y() < height_;
  }

  /// Number of cells in each state.
  std::size_t Count(CellState s) const {
    std::size_t n = 0;
    for (CellState c : cells_) n += (c == s);
    return n;
  }

  /// Same size, resolution, origin, frame and cells.
  bool operator==(const OccupancyGrid& o) const {
    return width_ == o.width_ && height_ == o.height_ && resolution_ == o.resolution_ &&
           origin_ == o.origin_ && frame_id_ == o.frame_id_ && cells_ == o.cells_;
  }
  bool operator!=(const OccupancyGrid& o) const { return !(*this == o); }

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  Pose2 origin_;
  std::string frame_id_ = "map";
  std::vector<CellState> cells_;
};

}  // namespace rteb
