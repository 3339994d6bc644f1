#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "rteb/core/angle.hpp"
#include "rteb/core/collision.hpp"
#include "rteb/core/footprint.hpp"
#include "rteb/core/occupancy_grid.hpp"
#include "rteb/core/pose2.hpp"

namespace rteb {

/// A global path: poses in the map frame, densely sampled, ending at the final goal.
using GlobalPath = std::vector<Pose2>;

/// Options of RouteFollower (paper section "Global path"; docs/DESIGN.md section 8).
struct RouteFollowerOptions {
  /// A waypoint closer than this to the robot counts as reached and its edge is skipped,
  /// metres (paper: 2.0). The final goal is never skipped.
  double skip_radius_m = 2.0;
  /// Spacing of the poses along the straight segments, metres.
  double spacing_m = 0.1;

  bool IsValid(std::string* why) const {
    if (!(std::isfinite(skip_radius_m) && skip_radius_m >= 0.0)) {
      if (why) *why = "RouteFollowerOptions: skip_radius_m must be finite and >= 0";
      return false;
    }
    if (!(std::isfinite(spacing_m) && spacing_m > 0.0)) {
      if (why) *why = "RouteFollowerOptions: spacing_m must be finite and > 0";
      return false;
    }
    return true;
  }
};

/// The paper's obstacle-agnostic global planner: straight lines from the robot through the
/// remaining waypoints of a topological route to the final goal. Every cycle it drops the
/// waypoints the robot has come within `skip_radius_m` of, so the path never leads back to a
/// waypoint already passed. Obstacles are ignored on purpose: the local planner deals with them.
///
/// Thread-safety: not thread-safe (it remembers the next waypoint); use one per planner.
class RouteFollower {
 public:
  using Options = RouteFollowerOptions;

  explicit RouteFollower(const Options& options = Options()) : options_(options) {}

  /// Starts a new route (waypoints in the map frame; the last one is the final goal, whose
  /// heading is the required arrival heading). Returns false, and leaves no route, when a
  /// waypoint is not finite.
  bool SetRoute(std::vector<Pose2> waypoints) {
    next_ = 0;
    route_.clear();
    for (const Pose2& w : waypoints)
      if (!w.IsFinite()) return false;
    route_ = std::move(waypoints);
    return true;
  }
  const std::vector<Pose2>& route() const { return route_; }
  /// Index of the next waypoint to be reached.
  std::size_t next_waypoint() const { return next_; }

  /// Most poses a path may have (a 1000 km route at the default spacing): a route beyond it is
  /// almost surely in another frame than the robot.
  static constexpr double kMaxPoses = 1e7;

  /// Advances past reached waypoints and returns the global path from `robot` to the goal.
  /// Empty when there is no route, when the robot's pose is not finite, and when the path
  /// would take more than kMaxPoses poses.
  GlobalPath Update(const Pose2& robot) {
    GlobalPath path;
    if (route_.empty() || !robot.IsFinite()) return path;
    while (next_ + 1 < route_.size() && Distance(robot, route_[next_]) < options_.skip_radius_m) ++next_;
    double poses = 1.0;
    Eigen::Vector2d from = robot.position();
    for (std::size_t k = next_; k < route_.size(); ++k) {
      poses += std::ceil((route_[k].position() - from).norm() / options_.spacing_m);
      from = route_[k].position();
    }
    if (!(poses <= kMaxPoses)) return path;
    path.reserve(static_cast<std::size_t>(poses));
    from = robot.position();
    for (std::size_t k = next_; k < route_.size(); ++k) {
      AppendSegment(from, route_[k].position(), &path);
      from = route_[k].position();
    }
    if (path.empty() || Distance(path.back(), route_.back()) > 1e-9) path.push_back(route_.back());
    path.back() = route_.back();  // arrive with the goal's heading
    return path;
  }

 private:
  // Samples [from, to) at the spacing, heading along the segment.
  void AppendSegment(const Eigen::Vector2d& from, const Eigen::Vector2d& to, GlobalPath* path) const {
    const Eigen::Vector2d d = to - from;
    const double len = d.norm();
    if (len < 1e-9) return;
    const double heading = std::atan2(d.y(), d.x());
    const int n = std::max(1, static_cast<int>(std::ceil(len / options_.spacing_m)));
    for (int i = 0; i < n; ++i) path->emplace_back(from + d * (static_cast<double>(i) / n), heading);
  }

  Options options_;
  std::vector<Pose2> route_;
  std::size_t next_ = 0;
};

/// The arc length along `path` (from its first pose) of the point of the polyline nearest to
/// `position`, among the points at arc length >= `min_s_m` and <= `max_s_m`; of equally near
/// points the first. 0 for a path of one pose.
inline double ProjectOntoPath(const GlobalPath& path, const Eigen::Vector2d& position, double min_s_m = 0.0,
                              double max_s_m = std::numeric_limits<double>::infinity()) {
  double best_s = std::max(0.0, std::min(min_s_m, max_s_m));
  double best_d2 = std::numeric_limits<double>::infinity();
  double s = 0.0;
  if (path.size() == 1) return 0.0;
  for (std::size_t i = 0; i + 1 < path.size() && s <= max_s_m; ++i) {
    const Eigen::Vector2d a = path[i].position();
    const Eigen::Vector2d d = path[i + 1].position() - a;
    const double length = d.norm();
    if (s + length >= min_s_m) {
      // The segment's part within [min_s, max_s], as a range of t in [0, 1].
      const double t_lo = length > 0.0 ? std::clamp((min_s_m - s) / length, 0.0, 1.0) : 0.0;
      const double t_hi = length > 0.0 ? std::clamp((max_s_m - s) / length, 0.0, 1.0) : 0.0;
      const double t_free = length > 0.0 ? (position - a).dot(d) / (length * length) : 0.0;
      const double t = std::clamp(t_free, t_lo, t_hi);
      const double d2 = (a + t * d - position).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best_s = s + t * length;
      }
    }
    s += length;
  }
  return best_s;
}

/// A local goal chosen along a global path: the pose, and its arc length along the path from
/// the point the scan started at.
struct LocalGoal {
  Pose2 pose;
  double length_m = 0.0;
};

/// The paper's "variable-length feasible global path": the farthest point of `path` that lies
/// inside the local map — at least `margin_m` from its edge — and where `is_free(pose)` holds,
/// scanning from arc length `from_s_m` (the robot's place along the path, ProjectOntoPath) for
/// at most `max_length_m`. The path is scanned at the map's resolution, between its poses too,
/// so a sparse path (two far-apart poses) gives a goal at the window's edge; headings between
/// two poses are interpolated. Empty when no point qualifies. The scan stops where the path
/// first leaves the window, so a path that leaves and re-enters it is cut there; points before
/// the path first enters the window (a robot within `margin_m` of the edge) are passed over
/// while they lie on the map, and a path that starts off the map finds nothing.
template <typename IsFree>
std::optional<LocalGoal> SelectLocalGoal(const GlobalPath& path, const OccupancyGrid& local_map, double margin_m,
                                         double from_s_m, double max_length_m, const IsFree& is_free) {
  std::optional<LocalGoal> best;
  if (path.empty()) return best;
  const double margin_cells = margin_m / local_map.resolution();
  const double step = local_map.resolution();
  auto within = [&local_map](const Eigen::Vector2d& g, double m) {
    return g.x() >= m && g.y() >= m && g.x() <= local_map.width() - m && g.y() <= local_map.height() - m;
  };
  bool entered = false;
  // One candidate; false when the scan ends there.
  auto consider = [&](const Pose2& pose, double length) {
    if (length > max_length_m) return false;
    const Eigen::Vector2d g = local_map.WorldToGrid(pose.position());
    if (!within(g, margin_cells)) return !entered && within(g, 0.0);  // still in the edge band it starts in
    entered = true;
    if (is_free(pose)) best = LocalGoal{pose, length};
    return true;
  };
  double s = 0.0;  // arc length at path[i]
  std::size_t i = 0;
  // The segment holding from_s, and the starting point on it.
  while (i + 1 < path.size() && s + Distance(path[i], path[i + 1]) < from_s_m) {
    s += Distance(path[i], path[i + 1]);
    ++i;
  }
  const double first_length = i + 1 < path.size() ? Distance(path[i], path[i + 1]) : 0.0;
  const double t0 = first_length > 0.0 ? std::clamp((from_s_m - s) / first_length, 0.0, 1.0) : 0.0;
  const double start_s = s + t0 * first_length;
  if (!consider(t0 > 0.0 ? InterpolatePose(path[i], path[i + 1], t0) : path[i], 0.0)) return best;
  for (; i + 1 < path.size(); ++i) {
    const double length = Distance(path[i], path[i + 1]);
    // Samples at most a cell apart, the segment's end pose exactly; the tolerance keeps a path
    // already sampled at the resolution to its own poses.
    const int n = std::max(1, static_cast<int>(std::ceil(length / step - 1e-6)));
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      const double at = s + t * length;
      if (at <= start_s) continue;
      if (!consider(k == n ? path[i + 1] : InterpolatePose(path[i], path[i + 1], t), at - start_s)) return best;
    }
    s += length;
  }
  return best;
}

/// SelectLocalGoal from the path's start with the exact footprint check against the local map.
inline std::optional<LocalGoal> SelectLocalGoal(const GlobalPath& path, const OccupancyGrid& local_map,
                                                const Footprint& footprint, double margin_m, double max_length_m,
                                                const CollisionPolicy& policy = CollisionPolicy()) {
  return SelectLocalGoal(path, local_map, margin_m, 0.0, max_length_m,
                         [&](const Pose2& p) { return !FootprintCollides(local_map, footprint, p, policy); });
}

}  // namespace rteb
