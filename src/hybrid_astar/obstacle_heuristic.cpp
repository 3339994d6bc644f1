#include "obstacle_heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace rteb {
namespace hybrid_astar_detail {

void ObstacleHeuristic::Build(const CollisionChecker& checker, const MapBounds& bounds, double cell_m,
                              const Pose2& goal) {
  bounds_ = bounds;
  cos_ = std::cos(bounds.origin.theta());
  sin_ = std::sin(bounds.origin.theta());
  cell_m_ = cell_m;
  nx_ = std::max(1, static_cast<int>(std::ceil(bounds.width_m / cell_m - 1e-9)));
  ny_ = std::max(1, static_cast<int>(std::ceil(bounds.height_m / cell_m - 1e-9)));
  const std::size_t n = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  dist_.assign(n, std::numeric_limits<float>::infinity());
  blocked_.assign(n, 0);
  const double half_diagonal = cell_m * std::sqrt(0.5);
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      const Eigen::Vector2d c = bounds.origin.Transform({(i + 0.5) * cell_m, (j + 0.5) * cell_m});
      blocked_[static_cast<std::size_t>(j) * nx_ + i] = checker.RegionBlocked(c.x(), c.y(), half_diagonal) ? 1 : 0;
    }
  }
  const int g = CellOf(goal.x(), goal.y());
  if (g < 0) return;
  heap_.clear();
  dist_[static_cast<std::size_t>(g)] = 0.0f;
  heap_.push_back({0.0f, g});
  const auto greater = std::greater<std::pair<float, int>>();
  constexpr float kDiag = 1.41421356f;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), greater);
    const auto [d, c] = heap_.back();
    heap_.pop_back();
    if (d > dist_[static_cast<std::size_t>(c)]) continue;
    const int ci = c % nx_, cj = c / nx_;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const int ni = ci + di, nj = cj + dj;
        if (ni < 0 || nj < 0 || ni >= nx_ || nj >= ny_) continue;
        const int nc = nj * nx_ + ni;
        if (blocked_[static_cast<std::size_t>(nc)]) continue;
        const float nd = d + ((di != 0 && dj != 0) ? kDiag : 1.0f);
        if (nd < dist_[static_cast<std::size_t>(nc)]) {
          dist_[static_cast<std::size_t>(nc)] = nd;
          heap_.push_back({nd, nc});
          std::push_heap(heap_.begin(), heap_.end(), greater);
        }
      }
    }
  }
}

int ObstacleHeuristic::CellOf(double x_m, double y_m) const {
  const double dx = x_m - bounds_.origin.x(), dy = y_m - bounds_.origin.y();
  const double lx = cos_ * dx + sin_ * dy, ly = -sin_ * dx + cos_ * dy;
  const int i = static_cast<int>(std::floor(lx / cell_m_)), j = static_cast<int>(std::floor(ly / cell_m_));
  if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return -1;
  return j * nx_ + i;
}

double ObstacleHeuristic::Lookup(double x_m, double y_m) const {
  const int c = CellOf(x_m, y_m);
  if (c < 0) return std::numeric_limits<double>::infinity();
  const float d = dist_[static_cast<std::size_t>(c)];
  if (!std::isfinite(d)) return std::numeric_limits<double>::infinity();
  return std::max(0.0, (static_cast<double>(d) / 1.0824 - 2.0) * cell_m_);
}

double ObstacleHeuristic::Distance(double x_m, double y_m) const {
  const int c = CellOf(x_m, y_m);
  if (c < 0) return std::numeric_limits<double>::infinity();
  return static_cast<double>(dist_[static_cast<std::size_t>(c)]) * cell_m_;
}

void ShotBound::Build(const CollisionChecker& checker, const MapBounds& bounds, double cell_m, double step_m,
                      const Pose2& goal) {
  bounds_ = bounds;
  cos_ = std::cos(bounds.origin.theta());
  sin_ = std::sin(bounds.origin.theta());
  known_ = false;  // until the search below has run: Lower knows nothing
  // Cells covering the closed rectangle [0, width] x [0, height] (a position on the far border
  // lies in the last cell), at most kMaxCells of them: huge maps get coarser cells (any cell
  // with 0.99 cell > step gives a valid bound, only a weaker one).
  constexpr double kMaxCells = 4194304.0;
  if (!(std::isfinite(bounds.width_m) && std::isfinite(bounds.height_m) && cell_m > 0.0)) return;
  auto cells = [&bounds](double c) {
    return (std::floor(bounds.width_m / c) + 1.0) * (std::floor(bounds.height_m / c) + 1.0);
  };
  while (cells(cell_m) > kMaxCells) cell_m *= 2.0;
  cell_m_ = cell_m;
  per_hop_m_ = 0.99 * cell_m - step_m;
  if (!(per_hop_m_ > 0.0)) return;
  nx_ = static_cast<int>(std::floor(bounds.width_m / cell_m)) + 1;
  ny_ = static_cast<int>(std::floor(bounds.height_m / cell_m)) + 1;
  const std::size_t n = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  hops_.assign(n, -1);
  queue_.clear();
  // The goal's own cell first (its pose is free, so its cell is not blocked), then the rest
  // breadth-first; a cell's blocking test runs when the search first reaches it.
  const double dx = goal.x() - bounds.origin.x(), dy = goal.y() - bounds.origin.y();
  const double lx = cos_ * dx + sin_ * dy, ly = -sin_ * dx + cos_ * dy;
  const double fgi = std::floor(lx / cell_m), fgj = std::floor(ly / cell_m);
  if (!(fgi >= 0.0 && fgj >= 0.0 && fgi < nx_ && fgj < ny_)) return;  // the goal off the grid: nothing known
  const int gi = static_cast<int>(fgi), gj = static_cast<int>(fgj);
  known_ = true;
  std::vector<unsigned char>& tested = tested_;
  tested.assign(n, 0);
  const double half_diagonal = cell_m * std::sqrt(0.5);
  auto open = [&](int i, int j) {
    const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i);
    if (tested[c]) return false;
    tested[c] = 1;
    const Eigen::Vector2d centre = bounds.origin.Transform({(i + 0.5) * cell_m, (j + 0.5) * cell_m});
    return !checker.RegionBlocked(centre.x(), centre.y(), half_diagonal);
  };
  const int g = gj * nx_ + gi;
  tested[static_cast<std::size_t>(g)] = 1;
  hops_[static_cast<std::size_t>(g)] = 0;
  queue_.push_back(g);
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const int c = queue_[head];
    const int ci = c % nx_, cj = c / nx_, next = hops_[static_cast<std::size_t>(c)] + 1;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int ni = ci + di, nj = cj + dj;
        if (ni < 0 || nj < 0 || ni >= nx_ || nj >= ny_ || !open(ni, nj)) continue;
        const int nc = nj * nx_ + ni;
        hops_[static_cast<std::size_t>(nc)] = next;
        queue_.push_back(nc);
      }
    }
  }
}

double ShotBound::Lower(double x_m, double y_m) const {
  if (!known_) return -1.0;
  const double dx = x_m - bounds_.origin.x(), dy = y_m - bounds_.origin.y();
  const double lx = cos_ * dx + sin_ * dy, ly = -sin_ * dx + cos_ * dy;
  const double fi = std::floor(lx / cell_m_), fj = std::floor(ly / cell_m_);
  if (!(fi >= 0.0 && fj >= 0.0 && fi < nx_ && fj < ny_)) return -1.0;  // outside the grid: nothing known
  const int hops = hops_[static_cast<std::size_t>(fj) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(fi)];
  if (hops < 0) return std::numeric_limits<double>::infinity();
  return (hops - 2) * per_hop_m_;
}

}  // namespace hybrid_astar_detail
}  // namespace rteb
