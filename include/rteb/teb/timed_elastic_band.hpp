#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "rteb/core/path.hpp"
#include "rteb/core/pose2.hpp"
#include "rteb/core/result.hpp"
#include "rteb/core/trajectory.hpp"
#include "rteb/teb/export.hpp"
#include "rteb/teb/teb_options.hpp"

namespace rteb {

/// A timed elastic band (Rösmann et al. 2012): poses s_0..s_n of the rear-axle centre in the
/// planning (map) frame and the time intervals Delta T_0..Delta T_{n-1} > 0 between them,
/// Delta T_i being the time from s_i to s_{i+1}. s_0 is the robot's pose, s_n the local goal.
///
/// The state is stored as plain arrays (x, y, theta) and doubles so that the optimiser can hand
/// them to Ceres as parameter blocks without copies; headings inside the band are not required
/// to be wrapped (Pose() wraps them). The signed speed of segment i is |d_i| / Delta T_i with the
/// sign of d_i . (cos theta_i, sin theta_i): positive when the robot drives forwards.
///
/// Thread-safety: const methods may run concurrently; mutation needs exclusive access.
class RTEB_TEB_EXPORT TimedElasticBand {
 public:
  /// The raw state of one pose: x (m), y (m), theta (rad, possibly unwrapped).
  using PoseState = std::array<double, 3>;

  /// An empty band.
  TimedElasticBand() = default;

  /// True when the band holds no pose.
  bool empty() const { return poses_.empty(); }
  /// Number of poses n + 1 (start and goal included).
  int PoseCount() const { return static_cast<int>(poses_.size()); }
  /// Number of time intervals n (PoseCount() - 1, or 0 when empty).
  int SegmentCount() const { return static_cast<int>(dts_.size()); }

  /// Pose i (heading wrapped), 0 <= i < PoseCount().
  Pose2 pose(int i) const;
  /// Delta T_i in seconds, 0 <= i < SegmentCount().
  double dt(int i) const { return dts_[static_cast<std::size_t>(i)]; }
  /// The first pose (the robot's).
  Pose2 start() const { return pose(0); }
  /// The last pose (the local goal).
  Pose2 goal() const { return pose(PoseCount() - 1); }

  /// Mutable raw state of pose i, for the optimiser (3 doubles, stable until the band is resized).
  double* mutable_pose_data(int i) { return poses_[static_cast<std::size_t>(i)].data(); }
  /// Mutable Delta T_i, for the optimiser (stable until the band is resized).
  double* mutable_dt_data(int i) { return &dts_[static_cast<std::size_t>(i)]; }
  /// Raw state of pose i.
  const PoseState& pose_state(int i) const { return poses_[static_cast<std::size_t>(i)]; }
  /// Overwrites pose i.
  void set_pose(int i, const Pose2& p) { poses_[static_cast<std::size_t>(i)] = {p.x(), p.y(), p.theta()}; }
  /// Overwrites Delta T_i, seconds.
  void set_dt(int i, double dt_s) { dts_[static_cast<std::size_t>(i)] = dt_s; }

  /// Removes every pose and interval.
  void Clear();
  /// Reserves room for `poses` poses, so that the data pointers stay valid while the band grows
  /// up to that size (the optimiser reserves max_samples).
  void Reserve(int poses);

  /// A straight line from `start` to `goal` (TEB's initTrajectoryToGoal): intermediate poses are
  /// evenly spaced about dt_ref * max_speed apart (at least min_samples poses, at most
  /// max_samples: a goal farther away gets longer segments) and oriented
  /// along the line, forwards — or backwards when the goal lies behind the start, the model can
  /// reverse and allow_init_with_backwards_motion is set. Start and goal keep their headings.
  /// Each interval is the time the segment needs at the speed and yaw-rate limits.
  void InitStraightLine(const Pose2& start, const Pose2& goal, const TebOptions& options);

  /// A band through a given path *with* its orientations and driving directions (the recovery
  /// path from hybrid A* and the smoother): `start` replaces the path's first pose and `goal`
  /// its last; the path is thinned to about dt_ref * max_speed between poses, keeping every cusp,
  /// and further (longer steps) when that would take more than max_samples poses.
  /// Intervals come from the speed limit of each pose's direction and the yaw-rate limit. Fails
  /// (band unchanged) when the path is empty, holds a non-finite pose, or has more cusps than
  /// max_samples - 2.
  Status InitFromPath(const Pose2& start, const Pose2& goal, const Path& path, const TebOptions& options);

  /// TEB's auto-resize: intervals longer than dt_ref + hysteresis are split (a pose inserted
  /// half-way) while PoseCount() < max_samples — unless the halves would be shorter than
  /// dt_ref - hysteresis (a hysteresis below dt_ref / 3), which would merge them again and so on
  /// for ever —, intervals shorter than dt_ref - hysteresis are
  /// merged with their successor (the pose between them removed) while PoseCount() > min_samples,
  /// repeated until nothing changes (bounded). Returns the number of splits plus merges.
  int AutoResize(double dt_ref_s, double dt_hysteresis_s, int min_samples, int max_samples);

  /// Warm start: finds the pose nearest to `new_start` among the first `lookahead_poses` + 1
  /// poses (stopping when distances grow again), removes the poses before it (keeping at least
  /// `min_samples` poses), and re-anchors the first pose at `new_start`. Returns the number of
  /// poses removed; `anchor_distance_m` (may be null) receives the distance from `new_start` to
  /// the pose it replaced (0 for an empty band).
  int PruneAndReanchor(const Pose2& new_start, int lookahead_poses, int min_samples,
                       double* anchor_distance_m = nullptr);

  /// Moves the last pose to `goal`.
  void SetGoal(const Pose2& goal) { set_pose(PoseCount() - 1, goal); }

  /// Wraps every heading into (-pi, pi].
  void WrapHeadings();

  /// True when every coordinate and interval is finite.
  bool IsFinite() const;

  /// Sum of the intervals, seconds.
  double TotalTime() const;
  /// Sum of the segment lengths, metres.
  double Length() const;
  /// Length of segment i, metres.
  double SegmentLength(int i) const;
  /// Signed speed of segment i (negative = reversing), m/s.
  double SegmentSpeed(int i) const;
  /// Yaw rate of segment i, rad/s.
  double SegmentAngularSpeed(int i) const;
  /// Turning radius of segment i: the radius of the circle through both poses tangent to their
  /// headings, |d| / (2 |sin(Delta theta / 2)|), metres; +infinity for a straight segment.
  double SegmentTurningRadius(int i) const;

  /// Slows every segment that drives faster than its limit (`max_forward_mps` forwards,
  /// `max_reverse_mps` backwards) down to that limit by lengthening its time interval; the poses
  /// are not moved, so the path and every turning radius stay as they are. A limit <= 0 leaves
  /// that direction alone (a forbidden gear is not fixed by driving slower). Returns the number of
  /// segments lengthened.
  int LimitSegmentSpeeds(double max_forward_mps, double max_reverse_mps);

  /// The band as a timed trajectory: point i carries pose i, the time since the start, and the
  /// signed speed and yaw rate of segment i (the last point: `goal_v_mps`, `goal_omega_radps`).
  Trajectory ToTrajectory(double goal_v_mps = 0.0, double goal_omega_radps = 0.0) const;

 private:
  void InsertPose(int index, const PoseState& p);

  std::vector<PoseState> poses_;
  std::vector<double> dts_;
};

}  // namespace rteb
