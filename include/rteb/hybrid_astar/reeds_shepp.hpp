#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "rteb/core/path.hpp"
#include "rteb/core/pose2.hpp"
#include "rteb/hybrid_astar/export.hpp"

namespace rteb {

/// The kind of one Reeds–Shepp segment: a left arc, a straight line or a right arc, all at
/// the minimum turning radius.
enum class ReedsSheppSegmentType : std::uint8_t { kLeft, kStraight, kRight };

/// "L", "S" or "R".
RTEB_HYBRID_ASTAR_EXPORT const char* ToString(ReedsSheppSegmentType type);

/// One segment of a Reeds–Shepp path.
struct ReedsSheppSegment {
  ReedsSheppSegmentType type = ReedsSheppSegmentType::kStraight;
  /// Signed length along the rear-axle path, metres; negative drives backwards.
  double length_m = 0.0;
};

/// A Reeds–Shepp path: up to five segments driven one after the other from a start pose.
struct ReedsSheppPath {
  /// The segments in driving order; only the first `num_segments` are used.
  std::array<ReedsSheppSegment, 5> segments{};
  int num_segments = 0;
  /// Sum of |segment length|, metres (infinite for the empty, invalid path).
  double length_m = 0.0;
  /// Turning radius the path was built for, metres.
  double turning_radius_m = 1.0;

  /// True when the path has at least one segment and a finite length.
  bool valid() const { return num_segments > 0; }
  /// The word, e.g. "L+R-S-L-" (letter and driving direction of each non-empty segment).
  RTEB_HYBRID_ASTAR_EXPORT std::string Word() const;
  /// Number of changes of driving direction between consecutive non-empty segments.
  RTEB_HYBRID_ASTAR_EXPORT int DirectionChanges() const;
  /// The signed curvature of segment `i`, 1/m.
  RTEB_HYBRID_ASTAR_EXPORT double Curvature(int i) const;
};

/// Shortest paths for a car that drives forwards and backwards with a bounded turning radius,
/// after J. A. Reeds and L. A. Shepp, "Optimal paths for a car that goes both forwards and
/// backwards", Pacific Journal of Mathematics 145(2), 1990. Our own implementation of the
/// closed-form solutions of the paper's section 8 for its nine families of words, extended to
/// all 48 words by the paper's symmetries (time flip, reflection and, for the families that are
/// not self-symmetric, backwards traversal).
///
/// Poses are rear-axle poses in any common frame (the result is frame-independent). The class
/// is immutable and safe to use from several threads.
class RTEB_HYBRID_ASTAR_EXPORT ReedsShepp {
 public:
  /// Throws std::invalid_argument unless `turning_radius_m` is finite and > 0.
  explicit ReedsShepp(double turning_radius_m);

  double turning_radius_m() const { return radius_; }

  /// The shortest path from `from` to `to` (always exists for finite poses). For non-finite
  /// poses the result is not valid().
  ReedsSheppPath Shortest(const Pose2& from, const Pose2& to) const;
  /// Shortest(), unless some path is no longer than `limit_m`: the words are tried in a fixed
  /// order, and the first one found no longer than the limit is returned at once with *within
  /// true (its length then bounds the distance from above; it need not be the shortest). With
  /// *within false the result is Shortest()'s. For a caller that only needs to know whether the
  /// distance exceeds a limit, and the shortest path when it does.
  ReedsSheppPath ShortestUnlessWithin(const Pose2& from, const Pose2& to, double limit_m, bool* within) const;
  /// Length of the shortest path, metres (+infinity for non-finite poses).
  double Distance(const Pose2& from, const Pose2& to) const;
  /// Every word that has a solution for this pose pair (one path per solvable word, up to 48),
  /// for inspection and brute-force checks. Shortest() is the shortest of these.
  std::vector<ReedsSheppPath> AllPaths(const Pose2& from, const Pose2& to) const;

  /// The pose reached after driving `distance_m` (0 <= distance_m <= length_m, measured along
  /// the path, regardless of direction) of `path` from `from`.
  static Pose2 PoseAt(const Pose2& from, const ReedsSheppPath& path, double distance_m);
  /// The end pose of `path` driven from `from` (exact arc equations).
  static Pose2 EndPose(const Pose2& from, const ReedsSheppPath& path);
  /// Appends poses along `path` from `from`, at most `spacing_m` apart along the path, with the
  /// direction of the segment that leaves each pose. The start pose is appended only when
  /// `include_start` is true; the end pose is always appended and carries the direction of the
  /// last segment.
  static void Sample(const Pose2& from, const ReedsSheppPath& path, double spacing_m, bool include_start,
                     std::vector<PathPose>* out);

 private:
  double radius_;
};

}  // namespace rteb
