#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rteb/core/ackermann_model.hpp"
#include "rteb/core/path.hpp"
#include "rteb/core/pose2.hpp"
#include "rteb/hybrid_astar/collision_checker.hpp"
#include "rteb/hybrid_astar/export.hpp"
#include "rteb/hybrid_astar/motion_primitives.hpp"

namespace rteb {

/// Which heuristic orders the hybrid A* search.
enum class HybridAStarHeuristic {
  /// The paper's: lambda_heu * eta * ||(x, y) - (x_g, y_g)||, a weighted (greedy, not optimal)
  /// Euclidean distance that ignores heading and obstacles.
  kPaper,
  /// eta * min(lambda_f, lambda_b) * max(Reeds–Shepp length ignoring obstacles, 2-D
  /// obstacle-aware Dijkstra distance): a lower bound of the remaining cost (up to the 2-D grid's
  /// discretisation, see docs/hybrid_astar.md), so the search returns near-optimal paths.
  kAdmissible,
  /// The paper's weighting with the obstacle-aware distance in place of the Euclidean one:
  /// lambda_heu * eta * D(x, y), D the 2-D Dijkstra distance from the goal through the free
  /// space (cells of Options::heuristic_cell_m). Greedy like kPaper, but it sees walls, so the
  /// search goes round them instead of filling every bin in front of them. Not the paper's.
  kObstacleAware,
};

/// "paper" or "admissible".
RTEB_HYBRID_ASTAR_EXPORT const char* ToString(HybridAStarHeuristic heuristic);

/// The outcome of HybridAStar::Plan.
enum class HybridAStarStatus {
  /// A collision-free path from the start to the goal (within tolerance) was found.
  kFound,
  /// The vehicle collides at the start pose.
  kStartInCollision,
  /// The vehicle collides at the goal pose.
  kGoalInCollision,
  /// The start position lies outside the map.
  kStartOutsideMap,
  /// The goal position lies outside the map.
  kGoalOutsideMap,
  /// The search space is exhausted: no path exists at this discretisation.
  kNoPath,
  /// The expansion or wall-clock budget ran out first.
  kBudgetExhausted,
  /// The cancel predicate asked the search to stop.
  kCancelled,
  /// A non-finite pose or an unusable map.
  kInvalidInput,
};

/// The status' name, e.g. "found", "start in collision".
RTEB_HYBRID_ASTAR_EXPORT const char* ToString(HybridAStarStatus status);

/// What a search cost, whether or not it succeeded.
struct HybridAStarStatistics {
  /// Nodes taken from the open list and expanded.
  int expansions = 0;
  /// Nodes created (new bins reached).
  int nodes_generated = 0;
  /// Analytic Reeds–Shepp shots tried.
  int analytic_shots = 0;
  /// Of those, the shots known to collide without a collision check: no longer than a lower
  /// bound on any collision-free path to the goal (Options::bound_analytic_shots).
  int analytic_shots_bounded = 0;
  /// Calls of the collision checker.
  long long collision_checks = 0;
  /// Ways to the goal that Resume found after a map change but dropped, because a motion traced
  /// on the older map collides on the current one (the search then goes on without the nodes
  /// grown through it).
  int stale_paths_dropped = 0;
  /// Wall-clock time of this Plan (including the heuristic's precomputation) or Resume call,
  /// seconds.
  double planning_time_s = 0.0;
  /// Length of the returned path along the rear-axle arcs, metres.
  double path_length_m = 0.0;
  /// The cost g of the returned path under the paper's cost (section 4 of docs/DESIGN.md).
  double path_cost = 0.0;
  /// Number of changes of driving direction (cusps) in the returned path.
  int direction_changes = 0;
  /// True when the path ends with an analytic Reeds–Shepp shot (it then ends exactly at the goal).
  bool goal_by_analytic_shot = false;
  /// Distance from the path's last pose to the goal, metres.
  double final_position_error_m = 0.0;
  /// |heading difference| between the path's last pose and the goal, radians.
  double final_heading_error_rad = 0.0;
};

/// One edge of the search tree (for pictures): a motion from a node's parent to the node.
struct SearchTreeEdge {
  Pose2 from;
  Pose2 to;
  Direction direction = Direction::kForward;
};

/// The result of one search. Starts as a failure ("not run") and says why it failed.
struct HybridAStarResult {
  HybridAStarStatus status = HybridAStarStatus::kInvalidInput;
  /// A human-readable explanation of the status.
  std::string message = "Plan() has not run";
  /// The path (map frame), only when status is kFound: starts exactly at the start pose, ends at
  /// the goal (exactly when reached by a Reeds–Shepp shot, otherwise within the tolerances),
  /// sampled along the arcs at no more than Options::path_spacing_m, with the driving direction
  /// of each pose.
  Path path;
  HybridAStarStatistics statistics;
  /// Every edge of the search tree, only when Options::record_search_tree is true.
  std::vector<SearchTreeEdge> search_tree;

  /// True when `path` may be used (status kFound).
  bool IsSolutionUsable() const { return status == HybridAStarStatus::kFound; }
  /// One line: status, message and the main statistics.
  RTEB_HYBRID_ASTAR_EXPORT std::string BriefReport() const;
};

/// A predicate the search polls (every few expansions); returning true stops it with kCancelled.
using CancelPredicate = std::function<bool()>;

/// Hybrid A* with the paper's motion primitives, cost and heuristic: RTEB's recovery planner.
///
/// Kulathunga et al., "Resilient Timed Elastic Band Planner for Collision-Free Navigation in
/// Unknown Environments", section "Hybrid A* with novel heuristic cost"; the search over binned
/// (x, y, theta) that keeps continuous poses follows Dolgov, Thrun, Montemerlo and Diebel,
/// "Path planning for autonomous vehicles in unknown semi-structured environments" (IJRR 2010),
/// including the analytic Reeds–Shepp expansion. See docs/DESIGN.md section 4 and
/// docs/hybrid_astar.md.
///
/// Poses are rear-axle poses in the map frame of the injected CollisionChecker. A planner keeps
/// its buffers (node pool, open list, bin index) between calls so that repeated planning does
/// not allocate per node; Plan is therefore not const and one planner must not be used from
/// two threads at once.
class RTEB_HYBRID_ASTAR_EXPORT HybridAStar {
 public:
  struct Options {
    // ---- Motion primitives (paper: r_s = 0.3, r_a = 0.5, s_max = 1.0 m) ----
    /// r_s in (0, 1]: steering samples are multiples of r_s * delta_max, plus 0 and +-delta_max.
    double steering_resolution = 0.3;
    /// r_a in (0, 1]: arc lengths are s_max (1 + k r_a) up to 2 s_max.
    double arc_resolution = 0.5;
    /// s_max, metres (> 0): arcs are s_max ... 2 s_max long.
    double max_arc_length_m = 1.0;
    /// Allow backward primitives (a in [-2 s_max, -s_max]) and backward Reeds–Shepp segments.
    bool allow_reverse = true;

    // ---- Cost (paper: lambda_f = lambda_b = 1.0, lambda_s = 0.5, lambda_sc = 0.01) ----
    /// lambda_f (> 0): cost per metre driven forwards.
    double forward_weight = 1.0;
    /// lambda_b (> 0): cost per metre driven backwards.
    double backward_weight = 1.0;
    /// lambda_s (>= 0): cost per radian of |steering| per metre.
    double steering_weight = 0.5;
    /// lambda_sc (>= 0): cost per radian of steering change between consecutive primitives.
    double steering_change_weight = 0.01;
    /// Extra cost of each change of driving direction (>= 0; 0 as in the paper).
    double gear_switch_penalty = 0.0;

    // ---- Heuristic (paper: lambda_heu = 5.0, eta = 1.0001) ----
    HybridAStarHeuristic heuristic = HybridAStarHeuristic::kPaper;
    /// lambda_heu (> 0): weight of the paper's heuristic and of kObstacleAware (unused by
    /// kAdmissible).
    double heuristic_weight = 5.0;
    /// eta (>= 1): tie-breaking factor on the heuristic.
    double tie_breaking = 1.0001;
    /// Cell of kObstacleAware's 2-D distance, metres (> 0); rounded to a multiple (>= 1) of the
    /// map resolution. (kAdmissible uses xy_bin_m.)
    double heuristic_cell_m = 0.2;

    // ---- Search space ----
    /// Edge of an (x, y) bin, metres (>= 0); rounded to a multiple (>= 1) of the map resolution.
    /// 0 (the default) scales the bin with the vehicle: half the larger of the wheelbase and the
    /// shortest primitive (max_arc_length_m), 0.5 m for the Hunter 2.0 with the paper's s_max and
    /// 1.0 m for a car of 2 m wheelbase (HybridAStar::XyBinFor gives the edge a search uses).
    double xy_bin_m = 0.0;
    /// Number of heading bins (>= 4; 72 = 5 degrees).
    int heading_bins = 72;
    /// Largest distance any body point moves between two collision checks, metres; the search
    /// uses min(this, half the map resolution) (> 0).
    double collision_step_m = 0.05;

    // ---- Goal ----
    /// The goal is reached within this distance, metres (> 0).
    double goal_position_tolerance_m = 0.2;
    /// ... and this heading difference, radians (> 0).
    double goal_heading_tolerance_rad = 0.1;
    /// Try a collision-checked analytic Reeds–Shepp shot to the exact goal on the start node and
    /// on every N-th expansion (>= 0; 0 disables the shots).
    int analytic_shot_interval = 5;
    /// Once a search has tried 16 shots, skip the collision check of every later shot that is
    /// no longer than a lower bound on any collision-free path from its node to the goal (a
    /// breadth-first search through the free space): such a shot cannot pass, so the search is
    /// the same either way, only faster where shots keep failing behind an obstacle.
    bool bound_analytic_shots = true;

    // ---- Budget ----
    /// Largest number of expansions (> 0).
    int max_expansions = 200000;
    /// Wall-clock limit of one Plan call, seconds (> 0).
    double max_planning_time_s = 1.0;

    // ---- Output ----
    /// Largest distance between consecutive poses of the returned path, metres (> 0).
    double path_spacing_m = 0.1;
    /// Keep every search-tree edge in the result (for pictures; costs memory).
    bool record_search_tree = false;

    /// True when every field is finite and in bounds; otherwise `why` (if not null) names the
    /// field and the bound it breaks.
    bool IsValid(std::string* why) const;
  };

  /// Throws std::invalid_argument when the model or the options are invalid.
  HybridAStar(const AckermannModel& model, const Options& options);
  explicit HybridAStar(const AckermannModel& model);
  ~HybridAStar();
  HybridAStar(HybridAStar&&) noexcept;
  HybridAStar& operator=(HybridAStar&&) noexcept;
  HybridAStar(const HybridAStar&) = delete;
  HybridAStar& operator=(const HybridAStar&) = delete;

  /// Plans from `start` to `goal` (map frame) against `checker`. `cancel` (may be empty) is
  /// polled during the search. Never throws for bad input: every failure is a status.
  HybridAStarResult Plan(const Pose2& start, const Pose2& goal, const CollisionChecker& checker,
                         const CancelPredicate& cancel = CancelPredicate());

  /// True when the last Plan or Resume stopped because its budget (max_expansions or
  /// max_planning_time_s) ran out; the search can then be continued with Resume.
  bool CanResume() const;
  /// Continues the search of the last Plan from where its budget ran out, with a fresh budget
  /// of max_expansions and max_planning_time_s: a search too large for one control cycle can be
  /// spread over several while the robot waits. The start and goal stay those of that Plan
  /// (search_start(), search_goal()). When `checker` promises the answers of the last call
  /// (the same non-zero CollisionChecker::Revision(), e.g. an unchanged DistanceMap), the search
  /// goes on exactly as one uninterrupted search. Otherwise — the map updated, or a checker that
  /// promises nothing — every motion traced from here on is checked against it without leaning
  /// on clearances measured before, and the rays' sampling and the kAdmissible / kObstacleAware
  /// 2-D field are made anew from it; the start and the goal are checked first (outside the
  /// map or in collision ends the search), and a way to the goal is returned only once every
  /// motion on it, those traced before included, is free on the current map: otherwise its
  /// first colliding node and every node grown from it leave the search, which goes on (the
  /// result's statistics.stale_paths_dropped counts these). A resumed search that runs dry
  /// after a change starts afresh on the current map within the call's time budget, so that
  /// kNoPath always comes from a search on one map. Bins the old 2-D field ruled out stay ruled
  /// out. The statistics' expansions, nodes, shots and collision
  /// checks count the whole search; the planning time this call. Without a search to continue
  /// it returns kInvalidInput.
  HybridAStarResult Resume(const CollisionChecker& checker, const CancelPredicate& cancel = CancelPredicate());
  /// The start and goal of the last Plan.
  const Pose2& search_start() const;
  const Pose2& search_goal() const;

  const Options& options() const;
  const AckermannModel& model() const;
  /// The control set U the search expands with.
  const std::vector<MotionPrimitive>& primitives() const;
  /// The (x, y) bin edge a search on a map of cell size `resolution_m` (> 0) uses, metres:
  /// Options::xy_bin_m, or the vehicle-scaled edge when that is 0, rounded to a whole number
  /// (>= 1) of map cells.
  double XyBinFor(double resolution_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rteb
