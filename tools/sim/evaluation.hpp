#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "closed_loop.hpp"
#include "rteb/core/result.hpp"
#include "rteb/planner/planner.hpp"
#include "worlds.hpp"

namespace rteb::sim {

/// The experiments rteb_eval runs: the paper's three (docs/DESIGN.md section 10) and a sweep over
/// map files with given start/goal pairs (the MRPB maps and their config.txt poses).
enum class Experiment { kGoalAlignment, kNarrowGap, kDensity, kMaps };

/// "goal-alignment", "narrow-gap", "density", "maps".
const char* ToString(Experiment experiment);
/// The inverse of ToString; an unknown name is an error that lists the valid ones.
Result<Experiment> ParseExperiment(const std::string& name);

/// Which runs get an SVG picture: none, the first run of every (scenario, planner), or all.
enum class SvgMode { kNone, kFirst, kAll };
const char* ToString(SvgMode mode);

/// Budget of the admissible hybrid A* that gives a world's reference shortest feasible length.
struct ReferenceOptions {
  /// Wall-clock limit, seconds (> 0).
  double max_planning_time_s = 10.0;
  /// Largest number of expansions (> 0).
  int max_expansions = 2000000;
  /// Skip the reference (path ratio n/a, "not computed").
  bool enabled = true;
};

/// A world's reference path: the admissible hybrid A* (HybridAStarHeuristic::kAdmissible) on the
/// whole ground-truth map from the start to the goal, with the planner's vehicle, footprint and
/// goal tolerances. Unknown cells of the ground truth count as free (as for the simulated
/// robot's collisions), the world's edge as a wall.
struct ReferencePath {
  bool ok = false;
  /// Length of the path along the rear-axle arcs, metres (when ok).
  double length_m = std::numeric_limits<double>::quiet_NaN();
  /// When !ok: why (the search's status and message), e.g. "no path: ...".
  std::string message = "not computed";
  /// Wall-clock time of the search (incl. the distance map), seconds.
  double planning_time_s = 0.0;
};

/// Computes the reference path of `world` (thread-safe: everything it uses is local).
ReferencePath ComputeReference(const World& world, const PlannerOptions& options, const ReferenceOptions& reference);

/// Everything rteb_eval is asked to do (its command line; see docs/evaluation.md).
struct EvalConfig {
  Experiment experiment = Experiment::kDensity;
  /// "rteb" (recovery on) and/or "teb" (the same planner with recovery off), in this order.
  std::vector<std::string> planners = {"rteb", "teb"};
  /// Runs per scenario (per world and start/goal pair for narrow-gap); 0 = the experiment's
  /// default (goal-alignment 10, narrow-gap 20, density 5, maps 1).
  int runs = 0;
  /// Base seed: worlds and the simulated devices' noise are derived from it.
  std::uint32_t seed = 1;
  /// Worker threads (>= 1); each job builds its own planner.
  int jobs = 1;
  /// Output folder; empty = build/eval/<experiment>.
  std::string out_dir;
  /// Planner options (YAML); empty = the defaults (plus the parking adjustment for
  /// goal-alignment, see ParkingAdjustment).
  std::string options_path;
  SvgMode svg = SvgMode::kFirst;
  /// maps: ROS map YAML / Moving AI .map files, each FILE (every test of the config.txt beside
  /// it) or FILE:TEST (that test only). Empty = every data/maps/mrpb/*/map.yaml.
  std::vector<std::string> maps;
  /// Optional subset of the scenarios: goal-alignment lateral displacements (m), density
  /// densities (fraction, or percent when > 1), narrow-gap start/goal pairs (0..3).
  std::vector<double> scenarios;
  /// narrow-gap: number of random worlds (seeds seed .. seed + worlds - 1).
  int narrow_worlds = 5;
  /// Settings of every closed-loop run (its seed is set per run).
  SimOptions sim;
  ReferenceOptions reference;
  /// Show a progress bar on stderr.
  bool progress = true;
  /// --help was given (nothing else is done).
  bool help = false;
};

/// The command line of rteb_eval (without the program name). Errors name the flag.
Result<EvalConfig> ParseEvalArguments(const std::vector<std::string>& args);
/// The usage text.
std::string EvalUsage();

/// The planner options the goal-alignment experiment uses when no --options file is given:
/// the defaults with the goal aligner approaching in reverse (pull up ahead of the slot, then
/// back in, as a driver parks) and smaller TEB clearances, min_obstacle_dist 0.25 m and
/// inflation 0.4 m, because the default 0.5 m clearance does not fit between the parked boxes
/// and the curb (docs/results.md, section 1).
PlannerOptions ParkingAdjustment(PlannerOptions options);

/// A column group of the results: the runs aggregated together.
struct EvalScenario {
  std::string name;         ///< short, for table headers, e.g. "S1", "30 %", "maze #2"
  std::string description;  ///< e.g. "lateral 2.0 m"
};

/// One world (with its start and goal) of an experiment.
struct EvalCase {
  int scenario = 0;
  std::string spec;  ///< MakeWorld specification
  std::uint32_t world_seed = 0;
  World world;
  ReferencePath reference;
  /// Non-empty when the start or goal is unusable for the footprint (maps sweep only: such a
  /// case is reported as failed with this reason and not run).
  std::string invalid_reason;
};

/// One closed-loop run to do.
struct EvalJob {
  int case_index = 0;
  int planner_index = 0;
  int run = 1;  ///< 1-based run number within its (case, planner)
  std::uint32_t sim_seed = 0;
};

/// The experiment laid out: scenarios, worlds, planners (with their options) and jobs.
struct ExperimentPlan {
  Experiment experiment = Experiment::kDensity;
  std::vector<EvalScenario> scenarios;
  std::vector<EvalCase> cases;
  std::vector<std::string> planners;
  /// Options per planner index (already adjusted: teb has recovery off).
  std::vector<PlannerOptions> options;
  std::vector<EvalJob> jobs;
  /// Human-readable notes for the results (option adjustments, skipped cases, ...).
  std::vector<std::string> notes;
};

/// Builds the worlds and the jobs of `config` and validates them (and the options file): an
/// unreadable map, a start or goal inside an obstacle (except in the maps sweep without an
/// explicit test number, where the case is kept as invalid), malformed options are errors.
/// Does not compute the references and touches no file.
Result<ExperimentPlan> PrepareExperiment(const EvalConfig& config);

/// Runs fn(0) .. fn(n-1) on `threads` std::threads (at most n); fn must be thread-safe.
/// `stop` (may be null) stops handing out new indices once true. Returns how many ran.
int ParallelFor(int n, int threads, const std::function<void(int)>& fn, const std::atomic<bool>* stop = nullptr);

/// Computes every case's reference (in parallel, config.jobs threads); `stop` (may be null)
/// skips the searches not yet started once true.
void ComputeReferences(const EvalConfig& config, ExperimentPlan* plan, const std::atomic<bool>* stop = nullptr);

/// The result of one job (or of an invalid case, which has no run).
struct EvalRunResult {
  int job = -1;  ///< index into ExperimentPlan::jobs; -1 for an invalid case
  int scenario = 0;
  int case_index = 0;
  std::string scenario_name;
  std::string world;
  std::uint32_t world_seed = 0;
  std::string planner;
  int run = 0;
  std::uint32_t sim_seed = 0;
  RunMetrics metrics;
  /// Start–goal straight-line distance, metres.
  double straight_line_m = 0.0;
  /// The case's reference length (NaN when n/a) and reference / driven length on success (NaN
  /// otherwise).
  double reference_length_m = std::numeric_limits<double>::quiet_NaN();
  double path_ratio = std::numeric_limits<double>::quiet_NaN();
  /// Every cycle's planning time, milliseconds (pooled in the aggregates).
  std::vector<double> plan_ms;
  /// The driven true poses (for determinism checks; not written out).
  std::vector<Pose2> driven;
  std::string last_message;
  /// RunToJson's record with the fields above added.
  std::string json;
  /// Why the run's picture could not be written (empty when it was, or none was asked for).
  std::string svg_error;
  /// The SVG written for this run ("" if none).
  std::string svg_path;
};

/// Runs one job: the closed loop with the job's planner and seed, the metrics, the path ratio,
/// and the SVG when `svg_path` is not empty. Thread-safe.
EvalRunResult RunEvalJob(const ExperimentPlan& plan, int job_index, const SimOptions& sim,
                         const std::string& svg_path = std::string());

/// The result row of an invalid case (one per planner): failed, end_reason "invalid", the
/// reason as last_message.
EvalRunResult InvalidCaseResult(const ExperimentPlan& plan, int case_index, int planner_index);

/// Mean and sample standard deviation (n - 1 in the denominator; 0 for one value; NaN for none).
struct MeanSd {
  int n = 0;
  double mean = std::numeric_limits<double>::quiet_NaN();
  double sd = std::numeric_limits<double>::quiet_NaN();
};
MeanSd ComputeMeanSd(const std::vector<double>& values);

/// The aggregate of one (scenario, planner).
struct EvalAggregate {
  int scenario = 0;
  std::string scenario_name;
  std::string planner;
  int runs = 0;  ///< runs that ran: success + collision + timeout (the cases not run are `invalid`)
  int successes = 0;
  int collisions = 0;
  int timeouts = 0;  ///< time limit or stuck (both are "timeout" in RunMetrics)
  int stuck = 0;     ///< of which ended as stuck
  int invalid = 0;   ///< cases not run (start/goal unusable)
  double success_rate = 0.0, collision_rate = 0.0, timeout_rate = 0.0;
  /// Over successful runs only.
  MeanSd distance_m, time_s, control_effort, path_ratio;
  /// Over all runs that ran.
  MeanSd recoveries;
  int total_recoveries = 0;
  /// Pooled over every cycle of every run that ran, milliseconds; frequency = 1000 / median.
  double plan_ms_median = std::numeric_limits<double>::quiet_NaN();
  double plan_ms_p95 = std::numeric_limits<double>::quiet_NaN();
  double plan_ms_max = std::numeric_limits<double>::quiet_NaN();
  double planning_hz_median = std::numeric_limits<double>::quiet_NaN();
  int cycles = 0;
  /// Successful runs without a reference (their path ratio is n/a).
  int ratio_missing = 0;
};

/// Aggregates per (scenario, planner), scenarios in plan order, planners in plan order.
std::vector<EvalAggregate> Aggregate(const ExperimentPlan& plan, const std::vector<EvalRunResult>& results);

/// "12.3 ± 4.5" (precision digits after the point), "12.3" for one value, "—" for none.
std::string FormatMeanSd(const MeanSd& value, int precision);

/// results.md: a table laid out like the paper's (rows = metrics, columns = planner per
/// scenario; transposed — one row per (scenario, planner) — when that would exceed 10 columns),
/// the reference paths' status and the notes.
std::string ResultsMarkdown(const EvalConfig& config, const ExperimentPlan& plan,
                            const std::vector<EvalAggregate>& aggregates, const std::vector<EvalRunResult>& results);
/// results.csv: a header and one row per run.
std::string ResultsCsv(const ExperimentPlan& plan, const std::vector<EvalRunResult>& results);
/// results.json: the configuration, the per-run records and the aggregates.
std::string ResultsJson(const EvalConfig& config, const ExperimentPlan& plan, const std::vector<EvalAggregate>& aggregates,
                        const std::vector<EvalRunResult>& results);

/// The whole program: parse, prepare, compute references, run the jobs on the thread pool
/// (appending each record to OUT/runs.jsonl as it finishes), write results.md/.csv/.json and
/// print the table. Returns the exit status: 0 done, 1 error (message on stderr, nothing
/// written), 2 usage error, 130 interrupted through `stop` (the finished runs are written).
int RunEvaluationCli(const std::vector<std::string>& args, const std::atomic<bool>* stop = nullptr);

}  // namespace rteb::sim
