#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rteb/core/trajectory.hpp"
#include "rteb/hal/simulated_drive.hpp"
#include "rteb/planner/planner.hpp"
#include "worlds.hpp"

namespace rteb::sim {

/// Settings of one closed-loop run (the planner's own settings are PlannerOptions).
struct SimOptions {
  /// Control (planning) rate of simulated time, Hz.
  double control_rate_hz = 10.0;
  /// The run fails when the goal is not reached in this much simulated time, seconds.
  double time_limit_s = 300.0;
  /// Range of the simulated obstacle sensor, metres ("unknown environment").
  double sensor_range_m = 8.0;
  /// Side of the square local map around the robot handed to the planner, metres.
  double local_window_m = 20.0;
  /// A run whose robot moves less than stuck_distance_m in stuck_time_s ends as "stuck" (a
  /// failure, like the timeout) instead of waiting for the time limit; 0 disables.
  double stuck_time_s = 60.0;
  double stuck_distance_m = 0.5;
  /// Success: the true pose within these tolerances of the goal (paper: 0.2 m, 0.1 rad).
  double goal_position_tolerance_m = 0.2;
  double goal_heading_tolerance_rad = 0.1;
  /// Localise through the simulated RTK-GPS receiver, NMEA and RtkGpsLocalizer (true), or
  /// hand the planner the true pose (false).
  bool use_gnss = true;
  /// Seed of the simulated devices' noise.
  std::uint32_t seed = 1;
  /// Keep every cycle's record (for JSON logs).
  bool record_cycles = false;
  /// Print every cycle's PlanResult::BriefReport() to stderr.
  bool verbose = false;
  /// Keep the band every N cycles for the picture (0: none).
  int band_every_n_cycles = 10;
};

/// One control cycle, as recorded.
struct CycleRecord {
  double time_s = 0.0;
  Pose2 truth;
  Pose2 estimate;
  double speed_mps = 0.0;
  double steering_rad = 0.0;
  PlanStatus status = PlanStatus::kNotRun;
  bool recovery = false;
  double plan_ms = 0.0;
};

/// The metrics of one run (docs/DESIGN.md section 10).
struct RunMetrics {
  bool success = false;
  bool collision = false;
  bool timeout = false;
  /// Why the run ended: "goal", "collision", "timeout" or "stuck" (no progress, see SimOptions).
  std::string end_reason = "not run";
  /// Path length driven, metres; traverse time, seconds; control effort ∫(v² + ω²) dt.
  double distance_m = 0.0;
  double time_s = 0.0;
  double control_effort = 0.0;
  /// Final position and heading error of the true pose to the goal.
  double final_position_error_m = 0.0;
  double final_heading_error_rad = 0.0;
  /// Wall-clock planning time per cycle, milliseconds, and the derived frequency 1/median.
  double plan_ms_median = 0.0;
  double plan_ms_p95 = 0.0;
  double plan_ms_max = 0.0;
  double planning_hz_median = 0.0;
  int cycles = 0;
  /// Cycles in which the recovery ran.
  int recoveries = 0;
  /// Changes of driving direction of the driven path.
  int direction_changes = 0;
};

/// Everything a run produced.
struct RunRecord {
  RunMetrics metrics;
  std::vector<Pose2> driven;          ///< true poses, one per cycle (and the final one)
  std::vector<double> speeds;         ///< true speed per driven pose
  std::vector<Eigen::Vector2d> recovery_points;
  std::vector<Trajectory> bands;      ///< every band_every_n_cycles cycles
  std::vector<CycleRecord> cycles;    ///< when record_cycles
  OccupancyGrid known;                ///< what the sensor revealed
  std::string last_message;           ///< the planner's last message
};

/// Runs `world` in closed loop: the simulated Ackermann drive (hal) moves the true pose; the
/// simulated RTK-GPS receiver emits NMEA that the real parser and localiser turn into the
/// planner's pose; a range sensor reveals the ground truth within its range into the known
/// map; every cycle the planner gets the local window of the known map (cells never seen are
/// unknown and planned through as free; beyond the world's edge is occupied) and the global
/// path from a RouteFollower over the world's route. The run ends at the goal, on a collision
/// of the exact footprint with the ground truth, or at the time limit. Deterministic for a
/// seed (planning times aside).
RunRecord RunClosedLoop(const World& world, const PlannerOptions& planner_options, const SimOptions& sim);

/// What one control period of driving did (DriveControlPeriod).
struct PeriodMotion {
  bool collided = false;  ///< the body touched the ground truth at an integration step
  Pose2 pose;             ///< the true pose at the end: the colliding one when collided
  double speed_mps = 0.0; ///< the true speed there
};

/// Moves `drive` through one control period of `dt_s` seconds in its own integration steps
/// (the same motion as one Step(dt_s)) and checks the exact footprint against `truth` after
/// each: between two control ticks the car can touch an obstacle and leave it again (a
/// reversal's overshoot, a thin obstacle crossed at speed). Adds each step's distance, control
/// effort (v² + ω²)·h and end time (from `t_s`) to `metrics`; stops at the first colliding step.
PeriodMotion DriveControlPeriod(hal::SimulatedAckermannDrive& drive, double t_s, double dt_s,
                                const OccupancyGrid& truth, const Footprint& footprint, RunMetrics* metrics);

/// The paper's baseline "TEB" from RTEB's options: the same planner without RTEB's additions —
/// the recovery and the goal aligner — and with TEB's own feasibility check: the footprint of
/// the first poses / lookahead_m against the map, nothing else (teb_local_planner's
/// isTrajectoryFeasible checks collisions only). RTEB's check also rejects bands that break the
/// turning radius or the speed limits, and looks 10 m ahead for collisions, because a rejected
/// band is what starts its recovery; plain TEB has no recovery, and stopping it for those
/// reasons would only handicap it.
inline PlannerOptions TebBaselineOptions(PlannerOptions o) {
  o.recovery_enabled = false;
  o.goal_aligner.enabled = false;
  o.teb.feasibility.collision_lookahead_m = 0.0;
  o.teb.feasibility.check_turning_radius = false;
  o.teb.feasibility.velocity_tolerance = 1e6;  // the command is clamped to the limits anyway
  o.teb.retime_speed_violations = false;     // never triggered with that tolerance; TEB has none
  return o;
}

/// An SVG picture of a run: the ground truth (light), the revealed obstacles (dark), the
/// route, the driven path coloured by speed (reverse dashed), bands, where the recovery ran,
/// start and goal.
bool WriteRunSvg(const World& world, const RunRecord& run, const Footprint& footprint, const std::string& title,
                 const std::string& path);

/// The run's metrics (and the cycle log, when recorded) as a JSON object.
std::string RunToJson(const World& world, const std::string& planner_name, const RunRecord& run);

/// Median and p-th percentile of values (copies).
double Percentile(std::vector<double> values, double p);

}  // namespace rteb::sim
