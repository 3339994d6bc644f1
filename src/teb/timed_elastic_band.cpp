#include "rteb/teb/timed_elastic_band.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rteb/core/angle.hpp"

namespace rteb {
namespace {

// The time a segment needs at the speed and yaw-rate limits (TEB's estimateDeltaT), seconds.
double EstimateDt(double length_m, double dtheta_rad, double speed_limit_mps, const TebOptions& o) {
  const double by_speed = speed_limit_mps > 0.0 ? length_m / speed_limit_mps : 0.0;
  const double by_turn = std::abs(dtheta_rad) / o.max_angular_speed_radps;
  return std::max({by_speed, by_turn, o.min_dt_s});
}

}  // namespace

Pose2 TimedElasticBand::pose(int i) const {
  const PoseState& p = poses_[static_cast<std::size_t>(i)];
  return Pose2(p[0], p[1], p[2]);
}

void TimedElasticBand::Clear() {
  poses_.clear();
  dts_.clear();
}

void TimedElasticBand::Reserve(int poses) {
  poses_.reserve(static_cast<std::size_t>(std::max(poses, 0)));
  dts_.reserve(static_cast<std::size_t>(std::max(poses, 0)));
}

void TimedElasticBand::InsertPose(int index, const PoseState& p) {
  poses_.insert(poses_.begin() + index, p);
}

void TimedElasticBand::InitStraightLine(const Pose2& start, const Pose2& goal, const TebOptions& o) {
  Clear();
  const Eigen::Vector2d d = goal.position() - start.position();
  const double dist = d.norm();
  const bool backwards = o.allow_init_with_backwards_motion && o.model.max_reverse_speed_mps > 0.0 &&
                         d.dot(start.heading()) < 0.0;
  const double speed = backwards ? o.model.max_reverse_speed_mps : o.model.max_speed_mps;
  const double step = o.dt_ref_s * speed;
  // At most max_samples poses (a far goal gets longer segments; the double keeps a huge
  // distance from overflowing the int).
  const int segments = std::max(
      {o.min_samples - 1, 1, static_cast<int>(std::min(std::ceil(dist / step), o.max_samples - 1.0))});
  const double line_heading = dist > 1e-9 ? std::atan2(d.y(), d.x()) + (backwards ? kPi : 0.0) : 0.0;
  poses_.push_back({start.x(), start.y(), start.theta()});
  for (int k = 1; k < segments; ++k) {
    const double t = static_cast<double>(k) / segments;
    const double heading = dist > 1e-9 ? line_heading : start.theta() + t * AngleDiff(goal.theta(), start.theta());
    poses_.push_back({start.x() + t * d.x(), start.y() + t * d.y(), WrapAngle(heading)});
  }
  poses_.push_back({goal.x(), goal.y(), goal.theta()});
  for (int i = 0; i < segments; ++i)
    dts_.push_back(EstimateDt(SegmentLength(i), AngleDiff(poses_[i + 1][2], poses_[i][2]), speed, o));
}

Status TimedElasticBand::InitFromPath(const Pose2& start, const Pose2& goal, const Path& path, const TebOptions& o) {
  if (path.empty()) return Status::Error("TimedElasticBand::InitFromPath: the path is empty");
  if (!start.IsFinite() || !goal.IsFinite()) return Status::Error("TimedElasticBand::InitFromPath: non-finite start or goal");
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!path.poses[i].pose.IsFinite())
      return Status::Error("TimedElasticBand::InitFromPath: path pose " + std::to_string(i) + " is not finite");
  }
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += Distance(path.poses[i - 1].pose, path.poses[i].pose);
  if (!std::isfinite(length))
    return Status::Error("TimedElasticBand::InitFromPath: the path's length is not finite");
  const std::vector<std::size_t> cusps = path.Cusps();
  if (static_cast<double>(cusps.size()) + 2.0 > o.max_samples)
    return Status::Error("TimedElasticBand::InitFromPath: the path has " + std::to_string(cusps.size()) +
                         " cusps, more than max_samples (" + std::to_string(o.max_samples) + ") poses can keep");
  Clear();
  auto is_cusp = [&cusps](std::size_t i) { return std::binary_search(cusps.begin(), cusps.end(), i); };
  std::vector<Direction> directions;  // direction of the segment leaving each kept pose
  // A pose every dt_ref of driving at full speed (and every cusp); a path too long for
  // max_samples poses that way is taken again with longer steps.
  for (double stretch = 1.0;; stretch *= 1.25) {
    poses_.clear();
    directions.clear();
    poses_.push_back({start.x(), start.y(), start.theta()});
    directions.push_back(path.poses.front().direction);
    double since_last = 0.0;
    for (std::size_t i = 1; i + 1 < path.size(); ++i) {
      since_last += Distance(path.poses[i - 1].pose, path.poses[i].pose);
      const Direction dir = path.poses[i].direction;
      const double speed = dir == Direction::kForward ? o.model.max_speed_mps : o.model.max_reverse_speed_mps;
      const double step = stretch * o.dt_ref_s * std::max(speed, 0.1);
      if (is_cusp(i) || since_last >= step) {
        const Pose2& p = path.poses[i].pose;
        poses_.push_back({p.x(), p.y(), p.theta()});
        directions.push_back(dir);
        since_last = 0.0;
      }
    }
    poses_.push_back({goal.x(), goal.y(), goal.theta()});
    directions.push_back(path.poses.back().direction);
    if (PoseCount() <= o.max_samples) break;
  }
  for (int i = 0; i + 1 < PoseCount(); ++i) {
    const bool fwd = directions[static_cast<std::size_t>(i)] == Direction::kForward;
    const double speed = fwd ? o.model.max_speed_mps : o.model.max_reverse_speed_mps;
    dts_.push_back(EstimateDt(SegmentLength(i), AngleDiff(poses_[i + 1][2], poses_[i][2]),
                              speed > 0.0 ? speed : o.model.max_speed_mps, o));
  }
  // Too few poses: split the longest segment until min_samples is reached.
  while (PoseCount() < std::min(o.min_samples, o.max_samples)) {
    int longest = 0;
    for (int i = 1; i < SegmentCount(); ++i)
      if (dts_[i] > dts_[longest]) longest = i;
    const Pose2 mid = InterpolatePose(pose(longest), pose(longest + 1), 0.5);
    InsertPose(longest + 1, {mid.x(), mid.y(), mid.theta()});
    dts_[longest] = std::max(0.5 * dts_[longest], o.min_dt_s);  // every interval stays >= min_dt_s
    dts_.insert(dts_.begin() + longest + 1, dts_[longest]);
  }
  return Status::Ok();
}

int TimedElasticBand::AutoResize(double dt_ref_s, double dt_hysteresis_s, int min_samples, int max_samples) {
  int changes = 0;
  constexpr int kMaxPasses = 100;
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    bool modified = false;
    for (int i = 0; i < SegmentCount(); ++i) {
      const double dt = dts_[static_cast<std::size_t>(i)];
      // A split whose halves would fall below dt_ref - hysteresis (possible when the hysteresis
      // is below dt_ref / 3) is not made: they would be merged again, and so on for ever.
      if (dt > dt_ref_s + dt_hysteresis_s && 0.5 * dt >= dt_ref_s - dt_hysteresis_s && PoseCount() < max_samples) {
        const Pose2 mid = InterpolatePose(pose(i), pose(i + 1), 0.5);
        InsertPose(i + 1, {mid.x(), mid.y(), mid.theta()});
        dts_[static_cast<std::size_t>(i)] = 0.5 * dt;
        dts_.insert(dts_.begin() + i + 1, 0.5 * dt);
        --i;  // look at the first half again
        modified = true;
        ++changes;
      } else if (dt < dt_ref_s - dt_hysteresis_s && PoseCount() > min_samples) {
        // The short segment is merged into a neighbour by removing one of its end poses, a cusp
        // too: keeping cusps measured worse in closed loop (docs/teb.md, "Known limits").
        if (i + 1 < SegmentCount()) {
          // Remove pose i+1: segment i now ends at the old pose i+2.
          dts_[static_cast<std::size_t>(i) + 1] += dt;
          dts_.erase(dts_.begin() + i);
          poses_.erase(poses_.begin() + i + 1);
        } else if (i > 0) {
          // Last segment: remove the pose before the goal.
          dts_[static_cast<std::size_t>(i) - 1] += dt;
          dts_.erase(dts_.begin() + i);
          poses_.erase(poses_.begin() + i);
        } else {
          continue;
        }
        --i;
        modified = true;
        ++changes;
      }
    }
    if (!modified) break;
  }
  return changes;
}

int TimedElasticBand::PruneAndReanchor(const Pose2& new_start, int lookahead_poses, int min_samples,
                                       double* anchor_distance_m) {
  if (anchor_distance_m) *anchor_distance_m = 0.0;
  if (empty()) return 0;
  const int lookahead = std::min(lookahead_poses, PoseCount() - min_samples);
  int nearest = 0;
  double best = Distance(new_start, pose(0));
  for (int i = 1; i <= lookahead; ++i) {
    const double d = Distance(new_start, pose(i));
    if (d >= best) break;
    best = d;
    nearest = i;
  }
  if (nearest > 0) {
    poses_.erase(poses_.begin(), poses_.begin() + nearest);
    dts_.erase(dts_.begin(), dts_.begin() + nearest);
  }
  set_pose(0, new_start);
  if (anchor_distance_m) *anchor_distance_m = best;
  return nearest;
}

void TimedElasticBand::WrapHeadings() {
  for (auto& p : poses_) p[2] = WrapAngle(p[2]);
}

bool TimedElasticBand::IsFinite() const {
  for (const auto& p : poses_)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) return false;
  for (double dt : dts_)
    if (!std::isfinite(dt)) return false;
  return true;
}

double TimedElasticBand::TotalTime() const {
  double t = 0.0;
  for (double dt : dts_) t += dt;
  return t;
}

double TimedElasticBand::Length() const {
  double len = 0.0;
  for (int i = 0; i < SegmentCount(); ++i) len += SegmentLength(i);
  return len;
}

double TimedElasticBand::SegmentLength(int i) const {
  const PoseState& a = poses_[static_cast<std::size_t>(i)];
  const PoseState& b = poses_[static_cast<std::size_t>(i) + 1];
  return std::hypot(b[0] - a[0], b[1] - a[1]);
}

double TimedElasticBand::SegmentSpeed(int i) const {
  const PoseState& a = poses_[static_cast<std::size_t>(i)];
  const PoseState& b = poses_[static_cast<std::size_t>(i) + 1];
  const double along = (b[0] - a[0]) * std::cos(a[2]) + (b[1] - a[1]) * std::sin(a[2]);
  const double speed = SegmentLength(i) / dt(i);
  return along >= 0.0 ? speed : -speed;
}

int TimedElasticBand::LimitSegmentSpeeds(double max_forward_mps, double max_reverse_mps) {
  int lengthened = 0;
  for (int i = 0; i < SegmentCount(); ++i) {
    const double v = SegmentSpeed(i);
    const double limit = v >= 0.0 ? max_forward_mps : max_reverse_mps;
    if (!(limit > 0.0) || std::abs(v) <= limit) continue;
    set_dt(i, SegmentLength(i) / limit);
    ++lengthened;
  }
  return lengthened;
}

double TimedElasticBand::SegmentAngularSpeed(int i) const {
  const PoseState& a = poses_[static_cast<std::size_t>(i)];
  const PoseState& b = poses_[static_cast<std::size_t>(i) + 1];
  return AngleDiff(b[2], a[2]) / dt(i);
}

double TimedElasticBand::SegmentTurningRadius(int i) const {
  const PoseState& a = poses_[static_cast<std::size_t>(i)];
  const PoseState& b = poses_[static_cast<std::size_t>(i) + 1];
  const double half_sin = std::abs(std::sin(0.5 * AngleDiff(b[2], a[2])));
  if (half_sin < 1e-12) return std::numeric_limits<double>::infinity();
  return SegmentLength(i) / (2.0 * half_sin);
}

Trajectory TimedElasticBand::ToTrajectory(double goal_v_mps, double goal_omega_radps) const {
  Trajectory traj;
  traj.points.reserve(poses_.size());
  double t = 0.0;
  for (int i = 0; i < PoseCount(); ++i) {
    TrajectoryPoint p;
    p.pose = pose(i);
    p.time_s = t;
    if (i < SegmentCount()) {
      p.v_mps = SegmentSpeed(i);
      p.omega_radps = SegmentAngularSpeed(i);
      t += dt(i);
    } else {
      p.v_mps = goal_v_mps;
      p.omega_radps = goal_omega_radps;
    }
    traj.points.push_back(p);
  }
  return traj;
}

}  // namespace rteb
