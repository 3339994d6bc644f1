#include "evaluation.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include "scenario.hpp"

namespace rteb::sim {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::path(RTEB_TEST_TMP_DIR) / ("evaluation_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

EvalConfig ParseOrDie(const std::vector<std::string>& args) {
  const Result<EvalConfig> c = ParseEvalArguments(args);
  if (!c) throw std::runtime_error(c.error());
  return c.value();
}

ExperimentPlan PrepareOrDie(const EvalConfig& config) {
  Result<ExperimentPlan> p = PrepareExperiment(config);
  if (!p) throw std::runtime_error(p.error());
  return std::move(p.value());
}

// The planner's only wall-clock budgets are the hybrid A* and smoother time limits; lifted, the
// expansion and iteration budgets decide, and a run is a function of its seed.
void MakeDeterministic(ExperimentPlan* plan) {
  for (PlannerOptions& o : plan->options) {
    o.hybrid_astar.max_planning_time_s = 60.0;
    o.smoother.max_solver_time_s = 60.0;
  }
}

bool AllFinite(const RunMetrics& m) {
  for (double v : {m.distance_m, m.time_s, m.control_effort, m.final_position_error_m, m.final_heading_error_rad,
                   m.plan_ms_median, m.plan_ms_p95, m.plan_ms_max, m.planning_hz_median})
    if (!std::isfinite(v)) return false;
  return true;
}

// The properties every finished run must have.
void ExpectConsistent(const EvalRunResult& r, const EvalConfig& config, const ExperimentPlan& plan) {
  const RunMetrics& m = r.metrics;
  const World& world = plan.cases[static_cast<std::size_t>(r.case_index)].world;
  SCOPED_TRACE(r.world + " " + r.planner + " " + m.end_reason + ": " + r.last_message);
  EXPECT_TRUE(AllFinite(m));
  EXPECT_GE(m.distance_m, 0.0);
  EXPECT_GE(m.control_effort, 0.0);
  EXPECT_GT(m.cycles, 0);
  EXPECT_LE(m.time_s, config.sim.time_limit_s + 1.0 / config.sim.control_rate_hz + 1e-9);
  EXPECT_NEAR(m.time_s, m.cycles / config.sim.control_rate_hz, 1e-6);
  EXPECT_EQ(static_cast<int>(r.plan_ms.size()), m.cycles);
  EXPECT_LE(m.recoveries, m.cycles);
  if (r.planner == "teb") {
    EXPECT_EQ(m.recoveries, 0);
  }
  EXPECT_LE(m.plan_ms_median, m.plan_ms_p95 + 1e-12);
  EXPECT_LE(m.plan_ms_p95, m.plan_ms_max + 1e-12);
  // Exactly one way to end.
  EXPECT_EQ((m.success ? 1 : 0) + (m.collision ? 1 : 0) + (m.timeout ? 1 : 0), 1);
  EXPECT_EQ(r.straight_line_m, Distance(world.start, world.goal()));
  // The driven polyline is at least as long as the chord from the first to the last pose.
  ASSERT_FALSE(r.driven.empty());
  EXPECT_GE(m.distance_m + 1e-9, Distance(r.driven.front(), r.driven.back()));
  // The final errors are those of the pose the run ends at, however it ends.
  EXPECT_NEAR(m.final_position_error_m, Distance(r.driven.back(), world.goal()), 1e-9);
  if (m.success) {
    EXPECT_EQ(m.end_reason, "goal");
    EXPECT_FALSE(m.collision);
    EXPECT_LE(m.final_position_error_m, config.sim.goal_position_tolerance_m);
    EXPECT_LE(m.final_heading_error_rad, config.sim.goal_heading_tolerance_rad);
    EXPECT_GE(m.distance_m, r.straight_line_m - config.sim.goal_position_tolerance_m - 1e-9);
    EXPECT_LE(Distance(r.driven.back(), world.goal()), config.sim.goal_position_tolerance_m);
    if (std::isfinite(r.reference_length_m)) {
      // The rest of the way to the exact goal counts as driven.
      EXPECT_NEAR(r.path_ratio, r.reference_length_m / (m.distance_m + m.final_position_error_m), 1e-12);
    }
  } else {
    EXPECT_FALSE(std::isfinite(r.path_ratio));
  }
  if (m.collision) {
    EXPECT_EQ(m.end_reason, "collision");
  }
  if (m.timeout) {
    EXPECT_TRUE(m.end_reason == "timeout" || m.end_reason == "stuck") << m.end_reason;
  }
}

// Same seed, same run: trajectory and metrics identical apart from planning times.
void ExpectSameRun(const EvalRunResult& a, const EvalRunResult& b) {
  ASSERT_EQ(a.driven.size(), b.driven.size());
  for (std::size_t i = 0; i < a.driven.size(); ++i) {
    ASSERT_EQ(a.driven[i].x(), b.driven[i].x()) << i;
    ASSERT_EQ(a.driven[i].y(), b.driven[i].y()) << i;
    ASSERT_EQ(a.driven[i].theta(), b.driven[i].theta()) << i;
  }
  EXPECT_EQ(a.metrics.end_reason, b.metrics.end_reason);
  EXPECT_EQ(a.metrics.distance_m, b.metrics.distance_m);
  EXPECT_EQ(a.metrics.time_s, b.metrics.time_s);
  EXPECT_EQ(a.metrics.control_effort, b.metrics.control_effort);
  EXPECT_EQ(a.metrics.recoveries, b.metrics.recoveries);
  EXPECT_EQ(a.metrics.cycles, b.metrics.cycles);
  EXPECT_EQ(a.metrics.direction_changes, b.metrics.direction_changes);
}

// ---------------------------------------------------------------- arguments and layout

TEST(EvalArguments, DefaultsAndFlags) {
  const EvalConfig c = ParseOrDie({"--experiment", "narrow-gap", "--planner", "teb", "--runs", "3", "--seed", "7",
                                   "--jobs", "2", "--svg", "all", "--worlds", "2", "--scenarios", "1,3",
                                   "--time-limit", "30", "--no-gnss", "--no-progress"});
  EXPECT_EQ(c.experiment, Experiment::kNarrowGap);
  EXPECT_EQ(c.planners, std::vector<std::string>{"teb"});
  EXPECT_EQ(c.runs, 3);
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.jobs, 2);
  EXPECT_EQ(c.svg, SvgMode::kAll);
  EXPECT_EQ(c.narrow_worlds, 2);
  EXPECT_EQ(c.scenarios, (std::vector<double>{1, 3}));
  EXPECT_EQ(c.sim.time_limit_s, 30.0);
  EXPECT_FALSE(c.sim.use_gnss);
  EXPECT_FALSE(c.progress);

  const ExperimentPlan plan = PrepareOrDie(c);
  ASSERT_EQ(plan.scenarios.size(), 1u);
  ASSERT_EQ(plan.cases.size(), 4u);  // 2 worlds x 2 pairs
  EXPECT_EQ(plan.jobs.size(), 12u);  // x 3 runs x 1 planner
  EXPECT_EQ(plan.cases[0].world_seed, 7u);
  EXPECT_EQ(plan.cases[2].world_seed, 8u);
  EXPECT_FALSE(plan.options[0].recovery_enabled);
  for (const EvalCase& k : plan.cases) EXPECT_FALSE(k.world.gap_widths_m.empty());
}

TEST(EvalArguments, ExperimentLayouts) {
  ExperimentPlan ga = PrepareOrDie(ParseOrDie({"--experiment", "goal-alignment"}));
  EXPECT_EQ(ga.scenarios.size(), 5u);
  EXPECT_EQ(ga.jobs.size(), 5u * 10u * 2u);
  EXPECT_TRUE(ga.options[0].recovery_enabled);
  EXPECT_FALSE(ga.options[1].recovery_enabled);
  EXPECT_TRUE(ga.options[0].goal_aligner.approach_in_reverse);  // the documented parking adjustment
  // Runs of a scenario share the world and differ in the noise seed.
  EXPECT_NE(ga.jobs[0].sim_seed, ga.jobs[2].sim_seed);
  EXPECT_EQ(ga.jobs[0].sim_seed, ga.jobs[1].sim_seed);  // RTEB and TEB paired

  // A subset keeps the paper's scenario names; other displacements are named by their value,
  // and densities by as many decimals as tell them apart.
  ExperimentPlan subset = PrepareOrDie(ParseOrDie({"--experiment", "goal-alignment", "--scenarios", "4.0,2.25"}));
  ASSERT_EQ(subset.scenarios.size(), 2u);
  EXPECT_EQ(subset.scenarios[0].name, "S5");
  EXPECT_EQ(subset.scenarios[1].name, "L2.25");
  ExperimentPlan close = PrepareOrDie(ParseOrDie({"--experiment", "density", "--scenarios", "0.2,0.204", "--runs", "1"}));
  ASSERT_EQ(close.scenarios.size(), 2u);
  EXPECT_EQ(close.scenarios[0].name, "20 %");
  EXPECT_EQ(close.scenarios[1].name, "20.4 %");

  ExperimentPlan d = PrepareOrDie(ParseOrDie({"--experiment", "density", "--scenarios", "20", "--runs", "2"}));
  ASSERT_EQ(d.scenarios.size(), 1u);
  EXPECT_EQ(d.scenarios[0].name, "20 %");
  ASSERT_EQ(d.cases.size(), 2u);  // each run its own world
  EXPECT_NE(d.cases[0].world.name, d.cases[1].world.name);
  EXPECT_NEAR(d.cases[1].world.density, 0.2, 0.02);
  EXPECT_EQ(d.jobs.size(), 4u);
  EXPECT_EQ(d.jobs[2].run, 2);
  EXPECT_EQ(d.jobs[2].sim_seed, d.cases[1].world_seed);
}

TEST(MrpbConfig, ATestMissingALineIsAnErrorNotAShift) {
  const fs::path dir = TempDir("mrpb_config");
  const std::string block1 =
      "# Test 1\n<arg name=\"initial_pose_x\" default=\"1\"/>\n<arg name=\"initial_pose_y\" default=\"2\"/>\n"
      "<arg name=\"initial_pose_a\" default=\"0\"/>\n<arg name=\"goal_pose_x\" default=\"3\"/>\n"
      "<arg name=\"goal_pose_y\" default=\"4\"/>\n";
  const std::string goal_a = "<arg name=\"goal_pose_a\" default=\"1.5\"/>\n";
  const std::string block2 =
      "# Test 2\n<arg name=\"initial_pose_x\" default=\"5\"/>\n<arg name=\"initial_pose_y\" default=\"6\"/>\n"
      "<arg name=\"initial_pose_a\" default=\"0\"/>\n<arg name=\"goal_pose_x\" default=\"7\"/>\n"
      "<arg name=\"goal_pose_y\" default=\"8\"/>\n" + goal_a;
  auto read = [&dir](const std::string& text) {
    std::ofstream(dir / "config.txt", std::ios::trunc) << text;
    return ReadMrpbConfig((dir / "config.txt").string());
  };
  const auto good = read(block1 + goal_a + block2);
  ASSERT_TRUE(good.ok()) << good.error();
  ASSERT_EQ(good.value().size(), 2u);
  EXPECT_DOUBLE_EQ(good.value()[1].first.x(), 5.0);
  const auto shifted = read(block1 + block2);  // test 1 lacks goal_pose_a
  ASSERT_FALSE(shifted.ok());
  EXPECT_NE(shifted.error().find("test 1: initial_pose_x given twice; missing goal_pose_a"), std::string::npos)
      << shifted.error();
  const auto cut = read(block1);
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(cut.error().find("incomplete, missing goal_pose_a"), std::string::npos) << cut.error();
  const auto garbled = read(block1 + "<arg name=\"goal_pose_a\" default=\"1,5\"/>\n");
  ASSERT_FALSE(garbled.ok());
  EXPECT_NE(garbled.error().find("'1,5' is not a number"), std::string::npos) << garbled.error();
  // A map test number must be a whole number.
  const std::string maze = std::string(RTEB_DATA_DIR) + "/maps/mrpb/maze/map.yaml";
  for (const char* bad : {":1.9", ":1e10", ":0"}) {
    const Result<World> w = MakeWorld("map:" + maze + bad, 1);
    ASSERT_FALSE(w.ok()) << bad;
    EXPECT_NE(w.error().find("whole number"), std::string::npos) << w.error();
  }
  EXPECT_TRUE(MakeWorld("map:" + maze + ":1", 1).ok());
}

TEST(EvalArguments, BadInputsAreErrorsThatNameTheProblem) {
  auto error = [](const std::vector<std::string>& args) {
    const Result<EvalConfig> c = ParseEvalArguments(args);
    return c ? std::string() : c.error();
  };
  EXPECT_NE(error({"--experiment", "tunnel"}).find("unknown experiment 'tunnel'"), std::string::npos);
  EXPECT_NE(error({"--experiment", "density", "--planner", "rteb,mppi"}).find("unknown planner 'mppi'"),
            std::string::npos);
  EXPECT_NE(error({"--experiment", "density", "--bogus"}).find("unknown argument '--bogus'"), std::string::npos);
  EXPECT_NE(error({"--experiment", "density", "--runs", "0"}).find("--runs"), std::string::npos);
  EXPECT_NE(error({"--experiment", "density", "--jobs"}).find("--jobs"), std::string::npos);
  EXPECT_NE(error({"--experiment", "density", "--svg", "some"}).find("--svg"), std::string::npos);
  EXPECT_NE(error({"--experiment", "density", "--maps", "x.yaml"}).find("--maps is only"), std::string::npos);
  EXPECT_NE(error({"--runs", "2"}).find("--experiment is required"), std::string::npos);

  auto prepare_error = [](const std::vector<std::string>& args) {
    const Result<ExperimentPlan> p = PrepareExperiment(ParseOrDie(args));
    return p ? std::string() : p.error();
  };
  // Scenario values are checked with the arguments: a bad one is a usage error (exit 2).
  EXPECT_NE(error({"--experiment", "density", "--scenarios", "0.9"}).find("outside"), std::string::npos);
  // A scenario given twice would pool its runs twice and overwrite its own pictures.
  EXPECT_NE(error({"--experiment", "density", "--scenarios", "30,0.3"}).find("twice"), std::string::npos);
  EXPECT_NE(error({"--experiment", "goal-alignment", "--scenarios", "2.5,2.501"}).find("twice"), std::string::npos);
  EXPECT_NE(error({"--experiment", "density", "--scenarios", "0.3,0.30004"}).find("twice"), std::string::npos);
  EXPECT_NE(error({"--experiment", "narrow-gap", "--scenarios", "0,0"}).find("twice"), std::string::npos);
  // Empty values (an unset shell variable) are missing values, not defaults.
  EXPECT_NE(error({"--experiment", "density", "--scenarios", ""}).find("--scenarios needs"), std::string::npos);
  EXPECT_NE(error({"--experiment", "density", "--out", ""}).find("--out needs"), std::string::npos);
  EXPECT_NE(error({"--experiment", "density", "--planner", ""}).find("--planner needs"), std::string::npos);
  EXPECT_NE(error({"--experiment", "maps", "--maps", ""}).find("empty map file name"), std::string::npos);
  // Two entries for the same map and test.
  const std::string maze = std::string(RTEB_DATA_DIR) + "/maps/mrpb/maze/map.yaml:1";
  EXPECT_NE(prepare_error({"--experiment", "maps", "--maps", maze, maze}).find("given twice"), std::string::npos);
  EXPECT_NE(prepare_error({"--experiment", "maps", "--maps", "/nonexistent/map.yaml"}).find("cannot be read"),
            std::string::npos);
  // An explicit test whose goal is blocked for the footprint (rteb_map_info reports it BLOCKED).
  const std::string blocked = std::string(RTEB_DATA_DIR) + "/maps/mrpb/narrow_graph/map.yaml:1";
  EXPECT_NE(prepare_error({"--experiment", "maps", "--maps", blocked}).find("goal is inside an obstacle"),
            std::string::npos);
  const fs::path dir = TempDir("bad_options");
  std::ofstream(dir / "bad.yaml") << "teb:\n  weight_obstacle: [1, 2\n";
  EXPECT_NE(prepare_error({"--experiment", "density", "--options", (dir / "bad.yaml").string()}).find("--options"),
            std::string::npos);
  std::ofstream(dir / "unknown_key.yaml") << "teb:\n  no_such_weight: 1\n";
  EXPECT_NE(prepare_error({"--experiment", "density", "--options", (dir / "unknown_key.yaml").string()})
                .find("no_such_weight"),
            std::string::npos);
}

TEST(EvalArguments, MapsSweepReportsBlockedPairsAsNotRun) {
  // Every test of narrow_graph has a goal blocked for the Hunter footprint: kept, not run.
  const std::string map = std::string(RTEB_DATA_DIR) + "/maps/mrpb/narrow_graph/map.yaml";
  const ExperimentPlan plan = PrepareOrDie(ParseOrDie({"--experiment", "maps", "--maps", map}));
  ASSERT_EQ(plan.cases.size(), 3u);
  EXPECT_TRUE(plan.jobs.empty());
  for (std::size_t c = 0; c < plan.cases.size(); ++c) {
    EXPECT_NE(plan.cases[c].invalid_reason.find("goal is inside an obstacle"), std::string::npos);
    const EvalRunResult r = InvalidCaseResult(plan, static_cast<int>(c), 0);
    EXPECT_FALSE(r.metrics.success);
    EXPECT_EQ(r.metrics.end_reason, "invalid");
    EXPECT_EQ(r.last_message, plan.cases[c].invalid_reason);
  }
  const std::vector<EvalAggregate> agg = Aggregate(plan, {InvalidCaseResult(plan, 0, 0)});
  EXPECT_EQ(agg[0].invalid, 1);
  EXPECT_EQ(agg[0].successes, 0);
  // A case that never ran is no run: the rates are over the runs that ran (none here).
  EXPECT_EQ(agg[0].runs, 0);
  EXPECT_EQ(agg[0].success_rate, 0.0);
}

// ---------------------------------------------------------------- aggregates and writers

TEST(EvalAggregate, MeanAndSampleStandardDeviation) {
  const MeanSd a = ComputeMeanSd({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(a.n, 8);
  EXPECT_DOUBLE_EQ(a.mean, 5.0);
  EXPECT_NEAR(a.sd, std::sqrt(32.0 / 7.0), 1e-12);
  const MeanSd one = ComputeMeanSd({3.5});
  EXPECT_EQ(one.mean, 3.5);
  EXPECT_EQ(one.sd, 0.0);
  const MeanSd none = ComputeMeanSd({});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_EQ(FormatMeanSd(a, 2), "5.00 ± 2.14");
  EXPECT_EQ(FormatMeanSd(one, 1), "3.5");
  EXPECT_EQ(FormatMeanSd(none, 1), "—");
}

// Synthetic results: two successes, one collision, one stuck for "rteb"; nothing for "teb".
struct Synthetic {
  ExperimentPlan plan;
  std::vector<EvalRunResult> results;
};
Synthetic MakeSynthetic() {
  Synthetic s;
  s.plan.experiment = Experiment::kDensity;
  s.plan.scenarios = {{"30 %", "density 30 %"}};
  s.plan.planners = {"rteb", "teb"};
  EvalCase c;
  c.world.name = "w";
  c.world.start = Pose2(0, 0, 0);
  c.world.route = {Pose2(10, 0, 0)};
  s.plan.cases.push_back(c);
  auto add = [&](bool success, bool collision, const std::string& reason, double dist, double time, double effort,
                 double ratio, int recoveries, std::vector<double> plan_ms) {
    EvalRunResult r;
    r.scenario_name = "30 %";
    r.world = "w, with a comma";
    r.planner = "rteb";
    r.run = static_cast<int>(s.results.size()) + 1;
    r.metrics.success = success;
    r.metrics.collision = collision;
    r.metrics.timeout = !success && !collision;
    r.metrics.end_reason = reason;
    r.metrics.distance_m = dist;
    r.metrics.time_s = time;
    r.metrics.control_effort = effort;
    r.metrics.recoveries = recoveries;
    r.path_ratio = ratio;
    r.plan_ms = std::move(plan_ms);
    r.last_message = "said \"hello\", then stopped";
    s.results.push_back(r);
  };
  add(true, false, "goal", 10.0, 20.0, 5.0, 0.9, 2, {1, 2, 3});
  add(true, false, "goal", 14.0, 30.0, 7.0, std::nan(""), 4, {4, 5});
  add(false, true, "collision", 3.0, 5.0, 1.0, std::nan(""), 0, {6});
  add(false, false, "stuck", 1.0, 60.0, 0.5, std::nan(""), 6, {100});
  return s;
}

TEST(EvalAggregate, CountsRatesAndMeansOverSuccessfulRuns) {
  const Synthetic s = MakeSynthetic();
  const std::vector<EvalAggregate> agg = Aggregate(s.plan, s.results);
  ASSERT_EQ(agg.size(), 2u);
  const EvalAggregate& a = agg[0];
  EXPECT_EQ(a.planner, "rteb");
  EXPECT_EQ(a.runs, 4);
  EXPECT_EQ(a.successes, 2);
  EXPECT_EQ(a.collisions, 1);
  EXPECT_EQ(a.timeouts, 1);
  EXPECT_EQ(a.stuck, 1);
  EXPECT_DOUBLE_EQ(a.success_rate, 0.5);
  EXPECT_DOUBLE_EQ(a.collision_rate, 0.25);
  EXPECT_EQ(a.distance_m.n, 2);
  EXPECT_DOUBLE_EQ(a.distance_m.mean, 12.0);
  EXPECT_NEAR(a.distance_m.sd, std::sqrt(8.0), 1e-12);
  EXPECT_DOUBLE_EQ(a.time_s.mean, 25.0);
  EXPECT_DOUBLE_EQ(a.control_effort.mean, 6.0);
  EXPECT_EQ(a.path_ratio.n, 1);
  EXPECT_EQ(a.ratio_missing, 1);
  EXPECT_DOUBLE_EQ(a.path_ratio.mean, 0.9);
  EXPECT_DOUBLE_EQ(a.recoveries.mean, 3.0);  // over all runs
  EXPECT_EQ(a.total_recoveries, 12);
  EXPECT_EQ(a.cycles, 7);
  EXPECT_DOUBLE_EQ(a.plan_ms_median, 4.0);  // pooled {1,2,3,4,5,6,100}
  EXPECT_DOUBLE_EQ(a.plan_ms_max, 100.0);
  EXPECT_DOUBLE_EQ(a.planning_hz_median, 250.0);
  EXPECT_EQ(agg[1].runs, 0);
  EXPECT_EQ(agg[1].distance_m.n, 0);
}

TEST(EvalWriters, CsvHasAHeaderAndOneQuotedRowPerRun) {
  const Synthetic s = MakeSynthetic();
  const std::string csv = ResultsCsv(s.plan, s.results);
  std::istringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("experiment,scenario,world,", 0), 0u);
  const auto columns = std::count(header.begin(), header.end(), ',');
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_NE(line.find("\"w, with a comma\""), std::string::npos) << line;
    EXPECT_NE(line.find("\"said \"\"hello\"\", then stopped\""), std::string::npos) << line;
    // Commas outside quotes = the header's.
    bool quoted = false;
    int commas = 0;
    for (char ch : line) {
      if (ch == '"') quoted = !quoted;
      if (ch == ',' && !quoted) ++commas;
    }
    EXPECT_EQ(commas, columns);
  }
  EXPECT_EQ(rows, 4);
}

TEST(EvalWriters, MarkdownTableLikeThePapers) {
  const Synthetic s = MakeSynthetic();
  EvalConfig config;
  const std::vector<EvalAggregate> agg = Aggregate(s.plan, s.results);
  const std::string md = ResultsMarkdown(config, s.plan, agg, s.results);
  EXPECT_NE(md.find("| metric | RTEB | TEB |"), std::string::npos) << md;
  EXPECT_NE(md.find("| success | 2/4 (50 %) | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| traverse distance [m] † | 12.00 ± 2.83 | — |"), std::string::npos) << md;
  EXPECT_NE(md.find("over the successful runs only"), std::string::npos);
  EXPECT_NE(md.find("| planning frequency, sustained in 95 % of cycles [Hz] |"), std::string::npos) << md;
  EXPECT_NE(md.find("(n/a for 1)"), std::string::npos);
  EXPECT_NE(md.find("## Failed runs"), std::string::npos);
  EXPECT_NE(md.find("| stuck |"), std::string::npos);
  // Every table line has the same number of cells.
  std::istringstream in(md);
  std::string line;
  long cells = -1;
  while (std::getline(in, line)) {
    if (line.rfind("| metric", 0) == 0) cells = std::count(line.begin(), line.end(), '|');
    if (line.empty()) cells = -1;
    if (cells > 0 && line.rfind("|", 0) == 0) {
      EXPECT_EQ(std::count(line.begin(), line.end(), '|'), cells) << line;
    }
  }

  // Many scenarios: transposed, one row per (scenario, planner).
  Synthetic many = MakeSynthetic();
  for (int i = 0; i < 6; ++i) many.plan.scenarios.push_back({"m" + std::to_string(i), "map"});
  const std::string wide = ResultsMarkdown(config, many.plan, Aggregate(many.plan, many.results), many.results);
  EXPECT_NE(wide.find("| scenario | planner |"), std::string::npos);
  EXPECT_NE(wide.find("| m5 | TEB |"), std::string::npos);
}

// ---------------------------------------------------------------- closed-loop runs per experiment

TEST(EvalClosedLoop, GoalAlignmentRunReachesTheGoalAndRepeatsForTheSameSeed) {
  EvalConfig config = ParseOrDie({"--experiment", "goal-alignment", "--scenarios", "2.0", "--runs", "1", "--planner",
                                  "rteb", "--time-limit", "40", "--no-progress"});
  ExperimentPlan plan = PrepareOrDie(config);
  MakeDeterministic(&plan);
  ComputeReferences(config, &plan);
  ASSERT_TRUE(plan.cases[0].reference.ok) << plan.cases[0].reference.message;
  // The reference is a feasible path: no shorter than the straight line (less the tolerance).
  EXPECT_GE(plan.cases[0].reference.length_m,
            Distance(plan.cases[0].world.start, plan.cases[0].world.goal()) - 0.2);
  ASSERT_EQ(plan.jobs.size(), 1u);
  const EvalRunResult a = RunEvalJob(plan, 0, config.sim);
  ExpectConsistent(a, config, plan);
  EXPECT_TRUE(a.metrics.success) << a.metrics.end_reason << ": " << a.last_message;
  EXPECT_TRUE(std::isfinite(a.path_ratio));
  EXPECT_GT(a.path_ratio, 0.0);
  EXPECT_LE(a.path_ratio, 1.1);
  const EvalRunResult b = RunEvalJob(plan, 0, config.sim);
  ExpectSameRun(a, b);
}

TEST(EvalClosedLoop, DensityRunIsConsistentAndRepeats) {
  EvalConfig config = ParseOrDie({"--experiment", "density", "--scenarios", "0.2", "--runs", "1", "--planner",
                                  "rteb,teb", "--time-limit", "4", "--no-reference", "--no-progress"});
  ExperimentPlan plan = PrepareOrDie(config);
  MakeDeterministic(&plan);
  ComputeReferences(config, &plan);
  EXPECT_FALSE(plan.cases[0].reference.ok);
  ASSERT_EQ(plan.jobs.size(), 2u);
  std::vector<EvalRunResult> results;
  for (int j = 0; j < 2; ++j) {
    results.push_back(RunEvalJob(plan, j, config.sim));
    ExpectConsistent(results.back(), config, plan);
  }
  ExpectSameRun(results[0], RunEvalJob(plan, 0, config.sim));
  const std::vector<EvalAggregate> agg = Aggregate(plan, results);
  ASSERT_EQ(agg.size(), 2u);
  EXPECT_EQ(agg[0].runs + agg[1].runs, 2);
}

TEST(EvalClosedLoop, NarrowGapRunIsConsistentAndRepeats) {
  EvalConfig config = ParseOrDie({"--experiment", "narrow-gap", "--worlds", "1", "--scenarios", "0", "--runs", "1",
                                  "--planner", "rteb", "--time-limit", "4", "--no-progress"});
  ExperimentPlan plan = PrepareOrDie(config);
  MakeDeterministic(&plan);
  ComputeReferences(config, &plan);
  ASSERT_EQ(plan.jobs.size(), 1u);
  const EvalRunResult a = RunEvalJob(plan, 0, config.sim);
  ExpectConsistent(a, config, plan);
  ExpectSameRun(a, RunEvalJob(plan, 0, config.sim));
}

TEST(EvalClosedLoop, MapRunIsConsistent) {
  const std::string map = std::string(RTEB_DATA_DIR) + "/maps/mrpb/maze/map.yaml:2";
  EvalConfig config = ParseOrDie({"--experiment", "maps", "--maps", map, "--planner", "rteb", "--time-limit", "3",
                                  "--no-reference", "--no-progress"});
  ExperimentPlan plan = PrepareOrDie(config);
  ASSERT_EQ(plan.jobs.size(), 1u);
  EXPECT_EQ(plan.cases[0].world.name, "map_maze_test2");
  const EvalRunResult a = RunEvalJob(plan, 0, config.sim);
  ExpectConsistent(a, config, plan);
}

// ---------------------------------------------------------------- the program

TEST(EvalCli, WritesTablesRecordsAndPictures) {
  const fs::path out = TempDir("cli");
  const int rc = RunEvaluationCli({"--experiment", "goal-alignment", "--scenarios", "2.0", "--runs", "1", "--planner",
                                   "teb", "--time-limit", "40", "--svg", "first", "--out", out.string(),
                                   "--no-progress"});
  ASSERT_EQ(rc, 0);
  for (const char* f : {"results.md", "results.csv", "results.json", "runs.jsonl"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string md = ReadText(out / "results.md");
  EXPECT_NE(md.find("| metric | TEB |"), std::string::npos) << md;
  EXPECT_NE(md.find("parking_lateral2.0: "), std::string::npos) << md;
  const std::string csv = ReadText(out / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2);
  const std::string jsonl = ReadText(out / "runs.jsonl");
  EXPECT_EQ(std::count(jsonl.begin(), jsonl.end(), '\n'), 1);
  EXPECT_EQ(jsonl.rfind("{\"world\": \"parking_lateral2.0\"", 0), 0u);
  const std::string json = ReadText(out / "results.json");
  EXPECT_NE(json.find("\"aggregates\""), std::string::npos);
  EXPECT_NE(json.find("\"runs\""), std::string::npos);
  const fs::path svg = out / "svg" / "parking_lateral2.0_teb_run1.svg";
  ASSERT_TRUE(fs::exists(svg));
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(svg.string().c_str()), tinyxml2::XML_SUCCESS);
  EXPECT_STREQ(doc.RootElement()->Name(), "svg");
}

TEST(EvalCli, ErrorsExitNonZeroAndKeepEarlierResults) {
  const fs::path out = TempDir("cli_errors");
  std::ofstream(out / "runs.jsonl") << "{\"earlier\": true}\n";
  std::ofstream(out / "results.md") << "earlier table\n";
  std::ofstream(out / "bad.yaml") << "teb: {min_obstacle_dist_m: -1}\n";
  const std::string o = out.string();
  const std::string blocked = std::string(RTEB_DATA_DIR) + "/maps/mrpb/room02/map.yaml:1";
  EXPECT_EQ(RunEvaluationCli({"--experiment", "tunnel", "--out", o}), 2);
  EXPECT_EQ(RunEvaluationCli({"--experiment", "density", "--planner", "mppi", "--out", o}), 2);
  EXPECT_EQ(RunEvaluationCli({"--experiment", "density", "--frobnicate", "--out", o}), 2);
  EXPECT_EQ(RunEvaluationCli({"--experiment", "maps", "--maps", o + "/missing.yaml", "--out", o}), 1);
  EXPECT_EQ(RunEvaluationCli({"--experiment", "maps", "--maps", blocked, "--out", o}), 1);
  EXPECT_EQ(RunEvaluationCli({"--experiment", "density", "--options", o + "/bad.yaml", "--out", o}), 1);
  EXPECT_EQ(RunEvaluationCli({"--experiment", "density", "--options", o + "/missing.yaml", "--out", o}), 1);
  EXPECT_EQ(ReadText(out / "runs.jsonl"), "{\"earlier\": true}\n");
  EXPECT_EQ(ReadText(out / "results.md"), "earlier table\n");
  EXPECT_EQ(RunEvaluationCli({"--help"}), 0);
}

TEST(EvalParallel, EveryIndexRunsOnceAndStopIsHonoured) {
  std::vector<std::atomic<int>> hits(57);
  EXPECT_EQ(ParallelFor(57, 4, [&](int i) { hits[static_cast<std::size_t>(i)].fetch_add(1); }), 57);
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  std::atomic<bool> stop{true};
  EXPECT_EQ(ParallelFor(10, 2, [](int) {}, &stop), 0);
}

}  // namespace
}  // namespace rteb::sim
