#pragma once

#include <cmath>
#include <string>

#include "rteb/core/ackermann_model.hpp"
#include "rteb/core/angle.hpp"
#include "rteb/core/collision.hpp"
#include "rteb/core/footprint.hpp"

namespace rteb {

/// The sparse linear solver Levenberg–Marquardt uses for its normal equations. They map one to
/// one onto Ceres' `LinearSolverType` (and, for the sparse Cholesky variants, the sparse linear
/// algebra library). `benchmarks/teb/teb_benchmark.cpp` (BM_TebLinearSolver) measures all of
/// them on the band; the fastest is the default (docs/performance.md).
enum class TebLinearSolver {
  kSparseNormalCholeskySuiteSparse,  ///< SPARSE_NORMAL_CHOLESKY with SuiteSparse (CHOLMOD).
  kSparseNormalCholeskyEigen,        ///< SPARSE_NORMAL_CHOLESKY with Eigen's simplicial LDLT.
  kSparseNormalCholeskyCxSparse,     ///< SPARSE_NORMAL_CHOLESKY with CXSparse.
  kDenseNormalCholesky,              ///< DENSE_NORMAL_CHOLESKY (Eigen LLT of J^T J).
  kDenseQr,                          ///< DENSE_QR (Householder QR of J).
  kDenseSchur,                       ///< DENSE_SCHUR (eliminate the time intervals, dense S).
  kSparseSchur,                      ///< SPARSE_SCHUR with SuiteSparse.
  kIterativeSchur,                   ///< ITERATIVE_SCHUR with a Jacobi preconditioner.
  kCgnr,                             ///< CGNR (conjugate gradients on the normal equations).
};

/// The name of a linear solver, for reports and benchmark labels.
inline const char* ToString(TebLinearSolver s) {
  switch (s) {
    case TebLinearSolver::kSparseNormalCholeskySuiteSparse: return "sparse_normal_cholesky_suitesparse";
    case TebLinearSolver::kSparseNormalCholeskyEigen: return "sparse_normal_cholesky_eigen";
    case TebLinearSolver::kSparseNormalCholeskyCxSparse: return "sparse_normal_cholesky_cxsparse";
    case TebLinearSolver::kDenseNormalCholesky: return "dense_normal_cholesky";
    case TebLinearSolver::kDenseQr: return "dense_qr";
    case TebLinearSolver::kDenseSchur: return "dense_schur";
    case TebLinearSolver::kSparseSchur: return "sparse_schur";
    case TebLinearSolver::kIterativeSchur: return "iterative_schur";
    case TebLinearSolver::kCgnr: return "cgnr";
  }
  return "invalid";
}

/// How the feasibility check (rteb::CheckFeasibility) judges a band: which part of it is
/// checked and how much slack the soft constraints get. docs/DESIGN.md section 6.
struct FeasibilityOptions {
  /// The first `check_poses` poses of the band (from the robot's pose) are checked, like TEB's
  /// `feasibility_check_no_poses` (default 5). >= 1.
  int check_poses = 5;
  /// When > 0, the checked part is extended to cover at least this much band length from the
  /// start, metres (a look-ahead distance); 0 checks only `check_poses`. Default 3 m (2 s at
  /// 1.5 m/s): five poses alone cover as little as 1 m where the band bunches up before an
  /// obstacle, too late to start a recovery.
  double lookahead_m = 3.0;
  /// When larger than the checked part above, the footprint collision check alone goes on up to
  /// this much band length from the start, metres (0: no further). A band that will run through
  /// a known obstacle a few metres on is a wrong plan even while its first metres are fine; the
  /// speed and turning-radius limits of such far segments are left to later optimisations.
  double collision_lookahead_m = 0.0;
  /// Largest distance between two collision-checked poses along a segment, metres; the band is
  /// interpolated (position linearly, heading along the shorter arc) to respect it. > 0.
  double interpolation_step_m = 0.05;
  /// Largest heading change between two collision-checked poses, radians. > 0.
  double interpolation_step_rad = 0.05;
  /// A segment's speed may exceed its limit (max_speed_mps forwards, max_reverse_speed_mps
  /// backwards) by this fraction before it counts as infeasible; the band's limits are soft.
  /// >= 0. With reversing forbidden, any backward speed beyond 0.01 m/s fails.
  double velocity_tolerance = 0.1;
  /// A segment's turning radius may fall short of rho_min by this fraction. In [0, 1).
  double turning_radius_tolerance = 0.05;
  /// Whether to check the turning radius at all (car-like robots: yes).
  bool check_turning_radius = true;
  /// A segment longer than 1 cm whose chord leaves the mean of its two headings by more than
  /// this (forwards or backwards), radians, moves sideways, which a car cannot: infeasible. The
  /// band's non-holonomic term is soft; on an arc of a bicycle the chord is the mean heading.
  /// In (0, pi/2]; pi/2 (the default) turns the check off: at 0.35 rad it made the planner's
  /// recovery run twice as often in closed loop for fewer successes (docs/teb.md).
  double nonholonomic_tolerance_rad = kPi / 2.0;
  /// How unknown and out-of-map cells count in the footprint collision check.
  CollisionPolicy collision_policy;

  /// True when every field is inside its bound; otherwise `why` (if not null) names the field.
  bool IsValid(std::string* why) const {
    auto fail = [why](const std::string& msg) {
      if (why) *why = "FeasibilityOptions: " + msg;
      return false;
    };
    if (check_poses < 1) return fail("check_poses must be >= 1");
    if (!(std::isfinite(lookahead_m) && lookahead_m >= 0.0)) return fail("lookahead_m must be finite and >= 0");
    if (!(std::isfinite(collision_lookahead_m) && collision_lookahead_m >= 0.0))
      return fail("collision_lookahead_m must be finite and >= 0");
    if (!(std::isfinite(interpolation_step_m) && interpolation_step_m > 0.0))
      return fail("interpolation_step_m must be finite and > 0");
    if (!(std::isfinite(interpolation_step_rad) && interpolation_step_rad > 0.0))
      return fail("interpolation_step_rad must be finite and > 0");
    if (!(std::isfinite(velocity_tolerance) && velocity_tolerance >= 0.0))
      return fail("velocity_tolerance must be finite and >= 0");
    if (!(std::isfinite(turning_radius_tolerance) && turning_radius_tolerance >= 0.0 &&
          turning_radius_tolerance < 1.0))
      return fail("turning_radius_tolerance must be in [0, 1)");
    if (!(nonholonomic_tolerance_rad > 0.0 && nonholonomic_tolerance_rad <= kPi / 2.0))
      return fail("nonholonomic_tolerance_rad must be in (0, pi/2]");
    return true;
  }
};

/// Every parameter of the timed-elastic-band optimiser (rteb::TebOptimizer). Defaults are the
/// reference defaults of the original TEB (Rösmann et al. 2012, 2013, 2017; teb_local_planner's
/// TebConfig) as listed in docs/DESIGN.md section 6, except where a field's comment says otherwise
/// and why. Weights multiply squared residuals (cost = weight * error^2, as in g2o); errors are
/// hinge penalties with the margin `penalty_epsilon` (docs/teb.md lists every term).
struct TebOptions {
  // ---- Vehicle ----
  /// Kinematic limits (speed, reverse speed, acceleration, wheelbase, steering limit ->
  /// rho_min). max_reverse_speed_mps = 0 forbids reversing.
  AckermannModel model = AckermannModel::Hunter2();
  /// The body; the obstacle term keeps its `footprint_circles` covering circles clear.
  Footprint footprint = Footprint::Hunter2();
  /// Number of covering circles of the footprint used by the obstacle term (>= 1).
  int footprint_circles = 3;
  /// Largest yaw rate, rad/s (TEB max_vel_theta = 0.3). > 0.
  double max_angular_speed_radps = 0.3;
  /// Largest yaw acceleration, rad/s^2 (TEB acc_lim_theta = 0.5). > 0.
  double max_angular_accel_radps2 = 0.5;

  // ---- Band ----
  /// Reference time interval between poses, seconds (TEB dt_ref = 0.3). > 0.
  double dt_ref_s = 0.3;
  /// Hysteresis of the auto-resize, seconds (TEB dt_hysteresis = 0.1): an interval longer than
  /// dt_ref + hysteresis is split, one shorter than dt_ref - hysteresis merged. In [0, dt_ref).
  double dt_hysteresis_s = 0.1;
  /// Smallest number of poses, start and goal included (TEB min_samples = 3). >= 3.
  int min_samples = 3;
  /// Largest number of poses (TEB max_samples = 500). In [min_samples, kMaxSamplesLimit].
  int max_samples = 500;
  /// The largest max_samples allowed: a band's memory and the Ceres problem grow with it, and
  /// INT_MAX would overflow the reservations.
  static constexpr int kMaxSamplesLimit = 100000;
  /// Split and merge intervals towards dt_ref before every outer iteration (TEB teb_autosize).
  bool auto_resize = true;
  /// Smallest time interval the optimiser may choose, seconds (a bound on every Delta T). > 0.
  double min_dt_s = 0.01;
  /// When the goal lies behind the start and reversing is allowed, a straight-line band is
  /// initialised driving backwards (TEB allow_init_with_backwards_motion). Default true here
  /// (TEB: false): RTEB is meant to use the car's reverse gear.
  bool allow_init_with_backwards_motion = true;
  /// Warm start: the band is reinitialised when the goal moves more than this, metres (TEB
  /// force_reinit_new_goal_dist = 1.0). > 0.
  double reinit_goal_distance_m = 1.0;
  /// ... or turns by more than this, radians (TEB force_reinit_new_goal_angular = pi/4). > 0.
  double reinit_goal_angle_rad = 0.78;
  /// Warm start: how many poses past the first are searched for the one nearest to the new
  /// start (passed poses before it are pruned). >= 1.
  int prune_lookahead_poses = 10;
  /// The goal velocity is left free (no goal acceleration term) instead of being the request's
  /// goal velocity (TEB free_goal_vel = false).
  bool free_goal_velocity = false;

  // ---- Optimisation ----
  /// Outer iterations: auto-resize, (re)build, solve, adapt the obstacle weight (TEB
  /// no_outer_iterations = 4). >= 1.
  int outer_iterations = 4;
  /// Levenberg–Marquardt iterations per outer iteration (TEB no_inner_iterations = 5). >= 1.
  int inner_iterations = 5;
  /// Margin of every hinge penalty, in the unit of its quantity (TEB penalty_epsilon = 0.1).
  /// Default 0.05 here: a 0.1 margin on a 1.5 m/s car slows free-space driving by more than 5 %
  /// of the time-optimal profile. >= 0.
  double penalty_epsilon = 0.05;
  /// An inner solve stops when the relative cost decrease falls below this (Ceres
  /// function_tolerance). A warm band stops after one or two iterations. > 0.
  double function_tolerance = 1e-4;
  /// Linear solver of each LM step (see BM_TebLinearSolver).
  TebLinearSolver linear_solver = TebLinearSolver::kSparseNormalCholeskySuiteSparse;

  // ---- Weights ----
  /// Time optimality, Sum Delta T^2 (TEB weight_optimaltime = 1). >= 0.
  double weight_optimal_time = 1.0;
  /// Speed outside [-max_reverse_speed, max_speed] (TEB weight_max_vel_x = 2). >= 0.
  double weight_max_velocity = 2.0;
  /// Yaw rate beyond max_angular_speed (TEB weight_max_vel_theta = 1). >= 0.
  double weight_max_angular_velocity = 1.0;
  /// Acceleration beyond max_accel, also from the start and to the goal velocity (TEB
  /// weight_acc_lim_x = 1). >= 0.
  double weight_acceleration = 1.0;
  /// Yaw acceleration beyond max_angular_accel (TEB weight_acc_lim_theta = 1). >= 0.
  double weight_angular_acceleration = 1.0;
  /// Non-holonomic kinematics, consecutive poses on a common arc (TEB weight_kinematics_nh =
  /// 1000). >= 0.
  double weight_kinematics_nh = 1000.0;
  /// Turning radius below rho_min, error max(0, rho_min - rho) in metres. Default 100 here
  /// (TEB weight_kinematics_turning_radius = 1): with 1, 3 of 20 random free-space bands turned
  /// up to 37 % tighter than rho_min; with 100 every segment kept rho_min within 2 %
  /// (tests/teb/optimizer_test.cpp, RandomPairsRespectTurningRadius). >= 0.
  double weight_kinematics_turning_radius = 100.0;
  /// Backward motion, used only when the model forbids reversing (max_reverse_speed_mps = 0):
  /// the error is max(0, -cos(motion, heading)) (TEB's forward-drive term, made scale-free so that
  /// bunched-up short segments cannot reverse cheaply; TEB weight_kinematics_forward_drive = 1 for
  /// differential drives only). 1e4 so that "forbidden" means it. >= 0.
  double weight_kinematics_forward_drive = 10000.0;
  /// Obstacle clearance below min_obstacle_dist (TEB weight_obstacle = 50), multiplied by
  /// `weight_adapt_factor` after every outer iteration. >= 0.
  double weight_obstacle = 50.0;
  /// Clearance below inflation_dist (TEB weight_inflation = 0.1). >= 0.
  double weight_inflation = 0.1;
  /// Distance to the via-points (TEB weight_viapoint = 1). >= 0.
  double weight_viapoint = 1.0;
  /// Segment length, Sum |d|^2 (TEB weight_shortest_path = 0, i.e. off). >= 0.
  double weight_shortest_path = 0.0;
  /// The obstacle weight's factor per outer iteration (TEB weight_adapt_factor = 2). >= 1.
  double weight_adapt_factor = 2.0;

  // ---- Obstacles ----
  /// Clearance every covering circle should keep, metres (TEB min_obstacle_dist = 0.5). >= 0.
  double min_obstacle_dist_m = 0.5;
  /// Clearance below which the weak inflation penalty acts, metres (TEB inflation_dist = 0.6).
  /// >= min_obstacle_dist_m.
  double inflation_dist_m = 0.6;
  /// Extra obstacle samples between consecutive poses (the pose interpolated at 1/(k+1),
  /// 2/(k+1), ...), so that no segment cuts an obstacle between its poses. 0 = poses only (TEB).
  int obstacle_samples_per_segment = 1;

  // ---- Feasibility ----
  /// Run the feasibility check after optimising and put its verdict into the summary.
  bool check_feasibility = true;
  /// When the check fails because a segment is too fast, slow the band's too-fast segments
  /// down to the speed limits (TimedElasticBand::LimitSegmentSpeeds: longer time intervals, the
  /// same poses) and check again. The speed limit is a soft constraint of the optimisation and can
  /// be overshot where stronger terms pull (a band optimised from a reversing recovery path
  /// overshot the 1.0 m/s reverse limit by 20-30 %), while a too-fast segment is the one
  /// violation that time alone repairs. Not part of TEB; false gives TEB's verdict.
  bool retime_speed_violations = true;
  /// How the band is judged.
  FeasibilityOptions feasibility;

  /// True when every field is inside its bound; otherwise `why` (if not null) names the field
  /// and the bound it breaks.
  bool IsValid(std::string* why) const {
    auto fail = [why](const std::string& msg) {
      if (why) *why = "TebOptions: " + msg;
      return false;
    };
    auto finite_ge = [](double v, double lo) { return std::isfinite(v) && v >= lo; };
    auto finite_gt = [](double v, double lo) { return std::isfinite(v) && v > lo; };
    std::string sub;
    if (!model.IsValid(&sub)) return fail("model: " + sub);
    if (!footprint.IsValid(&sub)) return fail("footprint: " + sub);
    if (!feasibility.IsValid(&sub)) return fail("feasibility: " + sub);
    if (footprint_circles < 1) return fail("footprint_circles must be >= 1");
    if (!finite_gt(max_angular_speed_radps, 0.0)) return fail("max_angular_speed_radps must be finite and > 0");
    if (!finite_gt(max_angular_accel_radps2, 0.0)) return fail("max_angular_accel_radps2 must be finite and > 0");
    if (!finite_gt(dt_ref_s, 0.0)) return fail("dt_ref_s must be finite and > 0");
    if (!(finite_ge(dt_hysteresis_s, 0.0) && dt_hysteresis_s < dt_ref_s))
      return fail("dt_hysteresis_s must be in [0, dt_ref_s)");
    if (min_samples < 3) return fail("min_samples must be >= 3");
    if (max_samples < min_samples) return fail("max_samples must be >= min_samples");
    if (max_samples > kMaxSamplesLimit)
      return fail("max_samples must be <= " + std::to_string(kMaxSamplesLimit));
    if (!(finite_gt(min_dt_s, 0.0) && min_dt_s < dt_ref_s)) return fail("min_dt_s must be in (0, dt_ref_s)");
    if (!finite_gt(reinit_goal_distance_m, 0.0)) return fail("reinit_goal_distance_m must be finite and > 0");
    if (!finite_gt(reinit_goal_angle_rad, 0.0)) return fail("reinit_goal_angle_rad must be finite and > 0");
    if (prune_lookahead_poses < 1) return fail("prune_lookahead_poses must be >= 1");
    if (outer_iterations < 1) return fail("outer_iterations must be >= 1");
    if (inner_iterations < 1) return fail("inner_iterations must be >= 1");
    if (!finite_ge(penalty_epsilon, 0.0)) return fail("penalty_epsilon must be finite and >= 0");
    if (!finite_gt(function_tolerance, 0.0)) return fail("function_tolerance must be finite and > 0");
    const double weights[] = {weight_optimal_time,         weight_max_velocity,  weight_max_angular_velocity,
                              weight_acceleration,         weight_angular_acceleration, weight_kinematics_nh,
                              weight_kinematics_turning_radius, weight_kinematics_forward_drive,
                              weight_obstacle,             weight_inflation,     weight_viapoint,
                              weight_shortest_path};
    const char* names[] = {"weight_optimal_time",         "weight_max_velocity",  "weight_max_angular_velocity",
                           "weight_acceleration",         "weight_angular_acceleration", "weight_kinematics_nh",
                           "weight_kinematics_turning_radius", "weight_kinematics_forward_drive",
                           "weight_obstacle",             "weight_inflation",     "weight_viapoint",
                           "weight_shortest_path"};
    for (int i = 0; i < 12; ++i)
      if (!finite_ge(weights[i], 0.0)) return fail(std::string(names[i]) + " must be finite and >= 0");
    if (!finite_ge(weight_adapt_factor, 1.0)) return fail("weight_adapt_factor must be finite and >= 1");
    if (!finite_ge(min_obstacle_dist_m, 0.0)) return fail("min_obstacle_dist_m must be finite and >= 0");
    if (!(finite_ge(inflation_dist_m, min_obstacle_dist_m)))
      return fail("inflation_dist_m must be finite and >= min_obstacle_dist_m");
    if (obstacle_samples_per_segment < 0) return fail("obstacle_samples_per_segment must be >= 0");
    return true;
  }
};

}  // namespace rteb
