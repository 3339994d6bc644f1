#pragma once

// Scenario fixtures shared by the rteb::teb tests and benchmarks: analytic clearance fields
// (exact distance to round obstacles) and their rasterised occupancy grids.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "rteb/core/field2d.hpp"
#include "rteb/core/occupancy_grid.hpp"

namespace rteb {
namespace teb_test {

/// A round obstacle in the map frame.
struct Disc {
  Eigen::Vector2d center_m;
  double radius_m;
};

/// Exact clearance to a set of discs: min_k (|p - c_k| - r_k), negative inside a disc, with
/// the gradient of the nearest disc. Without discs the clearance is a constant 100 m.
class DiscField final : public Field2D {
 public:
  explicit DiscField(std::vector<Disc> discs) : discs_(std::move(discs)) {}
  double Evaluate(double x_m, double y_m, Eigen::Vector2d* gradient) const override {
    double best = 100.0;
    Eigen::Vector2d best_grad = Eigen::Vector2d::Zero();
    for (const Disc& d : discs_) {
      const Eigen::Vector2d v(x_m - d.center_m.x(), y_m - d.center_m.y());
      const double n = v.norm();
      const double dist = n - d.radius_m;
      if (dist < best) {
        best = dist;
        best_grad = n > 1e-12 ? Eigen::Vector2d(v / n) : Eigen::Vector2d(1.0, 0.0);
      }
    }
    if (gradient) *gradient = best_grad;
    return best;
  }
  const std::vector<Disc>& discs() const { return discs_; }

 private:
  std::vector<Disc> discs_;
};

/// An axis-aligned box obstacle [min, max] in the map frame.
struct Box {
  Eigen::Vector2d min_m;
  Eigen::Vector2d max_m;
};

/// Exact signed clearance to a set of boxes (negative inside), with gradient; 100 m without
/// boxes.
class BoxField final : public Field2D {
 public:
  explicit BoxField(std::vector<Box> boxes) : boxes_(std::move(boxes)) {}
  double Evaluate(double x_m, double y_m, Eigen::Vector2d* gradient) const override {
    double best = 100.0;
    Eigen::Vector2d best_grad = Eigen::Vector2d::Zero();
    const Eigen::Vector2d p(x_m, y_m);
    for (const Box& b : boxes_) {
      const Eigen::Vector2d closest = p.cwiseMax(b.min_m).cwiseMin(b.max_m);
      const Eigen::Vector2d v = p - closest;
      double dist;
      Eigen::Vector2d grad;
      if (v.squaredNorm() > 0.0) {
        dist = v.norm();
        grad = v / dist;
      } else {
        // Inside: distance to the nearest face, negative.
        const double faces[4] = {p.x() - b.min_m.x(), b.max_m.x() - p.x(), p.y() - b.min_m.y(), b.max_m.y() - p.y()};
        const Eigen::Vector2d dirs[4] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
        int k = 0;
        for (int i = 1; i < 4; ++i)
          if (faces[i] < faces[k]) k = i;
        dist = -faces[k];
        grad = dirs[k];
      }
      if (dist < best) {
        best = dist;
        best_grad = grad;
      }
    }
    if (gradient) *gradient = best_grad;
    return best;
  }

 private:
  std::vector<Box> boxes_;
};

/// Marks every cell whose centre lies inside a box as occupied.
inline void RasterizeBoxes(const std::vector<Box>& boxes, OccupancyGrid* grid) {
  for (int y = 0; y < grid->height(); ++y) {
    for (int x = 0; x < grid->width(); ++x) {
      const Eigen::Vector2d c = grid->CellCenter(x, y);
      for (const Box& b : boxes) {
        if (c.x() >= b.min_m.x() && c.x() <= b.max_m.x() && c.y() >= b.min_m.y() && c.y() <= b.max_m.y()) {
          grid->Set(x, y, CellState::kOccupied);
          break;
        }
      }
    }
  }
}

/// Marks every cell whose centre lies inside a disc as occupied.
inline void RasterizeDiscs(const std::vector<Disc>& discs, OccupancyGrid* grid) {
  for (int y = 0; y < grid->height(); ++y) {
    for (int x = 0; x < grid->width(); ++x) {
      const Eigen::Vector2d c = grid->CellCenter(x, y);
      for (const Disc& d : discs) {
        if ((c - d.center_m).norm() <= d.radius_m) {
          grid->Set(x, y, CellState::kOccupied);
          break;
        }
      }
    }
  }
}

/// The benchmark world: 20 m x 20 m at 0.1 m with `count` scattered round obstacles (radius
/// 0.3..0.7 m, seeded), none within 1.5 m of the start (1.5, 1.5) or the goal (18.5, 18.5).
inline std::vector<Disc> ScatteredDiscs(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(1.0, 19.0), rad(0.3, 0.7);
  std::vector<Disc> discs;
  const Eigen::Vector2d start(1.5, 1.5), goal(18.5, 18.5);
  while (static_cast<int>(discs.size()) < count) {
    const Disc d{Eigen::Vector2d(pos(rng), pos(rng)), rad(rng)};
    if ((d.center_m - start).norm() < 1.5 + d.radius_m || (d.center_m - goal).norm() < 1.5 + d.radius_m) continue;
    discs.push_back(d);
  }
  return discs;
}

}  // namespace teb_test
}  // namespace rteb
