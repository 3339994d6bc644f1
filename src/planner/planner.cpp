#include "rteb/planner/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace rteb {
namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

DriveCommand ToDriveCommand(const TebCommand& c) {
  DriveCommand d;
  d.speed_mps = c.speed_mps;
  d.steering_rad = c.steering_rad;
  d.omega_radps = c.omega_radps;
  d.stop = c.stop;
  return d;
}

// The options the band optimiser actually runs with: the planner's vehicle and body.
TebOptions BandOptions(const PlannerOptions& o) {
  TebOptions t = o.teb;
  t.model = o.vehicle;
  t.footprint = o.footprint;
  return t;
}

// The vehicle hybrid A* plans the recovery for: the curvature limit scaled by the share.
AckermannModel RecoveryModel(const PlannerOptions& o) {
  AckermannModel m = o.vehicle;
  m.max_steering_rad = std::atan(o.recovery_curvature_share * std::tan(o.vehicle.max_steering_rad));
  return m;
}

}  // namespace

bool PlannerOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& section, const std::string& inner) {
    if (why) *why = "PlannerOptions." + section + ": " + inner;
    return false;
  };
  std::string inner;
  if (!vehicle.IsValid(&inner)) return fail("vehicle", inner);
  if (!footprint.IsValid(&inner)) return fail("footprint", inner);
  if (!distance_map.IsValid(&inner)) return fail("distance_map", inner);
  if (!BandOptions(*this).IsValid(&inner)) return fail("teb", inner);
  if (!hybrid_astar.IsValid(&inner)) return fail("hybrid_astar", inner);
  if (!collision_checker.IsValid(&inner)) return fail("collision_checker", inner);
  if (!smoother.IsValid(&inner)) return fail("smoother", inner);
  if (!goal_aligner.IsValid(&inner)) return fail("goal_aligner", inner);
  if (frame_id.empty()) return fail("frame_id", "must not be empty");
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!non_negative(local_goal_margin_m)) return fail("local_goal_margin_m", "must be finite and >= 0");
  if (!positive(local_goal_max_distance_m)) return fail("local_goal_max_distance_m", "must be finite and > 0");
  if (!non_negative(local_goal_backoff_m)) return fail("local_goal_backoff_m", "must be finite and >= 0");
  if (!positive(goal_position_tolerance_m)) return fail("goal_position_tolerance_m", "must be finite and > 0");
  if (!positive(goal_heading_tolerance_rad)) return fail("goal_heading_tolerance_rad", "must be finite and > 0");
  if (!non_negative(recovery_hold_distance_m)) return fail("recovery_hold_distance_m", "must be finite and >= 0");
  if (recovery_resume_cycles < 0) return fail("recovery_resume_cycles", "must be >= 0");
  if (!non_negative(recovery_resume_start_m)) return fail("recovery_resume_start_m", "must be finite and >= 0");
  if (!non_negative(recovery_resume_heading_rad)) return fail("recovery_resume_heading_rad", "must be finite and >= 0");
  if (!non_negative(recovery_resume_goal_m)) return fail("recovery_resume_goal_m", "must be finite and >= 0");
  if (!non_negative(stall_speed_mps)) return fail("stall_speed_mps", "must be finite and >= 0");
  if (stall_cycles < 1) return fail("stall_cycles", "must be >= 1");
  if (!non_negative(brake_factor)) return fail("brake_factor", "must be finite and >= 0");
  if (!non_negative(aligning_max_speed_mps)) return fail("aligning_max_speed_mps", "must be finite and >= 0");
  if (!(std::isfinite(recovery_margin_share) && recovery_margin_share >= 0.0 && recovery_margin_share <= 1.0))
    return fail("recovery_margin_share", "must be in [0, 1]");
  if (!non_negative(recovery_min_obstacle_dist_m)) return fail("recovery_min_obstacle_dist_m", "must be finite and >= 0");
  if (!(std::isfinite(recovery_curvature_share) && recovery_curvature_share > 0.0 && recovery_curvature_share <= 1.0))
    return fail("recovery_curvature_share", "must be in (0, 1]");
  return true;
}

std::string PlanResult::BriefReport() const {
  std::ostringstream os;
  os.precision(3);
  os << ToString(status) << ": " << message << " | cmd v=" << command.speed_mps << " m/s delta=" << command.steering_rad
     << " rad" << (command.stop ? " (stop)" : "") << " | " << diagnostics.total_ms << " ms (map "
     << diagnostics.distance_map_ms << ", teb " << diagnostics.teb_ms << ", feas " << diagnostics.feasibility_ms;
  if (diagnostics.recovery_ran)
    os << ", hA* " << diagnostics.hybrid_astar_ms << " [" << diagnostics.expansions << " exp], smooth "
       << diagnostics.smoother_ms;
  os << "), " << diagnostics.teb_iterations << " LM its";
  return os.str();
}

struct Planner::Impl {
  explicit Impl(const Options& o)
      : options(o),
        distance_map(o.distance_map),
        teb(BandOptions(o)),
        hybrid_astar(RecoveryModel(o), o.hybrid_astar),
        smoother(o.smoother, o.vehicle, o.footprint),
        aligner(o.goal_aligner) {}

  Options options;
  DistanceMap distance_map;
  TebOptimizer teb;
  HybridAStar hybrid_astar;
  Smoother smoother;
  GoalAligner aligner;
  // The grid of the current cycle: the caller's (Plan with a map) or our own copy (SetMap).
  const OccupancyGrid* grid = nullptr;
  OccupancyGrid owned_grid;
  // SetMap has given owned_grid; the distance map was last built from it (not from a map
  // passed to Plan since), so UpdateMap may update it incrementally.
  bool has_owned_grid = false;
  bool distance_map_is_owned = false;
  // Makes the distance map owned_grid's again after a Plan with the caller's map.
  Status UseOwnedGrid() {
    grid = &owned_grid;
    if (distance_map_is_owned) return Status::Ok();
    const Status built = distance_map.Build(owned_grid);
    distance_map_is_owned = built.ok();
    return built;
  }
  // A recovery being followed: its local goal, and the obstacle-margin scale of its bands
  // (1 unless the recovery path passes closer than the band's margins; recovery_margin_share).
  bool holding = false;
  Pose2 held_goal;
  double margin_scale = 1.0;
  // The obstacle-margin scale for bands along `path`: recovery_margin_share of the path's
  // smallest covering-circle clearance over the band's min_obstacle_dist_m, but never below
  // recovery_min_obstacle_dist_m, and at most 1.
  double MarginScaleAlong(const Path& path) const {
    const TebOptions& t = options.teb;
    if (!(options.recovery_margin_share > 0.0) || !(t.min_obstacle_dist_m > options.recovery_min_obstacle_dist_m))
      return 1.0;
    const Field2D& clearance = distance_map.DistanceField();
    const std::vector<Circle> circles = t.footprint.CoveringCircles(t.footprint_circles);
    double margin = std::numeric_limits<double>::infinity();
    for (const PathPose& pp : path.poses) {
      for (const Circle& k : circles) {
        const Eigen::Vector2d centre = pp.pose.Transform(k.center_m);
        margin = std::min(margin, clearance(centre.x(), centre.y()) - k.radius_m);
      }
    }
    const double floor = std::max(options.recovery_min_obstacle_dist_m / t.min_obstacle_dist_m, 1e-3);
    return std::clamp(options.recovery_margin_share * margin / t.min_obstacle_dist_m, floor, 1.0);
  }
  // The commanded speeds of the last stall_cycles bands followed.
  std::deque<double> recent_speeds;
  // With recovery on, a robot also counts as stalled when its last stall_cycles commands go
  // nowhere: their mean (the net motion) is below stall_speed_mps while none of them exceeds
  // kDitherSpeedFactor times it (a manoeuvre that goes forwards and back again at speed is not a
  // stall).
  static constexpr double kDitherSpeedFactor = 2.0;
  // A robot state this many times beyond the vehicle's speed (or yaw rate) limits is refused.
  static constexpr double kImplausibleFactor = 10.0;
  // True when the last stall_cycles commands were all slower than stall_speed_mps, or (with
  // recovery on) dithered.
  bool Stalled() const {
    if (recent_speeds.size() < static_cast<std::size_t>(options.stall_cycles)) return false;
    double sum = 0.0, largest = 0.0;
    for (const double v : recent_speeds) {
      sum += v;
      largest = std::max(largest, std::abs(v));
    }
    if (largest < options.stall_speed_mps) return true;
    return options.recovery_enabled &&
           std::abs(sum) < options.stall_speed_mps * static_cast<double>(recent_speeds.size()) &&
           largest < kDitherSpeedFactor * options.stall_speed_mps;
  }
  // The last cycle's recovery search ran out of its budget; consecutive cycles that continued it.
  bool search_pending = false;
  int resumed_cycles = 0;
  // How much closer the local goal is taken after recoveries that could not reach it.
  double goal_backoff_m = 0.0;
  // The final goal of the last cycle: a new one ends the recovery being followed.
  bool have_final_goal = false;
  Pose2 last_final_goal;
  // Where along the last cycle's global path the robot was, and which path that was (its size
  // and end poses): the same path again is scanned onwards from there, so that a path that
  // doubles back is not taken up at its return leg.
  std::size_t path_size = 0;
  Pose2 path_front, path_back;
  double path_progress_m = 0.0;
  // Forgets the recovery being followed and everything learnt from failed ones.
  void ForgetRecovery() {
    holding = false;
    margin_scale = 1.0;
    recent_speeds.clear();
    resumed_cycles = 0;
    search_pending = false;
    goal_backoff_m = 0.0;
  }
  // The robot's arc length along `path` (ProjectOntoPath), never behind the last cycle's on the
  // same path; the search runs over the path's next `horizon_m` only when the path is the same.
  double ProgressAlong(const GlobalPath& path, const Pose2& robot) {
    const bool same = path.size() == path_size && path.front() == path_front && path.back() == path_back;
    const double horizon_m = 2.0 * (grid->width() + grid->height()) * grid->resolution() +
                             std::min(options.local_goal_max_distance_m, 1e6);
    path_progress_m = same ? ProjectOntoPath(path, robot.position(), path_progress_m, path_progress_m + horizon_m)
                           : ProjectOntoPath(path, robot.position());
    path_size = path.size();
    path_front = path.front();
    path_back = path.back();
    return path_progress_m;
  }
  // True when the last cycle's recovery search may be continued in this one.
  bool CanResumeSearch(bool pending, const Pose2& robot, const Pose2& local_goal) const {
    return pending && resumed_cycles < options.recovery_resume_cycles && hybrid_astar.CanResume() &&
           Distance(robot, hybrid_astar.search_start()) <= options.recovery_resume_start_m &&
           std::abs(AngleDiff(robot.theta(), hybrid_astar.search_start().theta())) <=
               options.recovery_resume_heading_rad &&
           Distance(local_goal, hybrid_astar.search_goal()) <= options.recovery_resume_goal_m;
  }

  PlanResult Cycle(const RobotState& state, const GlobalPath& path, std::chrono::steady_clock::time_point t0,
                   double map_ms);
  // Empty when the band's first segment can be followed from the robot's speed; otherwise why
  // not: it slows down (or reverses) faster than brake_factor times the acceleration limit.
  std::string BrakingTooHard(const RobotState& state) const {
    const TimedElasticBand& band = teb.band();
    // Plain TEB (recovery off) follows its band as TEB does; the check only decides recovery.
    if (!options.recovery_enabled || options.brake_factor <= 0.0 || band.SegmentCount() < 1) return std::string();
    const double v0 = band.SegmentSpeed(0), dt = band.dt(0);
    const bool slowing = v0 * state.v_mps < 0.0 || std::abs(v0) < std::abs(state.v_mps);
    if (!slowing || !(dt > 0.0)) return std::string();
    const double needed = std::abs(v0 - state.v_mps) / dt;
    const double limit = options.brake_factor * options.vehicle.max_accel_mps2;
    if (needed <= limit) return std::string();
    char buf[160];
    std::snprintf(buf, sizeof(buf), "the band's first segment brakes at %.2f m/s^2 from %.2f m/s (limit %.2f)",
                  needed, state.v_mps, limit);
    return buf;
  }
  // Takes the command (capped at aligning_max_speed_mps while the enabled aligner is active;
  // a disabled aligner still reports kFinal near the goal, and plain TEB is not capped) and the
  // trajectory from the band, and counts stalled cycles.
  void FollowBand(PlanResult* r) {
    r->command = ToDriveCommand(teb.Command());
    const double cap = options.aligning_max_speed_mps;
    if (cap > 0.0 && options.goal_aligner.enabled && r->diagnostics.aligner_phase != GoalAligner::Phase::kInactive &&
        std::abs(r->command.speed_mps) > cap) {
      // The yaw rate slows with the speed: the same curvature (the steering angle stays).
      const double capped = std::clamp(r->command.speed_mps, -cap, cap);
      r->command.omega_radps *= capped / r->command.speed_mps;
      r->command.speed_mps = capped;
    }
    r->trajectory = teb.band().ToTrajectory();
    recent_speeds.push_back(r->command.speed_mps);
    if (recent_speeds.size() > static_cast<std::size_t>(options.stall_cycles)) recent_speeds.pop_front();
  }
  // One band optimisation; adds its cost to the diagnostics.
  TebSummary Optimize(const RobotState& state, const Pose2& goal, const Path* initial_path, PlanDiagnostics* d);
};

Planner::Planner(const Options& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  impl_ = std::make_unique<Impl>(options);
}
Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

const PlannerOptions& Planner::options() const { return impl_->options; }
const DistanceMap& Planner::distance_map() const { return impl_->distance_map; }
const OccupancyGrid& Planner::local_map() const { return impl_->owned_grid; }

void Planner::Reset() {
  impl_->teb.Reset();
  impl_->aligner.Reset();
  impl_->ForgetRecovery();
  impl_->have_final_goal = false;
  impl_->path_size = 0;
  impl_->path_progress_m = 0.0;
}

namespace {
Status CheckMap(const OccupancyGrid& map, const std::string& frame_id) {
  if (map.empty()) return Status::Error("the local map is empty");
  if (map.frame_id() != frame_id)
    return Status::Error("the local map is in frame '" + map.frame_id() + "', the planner plans in '" + frame_id + "'");
  return Status::Ok();
}
}  // namespace

Status Planner::SetMap(const OccupancyGrid& local_map) {
  const Status ok = CheckMap(local_map, impl_->options.frame_id);
  if (!ok) return ok;
  impl_->owned_grid = local_map;
  impl_->has_owned_grid = true;
  impl_->distance_map_is_owned = false;
  return impl_->UseOwnedGrid();
}

Status Planner::UpdateMap(const std::vector<CellIndex>& now_occupied, const std::vector<CellIndex>& now_free) {
  if (!impl_->has_owned_grid) return Status::Error("UpdateMap needs a map given with SetMap first");
  for (const CellIndex& c : now_occupied)
    if (!impl_->owned_grid.InBounds(c)) return Status::Error("UpdateMap: occupied cell out of range");
  for (const CellIndex& c : now_free)
    if (!impl_->owned_grid.InBounds(c)) return Status::Error("UpdateMap: free cell out of range");
  // Free first: a cell in both lists ends occupied, as ExchangeObstacles leaves it.
  for (const CellIndex& c : now_free) impl_->owned_grid.Set(c, CellState::kFree);
  for (const CellIndex& c : now_occupied) impl_->owned_grid.Set(c, CellState::kOccupied);
  // After a Plan with another map the distance map is that map's: build it anew from ours.
  if (!impl_->distance_map_is_owned) return impl_->UseOwnedGrid();
  const Status s = impl_->distance_map.ExchangeObstacles(now_occupied, now_free);
  if (!s) return s;
  return impl_->distance_map.Update();
}

PlanResult Planner::Plan(const RobotState& state, const GlobalPath& global_path, const OccupancyGrid& local_map) {
  const auto t0 = std::chrono::steady_clock::now();
  const Status ok = CheckMap(local_map, impl_->options.frame_id);
  if (!ok) {
    PlanResult r;
    r.status = PlanStatus::kInvalidInput;
    r.message = ok.message();
    return r;
  }
  impl_->grid = &local_map;
  impl_->distance_map_is_owned = false;
  const Status built = impl_->distance_map.Build(local_map);
  if (!built) {
    PlanResult r;
    r.status = PlanStatus::kInvalidInput;
    r.message = built.message();
    return r;
  }
  return impl_->Cycle(state, global_path, t0, MsSince(t0));
}

PlanResult Planner::Plan(const RobotState& state, const GlobalPath& global_path) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool rebuild = !impl_->distance_map_is_owned;
  const Status ready = impl_->has_owned_grid ? impl_->UseOwnedGrid() : Status::Error("Plan without a map needs SetMap first");
  if (!ready) {
    PlanResult r;
    r.status = PlanStatus::kInvalidInput;
    r.message = ready.message();
    return r;
  }
  return impl_->Cycle(state, global_path, t0, rebuild ? MsSince(t0) : 0.0);
}

TebSummary Planner::Impl::Optimize(const RobotState& state, const Pose2& goal, const Path* initial_path,
                                   PlanDiagnostics* d) {
  TebRequest request;
  request.start = state.pose;
  request.start_v_mps = state.v_mps;
  request.start_omega_radps = state.omega_radps;
  request.goal = goal;
  request.clearance = &distance_map.DistanceField();
  request.grid = grid;
  request.initial_path = initial_path;
  request.obstacle_margin_scale = margin_scale;
  const TebSummary s = teb.Optimize(request);
  d->teb_ms += s.total_time_ms;
  d->feasibility_ms += s.feasibility_time_ms;
  d->teb_iterations += s.inner_iterations;
  return s;
}

PlanResult Planner::Impl::Cycle(const RobotState& state, const GlobalPath& path,
                                std::chrono::steady_clock::time_point t0, double map_ms) {
  PlanResult r;
  PlanDiagnostics& d = r.diagnostics;
  d.distance_map_ms = map_ms;
  bool may_resume = search_pending;  // only the very next cycle may continue a search
  search_pending = false;
  auto finish = [&](PlanStatus status, std::string message) {
    r.status = status;
    r.message = std::move(message);
    d.total_ms = MsSince(t0);
    return r;
  };

  // Validate the inputs.
  if (!state.pose.IsFinite() || !std::isfinite(state.v_mps) || !std::isfinite(state.omega_radps))
    return finish(PlanStatus::kInvalidInput, "the robot state is not finite");
  {
    // Far beyond what the vehicle can do: a unit or sign mix-up upstream, not a robot state.
    const double v_limit = kImplausibleFactor * std::max(options.vehicle.max_speed_mps, options.vehicle.max_reverse_speed_mps);
    const double omega_limit = v_limit * std::tan(options.vehicle.max_steering_rad) / options.vehicle.wheelbase_m;
    if (std::abs(state.v_mps) > v_limit || std::abs(state.omega_radps) > omega_limit) {
      char buf[200];
      std::snprintf(buf, sizeof(buf),
                    "the robot state (v %.3g m/s, omega %.3g rad/s) is more than %.0f times the vehicle's limits",
                    state.v_mps, state.omega_radps, kImplausibleFactor);
      return finish(PlanStatus::kInvalidInput, buf);
    }
  }
  if (path.empty()) return finish(PlanStatus::kInvalidInput, "the global path is empty");
  for (const Pose2& p : path)
    if (!p.IsFinite()) return finish(PlanStatus::kInvalidInput, "the global path has a non-finite pose");
  if (!grid->ContainsWorld(state.pose.position()))
    return finish(PlanStatus::kInvalidInput, "the robot is outside the local map");

  // A new final goal: the recovery being followed, and what failed recoveries taught, were
  // about the old one.
  const Pose2& final_goal = path.back();
  const double goal_tolerance = options.goal_aligner.goal_change_tolerance;
  if (have_final_goal && !WithinTolerance(final_goal, last_final_goal, goal_tolerance, goal_tolerance)) {
    ForgetRecovery();
    may_resume = false;
  }
  have_final_goal = true;
  last_final_goal = final_goal;

  // At the goal?
  if (WithinTolerance(state.pose, final_goal, options.goal_position_tolerance_m, options.goal_heading_tolerance_rad)) {
    ForgetRecovery();
    return finish(PlanStatus::kGoalReached, "the goal is reached");
  }

  // The local goal: a held recovery's, the aligner's, or the farthest free global-path pose.
  const auto t_goal = std::chrono::steady_clock::now();
  const CollisionPolicy policy = options.teb.feasibility.collision_policy;
  const GoalAligner::Decision decision = aligner.Update(state.pose, final_goal);
  d.aligner_phase = decision.phase;
  // A local goal must be free for the band's exact check and for the recovery's conservative
  // circle check, or a recovery towards it could never succeed.
  const CircleFootprintChecker checker(distance_map, options.footprint, options.collision_checker);
  auto is_free = [&](const Pose2& g) {
    return !FootprintCollides(*grid, options.footprint, g, policy) && checker.IsFree(g);
  };
  auto usable = [&](const Pose2& g) { return grid->ContainsWorld(g.position()) && is_free(g); };
  Pose2 local_goal;
  bool have_goal = false;
  // The goal aligner's pose comes first; then a recovered band's goal being held.
  if (decision.phase != GoalAligner::Phase::kInactive && usable(decision.local_goal)) {
    local_goal = decision.local_goal;
    have_goal = true;
  }
  if (holding && (!have_goal || Distance(local_goal, held_goal) < 1e-9) &&
      Distance(state.pose, held_goal) > options.recovery_hold_distance_m && usable(held_goal)) {
    local_goal = held_goal;
    have_goal = true;
    d.holding_recovery = true;
  } else {
    holding = false;
  }
  if (!holding) margin_scale = 1.0;
  d.obstacle_margin_scale = margin_scale;
  if (!have_goal) {
    // Measured along the path from the robot's place on it, not from the path's start.
    const double from_s = ProgressAlong(path, state.pose);
    double max_length = options.local_goal_max_distance_m;
    if (goal_backoff_m > 0.0) {
      const std::optional<LocalGoal> farthest =
          SelectLocalGoal(path, *grid, options.local_goal_margin_m, from_s, max_length, is_free);
      if (farthest && farthest->length_m - goal_backoff_m >= options.local_goal_backoff_m) {
        max_length = farthest->length_m - goal_backoff_m;
        d.local_goal_backoff_m = goal_backoff_m;
      } else {
        goal_backoff_m = 0.0;  // backed off as far as it goes: start again from the farthest goal
      }
    }
    const std::optional<LocalGoal> chosen =
        SelectLocalGoal(path, *grid, options.local_goal_margin_m, from_s, max_length, is_free);
    if (!chosen) {
      d.local_goal_ms = MsSince(t_goal);
      if (!grid->ContainsWorld(path.front().position()))
        return finish(PlanStatus::kInvalidInput, "the global path does not start inside the local map");
      return finish(PlanStatus::kInfeasibleStopped, "no collision-free global-path pose inside the local map");
    }
    local_goal = chosen->pose;
  }
  d.local_goal = local_goal;
  d.local_goal_ms = MsSince(t_goal);

  // The band, unless the robot has stalled on it.
  const bool robot_stalled = Stalled();
  if (robot_stalled) recent_speeds.clear();
  const bool stalled = options.recovery_enabled && robot_stalled;
  std::string why_infeasible;
  if (stalled) {
    d.stalled = true;
    why_infeasible = "the robot stalled for " + std::to_string(options.stall_cycles) + " cycles";
  } else {
    if (robot_stalled) teb.Reset();  // plain TEB: restart from a straight line
    const TebSummary band = Optimize(state, local_goal, nullptr, &d);
    d.first_feasibility = band.feasibility;
    if (band.status == TebStatus::kInvalidInput) return finish(PlanStatus::kInvalidInput, "band: " + band.message);
    const std::string braking = band.IsSolutionUsable() ? BrakingTooHard(state) : std::string();
    if (band.IsSolutionUsable() && braking.empty()) {
      FollowBand(&r);
      return finish(PlanStatus::kOk, d.holding_recovery ? "following the recovered band" : "band feasible");
    }
    why_infeasible = braking.empty() ? band.message : braking;
    d.braking_too_hard = !braking.empty();
    holding = false;
    if (!options.recovery_enabled) {
      teb.Reset();  // plain TEB restarts from a straight line next cycle
      return finish(PlanStatus::kInfeasibleStopped, "band infeasible (recovery off): " + why_infeasible);
    }
  }
  holding = false;

  // Recovery: hybrid A* -> smoother -> band reinitialised from the smoothed path.
  d.recovery_ran = true;
  const auto t_search = std::chrono::steady_clock::now();
  HybridAStarResult search;
  if (CanResumeSearch(may_resume, state.pose, local_goal)) {
    ++resumed_cycles;
    d.recovery_resumed = true;
    local_goal = hybrid_astar.search_goal();
    d.local_goal = local_goal;
    search = hybrid_astar.Resume(checker);
  } else {
    resumed_cycles = 0;
    search = hybrid_astar.Plan(state.pose, local_goal, checker);
  }
  search_pending = search.status == HybridAStarStatus::kBudgetExhausted;
  d.hybrid_astar_ms = MsSince(t_search);
  d.hybrid_astar_status = search.status;
  d.expansions = search.statistics.expansions;
  if (!search.IsSolutionUsable()) {
    teb.Reset();
    const bool unreachable =
        search.status == HybridAStarStatus::kNoPath ||
        (search.status == HybridAStarStatus::kBudgetExhausted && resumed_cycles >= options.recovery_resume_cycles);
    if (unreachable && options.local_goal_backoff_m > 0.0 && !d.holding_recovery &&
        decision.phase == GoalAligner::Phase::kInactive) {
      goal_backoff_m += options.local_goal_backoff_m;
      search_pending = false;
    }
    return finish(PlanStatus::kInfeasibleStopped,
                  "band infeasible (" + why_infeasible + "); hybrid A*: " + search.message);
  }
  const auto t_smooth = std::chrono::steady_clock::now();
  Smoother::Summary smoothing;
  r.recovery_path = smoother.Smooth(search.path, distance_map.VoronoiField(), distance_map.DistanceField(), *grid,
                                    &smoothing);
  d.smoother_ms = MsSince(t_smooth);
  d.smoother_status = smoothing.status;

  margin_scale = MarginScaleAlong(r.recovery_path);
  d.obstacle_margin_scale = margin_scale;
  const TebSummary band = Optimize(state, local_goal, &r.recovery_path, &d);
  if (band.IsSolutionUsable()) {
    goal_backoff_m = 0.0;
    holding = options.recovery_hold_distance_m > 0.0;
    held_goal = local_goal;
    FollowBand(&r);
    return finish(PlanStatus::kRecovered, "band infeasible (" + why_infeasible + "); recovered through hybrid A* (" +
                                              std::to_string(search.statistics.expansions) + " expansions" +
                                              (d.recovery_resumed ? ", over " + std::to_string(resumed_cycles + 1) +
                                                                        " cycles"
                                                                  : std::string()) +
                                              ")");
  }
  teb.Reset();
  return finish(PlanStatus::kInfeasibleStopped,
                "band infeasible (" + why_infeasible + "); the band from the recovery path is infeasible too (" +
                    band.message + ")");
}

}  // namespace rteb
