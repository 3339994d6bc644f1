#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rteb/core/ackermann_model.hpp"
#include "rteb/core/footprint.hpp"
#include "rteb/core/occupancy_grid.hpp"
#include "rteb/core/path.hpp"
#include "rteb/core/pose2.hpp"
#include "rteb/core/result.hpp"
#include "rteb/core/trajectory.hpp"
#include "rteb/goal_aligner/goal_aligner.hpp"
#include "rteb/hybrid_astar/collision_checker.hpp"
#include "rteb/hybrid_astar/hybrid_astar.hpp"
#include "rteb/planner/export.hpp"
#include "rteb/planner/global_path.hpp"
#include "rteb/smoother/smoother.hpp"
#include "rteb/teb/teb_optimizer.hpp"
#include "rteb/teb/teb_options.hpp"
#include "rteb/voronoi/distance_map.hpp"

namespace rteb {

/// Everything rteb::Planner can be configured with: the vehicle and one section per component,
/// each with the component's own defaults (the paper's where it gives them), plus the cycle's
/// own settings. LoadPlannerOptions reads the same field names from YAML.
struct PlannerOptions {
  /// The vehicle's kinematic limits (hunter2 preset by default). Copied into `teb.model` at
  /// construction, so that every component sees the same vehicle.
  AckermannModel vehicle = AckermannModel::Hunter2();
  /// The vehicle's body (copied into `teb.footprint`).
  Footprint footprint = Footprint::Hunter2();

  /// The frame every input must be in: the local map's frame_id must equal it.
  std::string frame_id = "map";

  /// Run RTEB's recovery (hybrid A* -> smoother -> band reinitialisation) when the band is
  /// infeasible. Off, the planner is plain TEB: it stops when the band is infeasible.
  bool recovery_enabled = true;
  /// The local goal keeps this far from the local map's edge, metres (paper section "Global
  /// path": the farthest global-path point inside the local window).
  double local_goal_margin_m = 0.5;
  /// The local goal is at most this far along the global path from the robot, metres.
  double local_goal_max_distance_m = 1e9;
  /// When a recovery cannot reach the local goal — hybrid A* finds no path inside the local
  /// map, or its budget runs out with no resumption left (recovery_resume_cycles) — the next
  /// local goals are taken this much closer to the robot along the global path, adding up over
  /// such failures until a recovery succeeds, metres. An unseen pocket inside a wall looks free
  /// but cannot be reached; a goal short of it can. 0 turns this off.
  double local_goal_backoff_m = 2.0;
  /// The final goal counts as reached within these tolerances (paper: 0.2 m, 0.1 rad).
  double goal_position_tolerance_m = 0.2;
  double goal_heading_tolerance_rad = 0.1;
  /// After a recovery, keep following the recovered band (warm-started, goal fixed to the
  /// recovery's local goal) until the robot is this close to that goal or the band becomes
  /// infeasible, metres. 0 returns to the global path's local goal on the next cycle.
  double recovery_hold_distance_m = 1.0;
  /// Hybrid A* plans the recovery with this share of the vehicle's curvature limit (0, 1], so
  /// that the band reinitialised from its path keeps a margin to rho_min after optimisation.
  double recovery_curvature_share = 0.85;
  /// A band initialised from a recovery path, and the held bands that follow it, keep the
  /// obstacle margins (teb.min_obstacle_dist_m, teb.inflation_dist_m) scaled down to this share
  /// of the path's smallest covering-circle clearance where the path passes closer than
  /// min_obstacle_dist_m (TebRequest::obstacle_margin_scale), but min_obstacle_dist_m never
  /// below recovery_min_obstacle_dist_m (metres, >= 0). A gap narrower than the margins pushes
  /// the band from both walls at once and it dithers at the gap's mouth; the recovery path shows
  /// how close the passage is, and the floor keeps room for the drive's tracking error (with
  /// margins down to 0.05 m, 4 of 400 narrow-gap runs collided). recovery_margin_share in
  /// [0, 1]; 0 keeps the full margins always.
  double recovery_margin_share = 0.8;
  double recovery_min_obstacle_dist_m = 0.2;
  /// A recovery search whose budget (hybrid_astar.max_expansions / max_planning_time_s) ran out
  /// is continued (HybridAStar::Resume) in up to this many following cycles while the robot
  /// waits: its pose within recovery_resume_start_m and recovery_resume_heading_rad of the
  /// search's start and the local goal within recovery_resume_goal_m of the search's goal (the
  /// band then aims at the search's goal). A search too large for one cycle is so spread over
  /// several short ones. 0 starts every search afresh.
  int recovery_resume_cycles = 10;
  double recovery_resume_start_m = 0.1;
  double recovery_resume_heading_rad = 0.1;
  double recovery_resume_goal_m = 0.5;
  /// A feasible band whose first segment slows the robot (or turns it round) faster than
  /// brake_factor times the vehicle's acceleration limit cannot be followed: the robot would
  /// overshoot the band's stop. With recovery on, such a band counts as infeasible, so the
  /// recovery runs; the recovered band is followed whatever it brakes (0 turns the check off).
  double brake_factor = 2.0;
  /// A robot whose commanded speed stays below stall_speed_mps for stall_cycles cycles while
  /// the goal is not reached is stalled: the band is dropped and (with recovery on) the
  /// recovery runs even though the band passed the feasibility check. With recovery on, so is
  /// a robot that dithers: the last stall_cycles commands average below stall_speed_mps (no net
  /// motion) while none exceeds twice it.
  double stall_speed_mps = 0.02;
  int stall_cycles = 10;
  /// While the goal aligner (when enabled) hands out its poses (within activation_distance_m of
  /// the goal), the commanded speed is capped at this, m/s (0: no cap). The band still plans at
  /// the vehicle's limits; the cap is on what the robot is told. Parking next to obstacles at
  /// full speed leaves the robot's braking lag no room: at 1–1.5 m/s into a 4 m slot the robot
  /// overshot the band's stop by ~0.4 m into the parked box (3 of 10 runs at 3.5 m lateral).
  double aligning_max_speed_mps = 0.5;

  /// Distance map and Voronoi field. The planner's default treats unknown cells as free (an
  /// unknown environment is explored optimistically; what the sensor sees is an obstacle).
  DistanceMapOptions distance_map = DefaultDistanceMapOptions();
  /// The timed elastic band. The planner's default extends the band's collision check to 10 m
  /// (feasibility.collision_lookahead_m), so that a band heading for a known obstacle beyond
  /// the 3 m look-ahead starts the recovery while there is room to plan round it.
  TebOptions teb = DefaultTebOptions();
  /// Hybrid A* recovery (paper section "Hybrid A*"); its budget bounds the recovery's time.
  HybridAStar::Options hybrid_astar = DefaultHybridAStarOptions();
  /// Covering-circle collision checking for hybrid A*.
  CircleFootprintChecker::Options collision_checker;
  /// The smoother (paper section "Trajectory refinement").
  Smoother::Options smoother;
  /// Goal alignment (paper section "Precise goal alignment").
  GoalAligner::Options goal_aligner;

  /// Checks every section; `why` names the section and the field.
  RTEB_PLANNER_EXPORT bool IsValid(std::string* why) const;

  static DistanceMapOptions DefaultDistanceMapOptions() {
    DistanceMapOptions o;
    o.unknown_cells = UnknownCellPolicy::kFree;
    return o;
  }
  static TebOptions DefaultTebOptions() {
    TebOptions o;
    o.feasibility.collision_lookahead_m = 10.0;
    return o;
  }
  static HybridAStar::Options DefaultHybridAStarOptions() {
    HybridAStar::Options o;
    o.max_planning_time_s = 0.05;  // inside a control cycle
    o.max_expansions = 20000;
    return o;
  }
};

/// The robot's state at the start of a cycle.
struct RobotState {
  /// Rear-axle pose in the planner's frame.
  Pose2 pose;
  /// Signed longitudinal speed, m/s.
  double v_mps = 0.0;
  /// Yaw rate, rad/s.
  double omega_radps = 0.0;
};

/// The command to send to an Ackermann drive.
struct DriveCommand {
  /// Signed speed, m/s (negative = reverse).
  double speed_mps = 0.0;
  /// Central steering angle, radians, within the vehicle's limit.
  double steering_rad = 0.0;
  /// The yaw rate the plan asks for, rad/s.
  double omega_radps = 0.0;
  /// True for a stop command.
  bool stop = true;
};

/// What a planning cycle concluded.
enum class PlanStatus {
  kNotRun,             ///< Plan has not run.
  kOk,                 ///< The band was feasible; the command follows it.
  kRecovered,          ///< The band was infeasible; recovery found a feasible band to follow.
  kGoalReached,        ///< The robot is at the final goal within tolerance; the command stops.
  kInfeasibleStopped,  ///< Nothing feasible (recovery failed or is off): the command stops.
  kInvalidInput,       ///< Bad input (non-finite pose, empty path, bad map, ...): the command stops.
};

inline const char* ToString(PlanStatus s) {
  switch (s) {
    case PlanStatus::kNotRun: return "not_run";
    case PlanStatus::kOk: return "ok";
    case PlanStatus::kRecovered: return "recovered";
    case PlanStatus::kGoalReached: return "goal_reached";
    case PlanStatus::kInfeasibleStopped: return "infeasible_stopped";
    case PlanStatus::kInvalidInput: return "invalid_input";
  }
  return "invalid";
}

/// Per-cycle diagnostics: what ran and what it cost.
struct PlanDiagnostics {
  /// Whether the recovery ran this cycle, and what its stages returned.
  bool recovery_ran = false;
  HybridAStarStatus hybrid_astar_status = HybridAStarStatus::kInvalidInput;
  SmootherStatus smoother_status = SmootherStatus::kNotRun;
  /// Following a band recovered in an earlier cycle (see recovery_hold_distance_m).
  bool holding_recovery = false;
  /// The scale of the band's obstacle margins this cycle (1, or less along a recovery path
  /// through a passage narrower than the margins; see recovery_margin_share).
  double obstacle_margin_scale = 1.0;
  /// The recovery continued the search of an earlier cycle (see recovery_resume_cycles).
  bool recovery_resumed = false;
  /// The recovery ran because the robot had stalled, not because the band was infeasible.
  bool stalled = false;
  /// The first band was feasible but braked harder than the robot can (see brake_factor).
  bool braking_too_hard = false;
  /// How much closer than the farthest usable global-path pose the local goal was taken after
  /// failed recoveries, metres (see local_goal_backoff_m).
  double local_goal_backoff_m = 0.0;
  /// The local goal the band was optimised towards, and the goal aligner's phase.
  Pose2 local_goal;
  GoalAligner::Phase aligner_phase = GoalAligner::Phase::kInactive;
  /// Wall-clock time per stage, milliseconds.
  double distance_map_ms = 0.0;
  double local_goal_ms = 0.0;
  double teb_ms = 0.0;          ///< all TEB optimisations of the cycle (feasibility included)
  double feasibility_ms = 0.0;  ///< the feasibility checks inside them
  double hybrid_astar_ms = 0.0;
  double smoother_ms = 0.0;
  double total_ms = 0.0;
  /// Levenberg–Marquardt iterations of the cycle's band optimisations.
  int teb_iterations = 0;
  /// Hybrid A* expansions (of the whole search when it was resumed).
  int expansions = 0;
  /// The first band's feasibility verdict (the one that decides whether recovery runs).
  FeasibilityReport first_feasibility;
};

/// The result of one planning cycle. Starts as "not run" with a stop command.
struct PlanResult {
  PlanStatus status = PlanStatus::kNotRun;
  /// Why: the invalid input, the infeasibility, what the recovery did.
  std::string message = "not run";
  DriveCommand command;
  /// The band being followed (empty when stopped for invalid input).
  Trajectory trajectory;
  /// The smoothed recovery path, when the recovery ran this cycle.
  Path recovery_path;
  PlanDiagnostics diagnostics;

  /// True when the command moves the robot along a feasible plan.
  bool IsSolutionUsable() const { return status == PlanStatus::kOk || status == PlanStatus::kRecovered; }
  /// One line: status, message, command and stage times.
  RTEB_PLANNER_EXPORT std::string BriefReport() const;
};

/// The Resilient Timed Elastic Band planner (Kulathunga et al.; docs/DESIGN.md sections 1, 7, 8):
/// the one object a robot stack calls every control cycle.
///
/// A cycle: (re)build the distance map and Voronoi field from the local map; pick the local
/// goal — near the final goal the goal aligner's intermediate pose, otherwise the farthest
/// collision-free global-path pose inside the local map; warm-start and optimise the band; check
/// its feasibility; if infeasible and recovery is on, plan with hybrid A* from the robot to the
/// local goal, smooth the path over the Voronoi field, reinitialise the band from it (poses,
/// headings and driving directions) and optimise again; if still infeasible, stop and say why.
///
/// All poses and maps are in one frame (Options::frame_id). The planner keeps the band, the
/// distance map and the search buffers between cycles. Not thread-safe: one planner per robot
/// (or per thread).
class RTEB_PLANNER_EXPORT Planner {
 public:
  using Options = PlannerOptions;

  /// Throws std::invalid_argument when `options` are invalid (the message names the field).
  /// A moved-from Planner may only be destroyed or assigned to.
  explicit Planner(const Options& options = Options());
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// One cycle with a whole local map (rebuilds the distance map from it). `local_map` is read
  /// during the call only; `global_path` ends at the final goal.
  PlanResult Plan(const RobotState& state, const GlobalPath& global_path, const OccupancyGrid& local_map);

  /// Incremental use: SetMap once (copies the grid), then UpdateMap with the cells that became
  /// occupied or free (the distance map updates only what changed), then Plan without a map.
  /// A cell in both of UpdateMap's lists ends occupied, in the grid as in the distance map
  /// (DistanceMap::ExchangeObstacles). The two uses mix: after a Plan with a map, the next Plan
  /// without one (or UpdateMap) plans on the SetMap grid again, at the cost of one full build.
  Status SetMap(const OccupancyGrid& local_map);
  Status UpdateMap(const std::vector<CellIndex>& now_occupied, const std::vector<CellIndex>& now_free);
  PlanResult Plan(const RobotState& state, const GlobalPath& global_path);

  /// Forgets the band, the recovery and the goal aligner's phase (e.g. for a new route).
  void Reset();

  const Options& options() const;
  /// The distance map of the last cycle.
  const DistanceMap& distance_map() const;
  /// The grid given to SetMap with UpdateMap's changes (empty before SetMap).
  const OccupancyGrid& local_map() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reads planner options from a YAML file: a mapping whose keys are PlannerOptions' field names
/// (`vehicle`, `footprint`, `teb`, `hybrid_astar`, ... as nested mappings with their fields'
/// names). Missing keys keep their defaults; an unknown or mistyped key, a wrong type or a
/// non-finite number is an error naming the key; the result is validated with IsValid.
RTEB_PLANNER_EXPORT Result<PlannerOptions> LoadPlannerOptions(const std::string& yaml_path);
/// The same from YAML text (`source` names it in messages).
RTEB_PLANNER_EXPORT Result<PlannerOptions> ParsePlannerOptions(const std::string& yaml_text,
                                                                const std::string& source = "<string>");
/// Every option with its value, as YAML that ParsePlannerOptions reads back unchanged.
RTEB_PLANNER_EXPORT std::string PlannerOptionsToYaml(const PlannerOptions& options);

}  // namespace rteb
