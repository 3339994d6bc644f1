#pragma once

#include <cmath>
#include <ostream>

#include <Eigen/Core>

#include "rteb/core/angle.hpp"

namespace rteb {

/// A planar pose (x, y in metres, heading theta in radians) — an element of SE(2).
///
/// The heading is always wrapped to (-pi, pi]: every constructor and setter wraps it, so two
/// poses that describe the same heading compare equal field by field. When a pose is read as a
/// transform, `a * b` composes "b expressed in a's frame" into the frame a is expressed in.
class Pose2 {
 public:
  /// The identity pose.
  Pose2() = default;
  /// A pose at (x_m, y_m) with heading theta_rad (wrapped).
  Pose2(double x_m, double y_m, double theta_rad)
      : x_(x_m), y_(y_m), theta_(WrapAngle(theta_rad)) {}
  /// A pose at `position_m` with heading theta_rad (wrapped).
  Pose2(const Eigen::Vector2d& position_m, double theta_rad)
      : Pose2(position_m.x(), position_m.y(), theta_rad) {}

  double x() const { return x_; }
  double y() const { return y_; }
  /// Heading in (-pi, pi].
  double theta() const { return theta_; }
  Eigen::Vector2d position() const { return {x_, y_}; }
  /// Unit vector along the heading.
  Eigen::Vector2d heading() const { return {std::cos(theta_), std::sin(theta_)}; }

  void set_x(double x_m) { x_ = x_m; }
  void set_y(double y_m) { y_ = y_m; }
  void set_theta(double theta_rad) { theta_ = WrapAngle(theta_rad); }

  /// True when x, y and theta are all finite.
  bool IsFinite() const { return std::isfinite(x_) && std::isfinite(y_) && std::isfinite(theta_); }

  /// SE(2) composition: `(*this) * other`, `other` given in this pose's frame.
  Pose2 operator*(const Pose2& other) const {
    const double c = std::cos(theta_), s = std::sin(theta_);
    return {x_ + c * other.x_ - s * other.y_, y_ + s * other.x_ + c * other.y_,
            theta_ + other.theta_};
  }
  /// The inverse transform: `p.Inverse() * p` is the identity.
  Pose2 Inverse() const {
    const double c = std::cos(theta_), s = std::sin(theta_);
    return {-c * x_ - s * y_, s * x_ - c * y_, -theta_};
  }
  /// Maps a point given in this pose's frame into the parent frame.
  Eigen::Vector2d Transform(const Eigen::Vector2d& point_in_pose) const {
    const double c = std::cos(theta_), s = std::sin(theta_);
    return {x_ + c * point_in_pose.x() - s * point_in_pose.y(),
            y_ + s * point_in_pose.x() + c * point_in_pose.y()};
  }
  /// Maps a point given in the parent frame into this pose's frame.
  Eigen::Vector2d InverseTransform(const Eigen::Vector2d& point_in_parent) const {
    const double c = std::cos(theta_), s = std::sin(theta_);
    const double dx = point_in_parent.x() - x_, dy = point_in_parent.y() - y_;
    return {c * dx + s * dy, -s * dx + c * dy};
  }

  bool operator==(const Pose2& o) const { return x_ == o.x_ && y_ == o.y_ && theta_ == o.theta_; }
  bool operator!=(const Pose2& o) const { return !(*this == o); }

 private:
  double x_ = 0.0;
  double y_ = 0.0;
  double theta_ = 0.0;
};

/// Euclidean distance between two poses' positions, in metres.
inline double Distance(const Pose2& a, const Pose2& b) { return std::hypot(a.x() - b.x(), a.y() - b.y()); }

/// True when `a` lies within `position_m` of `b` and its heading within `heading_rad` of b's.
inline bool WithinTolerance(const Pose2& a, const Pose2& b, double position_m, double heading_rad) {
  return Distance(a, b) <= position_m && std::abs(AngleDiff(a.theta(), b.theta())) <= heading_rad;
}

/// The pose interpolated between a and b at fraction t in [0, 1]: position linear, heading along
/// the shorter arc.
inline Pose2 InterpolatePose(const Pose2& a, const Pose2& b, double t) {
  return Pose2(a.x() + t * (b.x() - a.x()), a.y() + t * (b.y() - a.y()), a.theta() + t * AngleDiff(b.theta(), a.theta()));
}

inline std::ostream& operator<<(std::ostream& os, const Pose2& p) {
  return os << "(" << p.x() << ", " << p.y() << ", " << p.theta() << ")";
}

}  // namespace rteb
