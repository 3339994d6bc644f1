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
#include "rteb/core/path.hpp"
#include "rteb/core/pose2.hpp"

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

/// The recovery world of the planner benchmark (benchmarks/planner, BM_PlannerCycle/recovery):
/// a 20 m x 20 m grid at 0.1 m with a 1 m thick wall across x = 9..10 m, open only for
/// 13.5 m <= y < 16 m; the robot at (6, 10, 0) and the local goal at (17, 10, 0). The path is
/// the recovery path rteb::Planner produced there (hybrid A* + smoother, recorded once so that the
/// TEB benchmark and tests do not move with those components): x m, y m, theta rad, direction.
struct RecoveryWorld {
  OccupancyGrid grid{200, 200, 0.1};
  Pose2 start{6.0, 10.0, 0.0};
  Pose2 goal{17, 10, 0};
  Path path;
  RecoveryWorld() {
    for (int y = 0; y < 200; ++y) {
      if (y >= 135 && y < 160) continue;
      for (int x = 90; x < 100; ++x) grid.Set(x, y, CellState::kOccupied);
    }
    static const double kPath[][4] = {
        {6.000000, 10.000000, 0.000000, 1},
        {6.274405, 10.022934, 0.167651, 1},
        {6.540917, 10.091530, 0.336856, 1},
        {6.796591, 10.206258, 0.509191, 1},
        {7.038087, 10.370267, 0.688885, 1},
        {7.260538, 10.590852, 0.882110, 1},
        {7.454601, 10.882099, 1.095569, 1},
        {7.593520, 11.248173, 1.330544, 1},
        {7.642810, 11.664621, 1.578964, 1},
        {7.586412, 12.082523, 1.827088, 1},
        {7.436411, 12.459785, 1.928974, 1},
        {7.313259, 12.810251, 1.804422, 1},
        {7.270268, 13.140804, 1.604714, 1},
        {7.289215, 13.448518, 1.419877, 1},
        {7.358727, 13.732149, 1.245115, 1},
        {7.470796, 13.989279, 1.077517, 1},
        {7.618476, 14.216897, 0.915537, 1},
        {7.795299, 14.412513, 0.758148, 1},
        {7.995799, 14.574809, 0.604147, 1},
        {8.216371, 14.703399, 0.451715, 1},
        {8.455574, 14.797726, 0.298362, 1},
        {8.713355, 14.855670, 0.141228, 1},
        {8.989539, 14.872635, 0.000583, 1},
        {9.280004, 14.855133, -0.076640, 1},
        {9.581509, 14.826983, -0.095307, 1},
        {9.890815, 14.796724, -0.105411, 1},
        {10.204684, 14.761008, -0.133914, 1},
        {10.519877, 14.711912, -0.187871, 1},
        {10.833155, 14.641456, -0.264656, 1},
        {11.141327, 14.543388, -0.355258, 1},
        {11.441867, 14.415462, -0.447363, 1},
        {11.733677, 14.258949, -0.531509, 1},
        {12.017237, 14.076910, -0.604053, 1},
        {12.293223, 13.872544, -0.665249, 1},
        {12.562309, 13.649049, -0.715940, 1},
        {12.825172, 13.409622, -0.757025, 1},
        {13.082489, 13.157461, -0.789331, 1},
        {13.334938, 12.895764, -0.813537, 1},
        {13.583196, 12.627727, -0.830140, 1},
        {13.827942, 12.356546, -0.839436, 1},
        {14.069855, 12.085418, -0.841509, 1},
        {14.309615, 11.817538, -0.836213, 1},
        {14.547902, 11.556102, -0.823158, 1},
        {14.785395, 11.304304, -0.801672, 1},
        {15.022778, 11.065339, -0.770776, 1},
        {15.260730, 10.842402, -0.729137, 1},
        {15.499934, 10.638688, -0.675062, 1},
        {15.741071, 10.457389, -0.606539, 1},
        {15.984826, 10.301701, -0.521428, 1},
        {16.231879, 10.174817, -0.417919, 1},
        {16.482914, 10.079931, -0.295362, 1},
        {16.738615, 10.020237, -0.153307, 1},
        {17.000000, 10.000000, -0.000000, 1}};
    for (const auto& p : kPath)
      path.poses.push_back({Pose2(p[0], p[1], p[2]), p[3] > 0.0 ? Direction::kForward : Direction::kReverse});
  }
};

}  // namespace teb_test
}  // namespace rteb
