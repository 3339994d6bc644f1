#include "obstacle_heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace rteb {
namespace hybrid_astar_detail {

namespace {

// `cell_m`, doubled until a grid of cells(cell_m) cells has at most 4 M of them (huge maps get
// coarser cells; the 2-D field and the shot bound stay valid, only weaker).
template <typename Cells>
double CappedCell(double cell_m, const Cells& cells) {
  constexpr double kMaxCells = 4194304.0;
  while (cells(cell_m) > kMaxCells) cell_m *= 2.0;
  return cell_m;
}

}  // namespace

void CellGrid::Reset(const MapBounds& bounds, double cell_m, int nx, int ny) {
  bounds_ = bounds;
  cos_ = std::cos(bounds.origin.theta());
  sin_ = std::sin(bounds.origin.theta());
  cell_m_ = cell_m;
  nx_ = nx;
  ny_ = ny;
}

int CellGrid::CellOf(double x_m, double y_m) const {
  const double dx = x_m - bounds_.origin.x(), dy = y_m - bounds_.origin.y();
  const double lx = cos_ * dx + sin_ * dy, ly = -sin_ * dx + cos_ * dy;
  const double fi = std::floor(lx / cell_m_), fj = std::floor(ly / cell_m_);
  if (!(fi >= 0.0 && fj >= 0.0 && fi < nx_ && fj < ny_)) return -1;
  return static_cast<int>(fj) * nx_ + static_cast<int>(fi);
}

bool CellGrid::Open(const CollisionChecker& checker, int i, int j) const {
  const Eigen::Vector2d c = bounds_.origin.Transform({(i + 0.5) * cell_m_, (j + 0.5) * cell_m_});
  return !checker.RegionBlocked(c.x(), c.y(), cell_m_ * std::sqrt(0.5));
}

void ObstacleHeuristic::Build(const CollisionChecker& checker, const MapBounds& bounds, double cell_m,
                              const Pose2& goal) {
  // (On coarser cells the distances stay lower bounds: Lookup's correction is in cells.)
  auto side = [](double length_m, double c) { return std::max(1.0, std::ceil(length_m / c - 1e-9)); };
  cell_m = CappedCell(cell_m, [&](double c) { return side(bounds.width_m, c) * side(bounds.height_m, c); });
  grid_.Reset(bounds, cell_m, static_cast<int>(side(bounds.width_m, cell_m)),
              static_cast<int>(side(bounds.height_m, cell_m)));
  const int nx = grid_.nx(), ny = grid_.ny();
  const std::size_t n = grid_.size();
  dist_.assign(n, std::numeric_limits<float>::infinity());
  blocked_.assign(n, 0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) blocked_[static_cast<std::size_t>(j) * nx + i] = grid_.Open(checker, i, j) ? 0 : 1;
  const int g = grid_.CellOf(goal.x(), goal.y());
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
    const int ci = c % nx, cj = c / nx;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const int ni = ci + di, nj = cj + dj;
        if (ni < 0 || nj < 0 || ni >= nx || nj >= ny) continue;
        const int nc = nj * nx + ni;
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

double ObstacleHeuristic::Lookup(double x_m, double y_m) const {
  const int c = grid_.CellOf(x_m, y_m);
  if (c < 0) return std::numeric_limits<double>::infinity();
  const float d = dist_[static_cast<std::size_t>(c)];
  if (!std::isfinite(d)) return std::numeric_limits<double>::infinity();
  return std::max(0.0, (static_cast<double>(d) / 1.0824 - 2.0) * grid_.cell_m());
}

double ObstacleHeuristic::Distance(double x_m, double y_m) const {
  const int c = grid_.CellOf(x_m, y_m);
  if (c < 0) return std::numeric_limits<double>::infinity();
  return static_cast<double>(dist_[static_cast<std::size_t>(c)]) * grid_.cell_m();
}

void ShotBound::Build(const CollisionChecker& checker, const MapBounds& bounds, double cell_m, double step_m,
                      const Pose2& goal) {
  known_ = false;  // until the search below has run: Lower knows nothing
  // Cells covering the closed rectangle [0, width] x [0, height] (a position on the far border
  // lies in the last cell), capped in number (any cell with 0.99 cell > step gives a valid
  // bound, only a weaker one).
  if (!(std::isfinite(bounds.width_m) && std::isfinite(bounds.height_m) && cell_m > 0.0)) return;
  cell_m = CappedCell(cell_m, [&bounds](double c) {
    return (std::floor(bounds.width_m / c) + 1.0) * (std::floor(bounds.height_m / c) + 1.0);
  });
  per_hop_m_ = 0.99 * cell_m - step_m;
  if (!(per_hop_m_ > 0.0)) return;
  grid_.Reset(bounds, cell_m, static_cast<int>(std::floor(bounds.width_m / cell_m)) + 1,
              static_cast<int>(std::floor(bounds.height_m / cell_m)) + 1);
  const int g = grid_.CellOf(goal.x(), goal.y());
  if (g < 0) return;  // the goal off the grid: nothing known
  known_ = true;
  // The goal's own cell first (its pose is free, so its cell is open), then the rest
  // breadth-first; a cell's blocking test runs when the search first reaches it.
  const int nx = grid_.nx(), ny = grid_.ny();
  hops_.assign(grid_.size(), kUnreached);
  queue_.clear();
  hops_[static_cast<std::size_t>(g)] = 0;
  queue_.push_back(g);
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const int c = queue_[head];
    const int ci = c % nx, cj = c / nx, next = hops_[static_cast<std::size_t>(c)] + 1;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int ni = ci + di, nj = cj + dj;
        if (ni < 0 || nj < 0 || ni >= nx || nj >= ny) continue;
        int& hops = hops_[static_cast<std::size_t>(nj * nx + ni)];
        if (hops != kUnreached) continue;  // reached, or found blocked, before
        if (!grid_.Open(checker, ni, nj)) {
          hops = kBlocked;
          continue;
        }
        hops = next;
        queue_.push_back(nj * nx + ni);
      }
    }
  }
}

double ShotBound::Lower(double x_m, double y_m) const {
  if (!known_) return -1.0;
  const int c = grid_.CellOf(x_m, y_m);
  if (c < 0) return -1.0;  // outside the grid: nothing known
  const int hops = hops_[static_cast<std::size_t>(c)];
  if (hops < 0) return std::numeric_limits<double>::infinity();  // unreached or blocked
  return (hops - 2) * per_hop_m_;
}

}  // namespace hybrid_astar_detail
}  // namespace rteb
