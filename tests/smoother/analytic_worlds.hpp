#pragma once

// Analytic worlds for the smoother's tests: an occupancy grid with the matching clearance
// (d_obs) and Voronoi field (F_v = A * S * R, the paper's form) written in closed form, so the
// smoother can be tested before, and independently of, rteb::voronoi's DistanceMap.

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "rteb/core/field2d.hpp"
#include "rteb/core/occupancy_grid.hpp"
#include "rteb/core/path.hpp"

namespace rteb {
namespace smoother_testing {

// A scalar distance with its gradient.
struct DistanceSample {
  double value = 0.0;
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
};

using DistanceFunction = std::function<DistanceSample(double x, double y)>;

// A Field2D from a closed-form function.
class FunctionField final : public Field2D {
 public:
  explicit FunctionField(DistanceFunction f) : f_(std::move(f)) {}
  double Evaluate(double x_m, double y_m, Eigen::Vector2d* gradient) const override {
    const DistanceSample s = f_(x_m, y_m);
    if (gradient != nullptr) *gradient = s.gradient;
    return s.value;
  }

 private:
  DistanceFunction f_;
};

// The paper's Voronoi field F_v = A S R, A = 1 - (d/d_max)^2 (0 beyond d_max),
// S = lambda_v / (lambda_v + d), R = d_vor / (d + d_vor), with its gradient by the chain rule.
inline DistanceSample VoronoiFieldOf(const DistanceSample& d, const DistanceSample& dv, double d_max,
                                     double lambda_v) {
  DistanceSample out;
  if (d.value >= d_max) return out;
  if (d.value + dv.value <= 0.0) {  // inside an obstacle: the field's maximum, flat
    out.value = 1.0;
    return out;
  }
  const double a = 1.0 - (d.value / d_max) * (d.value / d_max);
  const Eigen::Vector2d ga = -2.0 * d.value / (d_max * d_max) * d.gradient;
  const double s = lambda_v / (lambda_v + d.value);
  const Eigen::Vector2d gs = -lambda_v / ((lambda_v + d.value) * (lambda_v + d.value)) * d.gradient;
  const double den = d.value + dv.value;
  const double r = dv.value / den;
  const Eigen::Vector2d gr = (dv.gradient * den - dv.value * (d.gradient + dv.gradient)) / (den * den);
  out.value = a * s * r;
  out.gradient = ga * s * r + a * gs * r + a * s * gr;
  return out;
}

// A straight corridor along x: walls (occupied cells) below y_lo and above y_hi, free between.
// The Voronoi edge is the centre line (or `voronoi_y` when given, to build an inconsistent
// field on purpose).
struct CorridorWorld {
  double y_lo = 1.0;
  double y_hi = 5.0;
  double d_max = 2.5;
  double lambda_v = 1.0;
  OccupancyGrid grid;
  FunctionField clearance;
  FunctionField voronoi;

  CorridorWorld(const CorridorWorld&) = delete;  // the fields point back at this object
  CorridorWorld& operator=(const CorridorWorld&) = delete;

  explicit CorridorWorld(double voronoi_y = 3.0, double length_m = 20.0)
      : grid(static_cast<int>(std::lround(length_m / 0.05)), 120, 0.05),
        clearance([this](double, double y) { return Clearance(y); }),
        voronoi([this, voronoi_y](double, double y) {
          DistanceSample dv;
          dv.value = std::abs(y - voronoi_y);
          dv.gradient = Eigen::Vector2d(0.0, y >= voronoi_y ? 1.0 : -1.0);
          return VoronoiFieldOf(Clearance(y), dv, d_max, lambda_v);
        }) {
    for (int j = 0; j < grid.height(); ++j) {
      const double yc = (j + 0.5) * grid.resolution();
      if (yc < y_lo || yc > y_hi)
        for (int i = 0; i < grid.width(); ++i) grid.Set(i, j, CellState::kOccupied);
    }
  }

  DistanceSample Clearance(double y) const {
    DistanceSample d;
    const double below = y - y_lo, above = y_hi - y;
    if (below <= 0.0 || above <= 0.0) return d;
    d.value = std::min(below, above);
    d.gradient = Eigen::Vector2d(0.0, below <= above ? 1.0 : -1.0);
    return d;
  }
};

// Open space: a free grid, F_v = 0 and a large constant clearance.
struct OpenWorld {
  OccupancyGrid grid{400, 400, 0.1, Pose2(-20.0, -20.0, 0.0)};
  FunctionField clearance{[](double, double) {
    DistanceSample d;
    d.value = 10.0;
    return d;
  }};
  FunctionField voronoi{[](double, double) { return DistanceSample(); }};
};

// A path through `points` driven in `direction`, headings along the central differences
// (against the motion when reversing).
inline Path PathThrough(const std::vector<Eigen::Vector2d>& points, Direction direction) {
  Path path;
  const std::size_t n = points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d d = points[std::min(i + 1, n - 1)] - points[i == 0 ? 0 : i - 1];
    double heading = std::atan2(d.y(), d.x());
    if (direction == Direction::kReverse) heading += 3.14159265358979323846;
    path.poses.push_back({Pose2(points[i], heading), direction});
  }
  return path;
}

// A zig-zag along x from x0 to x1 (step dx), y = y_mid + amplitude * triangle(x - x0) with
// period `period`, starting upwards at y_mid.
inline std::vector<Eigen::Vector2d> ZigZag(double x0, double x1, double dx, double y_mid, double amplitude,
                                           double period) {
  std::vector<Eigen::Vector2d> pts;
  const int n = static_cast<int>(std::lround((x1 - x0) / dx));
  for (int i = 0; i <= n; ++i) {
    const double x = x0 + i * dx;
    const double phase = std::fmod((x - x0) / period + 0.25, 1.0);  // 0.25 -> rising through the middle
    const double tri = phase < 0.5 ? 4.0 * phase - 1.0 : 3.0 - 4.0 * phase;
    pts.emplace_back(x, y_mid + amplitude * tri);
  }
  return pts;
}

}  // namespace smoother_testing
}  // namespace rteb
