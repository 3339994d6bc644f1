#pragma once

#include <Eigen/Core>

namespace rteb {

/// A continuous scalar field over the plane, in a map frame: the interface through which the
/// planners read clearance (distance to the nearest obstacle, metres) and the Voronoi field
/// without depending on how the field is stored. rteb::voronoi's DistanceMap provides both;
/// tests may use analytic fields (round or box obstacles).
///
/// Implementations must be safe to call concurrently from several threads (const, no caches),
/// must accept any finite (x, y) — also outside the map, under a documented policy — and must be
/// continuous, with a gradient that is the derivative of the value wherever that exists.
class Field2D {
 public:
  virtual ~Field2D() = default;

  /// The field's value at the world point (x_m, y_m); when `gradient` is not null it receives
  /// (d value / dx, d value / dy).
  virtual double Evaluate(double x_m, double y_m, Eigen::Vector2d* gradient) const = 0;

  /// The value alone.
  double operator()(double x_m, double y_m) const { return Evaluate(x_m, y_m, nullptr); }
};

}  // namespace rteb
