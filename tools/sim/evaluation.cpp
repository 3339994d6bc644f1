#include "evaluation.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "rteb/hybrid_astar/collision_checker.hpp"
#include "rteb/hybrid_astar/hybrid_astar.hpp"
#include "rteb/voronoi/distance_map.hpp"
#include "scenario.hpp"
#include "text.hpp"

#ifndef RTEB_EVAL_DATA_DIR
#define RTEB_EVAL_DATA_DIR "data"
#endif

namespace rteb::sim {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------- small text helpers

// True when no two values round to the same multiple of `unit` (a scenario given twice would
// pool its runs twice and write its pictures over each other; the worlds are made from the
// values rounded so).
bool AllDifferent(std::vector<double> values, double unit) {
  for (double& v : values) v = std::round(v / unit);
  std::sort(values.begin(), values.end());
  return std::adjacent_find(values.begin(), values.end()) == values.end();
}

std::string Fixed(double v, int precision) {
  if (!std::isfinite(v)) return "—";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", precision, v);
  return buf;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    if (c == '\n' || c == '\r') {
      out += ' ';
      continue;
    }
    out += c;
  }
  return out + "\"";
}

// Markdown table cells must not contain '|' or newlines.
std::string MdCell(std::string s) {
  for (char& c : s)
    if (c == '|' || c == '\n') c = '/';
  return s;
}

std::string PlannerLabel(const std::string& planner) {
  std::string s = planner;
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

bool ParseNumber(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*out);
}

bool ParseInt(const std::string& s, long long lo, long long hi, long long* out) {
  double d = 0.0;
  if (!ParseNumber(s, &d) || d != std::floor(d) || d < static_cast<double>(lo) || d > static_cast<double>(hi))
    return false;
  *out = static_cast<long long>(d);
  return true;
}

std::string Rate(int count, int total) {
  if (total <= 0) return std::to_string(count);
  return std::to_string(count) + "/" + std::to_string(total) + " (" + Fixed(100.0 * count / total, 0) + " %)";
}

// ---------------------------------------------------------------- progress bar

// One line on stderr, redrawn with '\r' at most 5 times a second on a terminal; without a
// terminal (CI logs) a plain line at most every 15 s. Always ends with a newline.
class Progress {
 public:
  Progress(std::string what, int total, bool enabled)
      : what_(std::move(what)), total_(total), enabled_(enabled && total > 0), tty_(isatty(fileno(stderr)) != 0),
        start_(std::chrono::steady_clock::now()) {}

  void Update(int done, int failed) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const double since_last = std::chrono::duration<double>(now - last_).count();
    if (done < total_ && drawn_ && since_last < (tty_ ? 0.2 : 15.0)) return;
    last_ = now;
    drawn_ = true;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::string line;
    if (tty_) {
      constexpr int kWidth = 20;
      const int filled = total_ > 0 ? done * kWidth / total_ : kWidth;
      line = "\r[" + std::string(static_cast<std::size_t>(filled), '#') +
             std::string(static_cast<std::size_t>(kWidth - filled), '.') + "] ";
    }
    line += std::to_string(done) + "/" + std::to_string(total_) + " " + what_;
    if (failed >= 0) line += ", " + std::to_string(failed) + " failed";
    if (done > 0 && done < total_) {
      line += ", eta " + Fixed(elapsed / done * (total_ - done), 0) + " s";
    } else if (done == total_) {
      line += ", " + Fixed(elapsed, 1) + " s";
    }
    if (tty_) {
      line += "   ";  // erase the tail of a longer previous line
      if (done == total_) line += "\n";
    } else {
      line += "\n";
    }
    std::fputs(line.c_str(), stderr);
    std::fflush(stderr);
    finished_ = done == total_;
  }

  void Finish(int done, int failed) {
    if (!enabled_ || finished_) return;
    Update(done, failed);
    if (!finished_ && tty_) std::fputs("\n", stderr);
    finished_ = true;
  }

 private:
  std::string what_;
  int total_;
  bool enabled_;
  bool tty_;
  bool drawn_ = false;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
};

std::string DefaultMapsDir() {
  const fs::path local = "data/maps/mrpb";
  std::error_code ec;
  if (fs::is_directory(local, ec)) return local.string();
  return std::string(RTEB_EVAL_DATA_DIR) + "/maps/mrpb";
}

bool Failed(const EvalRunResult& r) { return !r.metrics.success; }

}  // namespace

// ---------------------------------------------------------------- names

const char* ToString(Experiment experiment) {
  switch (experiment) {
    case Experiment::kGoalAlignment: return "goal-alignment";
    case Experiment::kNarrowGap: return "narrow-gap";
    case Experiment::kDensity: return "density";
    case Experiment::kMaps: return "maps";
  }
  return "invalid";
}

Result<Experiment> ParseExperiment(const std::string& name) {
  for (Experiment e : {Experiment::kGoalAlignment, Experiment::kNarrowGap, Experiment::kDensity, Experiment::kMaps})
    if (name == ToString(e)) return Result<Experiment>::Ok(e);
  return Result<Experiment>::Error("unknown experiment '" + name +
                                   "' (goal-alignment, narrow-gap, density or maps)");
}

const char* ToString(SvgMode mode) {
  switch (mode) {
    case SvgMode::kNone: return "none";
    case SvgMode::kFirst: return "first";
    case SvgMode::kAll: return "all";
  }
  return "invalid";
}

// ---------------------------------------------------------------- reference path

ReferencePath ComputeReference(const World& world, const PlannerOptions& options, const ReferenceOptions& reference) {
  ReferencePath out;
  if (!reference.enabled) return out;
  const auto t0 = std::chrono::steady_clock::now();
  auto finish = [&](std::string message) {
    out.message = std::move(message);
    out.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  };
  if (world.route.empty()) return finish("the world has no goal");
  DistanceMapOptions map_options;
  map_options.unknown_cells = UnknownCellPolicy::kFree;  // as the simulated robot's collisions
  map_options.outside = OutsideMapPolicy::kWall;
  DistanceMap map(map_options);
  const Status built = map.Build(world.truth);
  if (!built) return finish("distance map: " + built.message());
  HybridAStar::Options h = options.hybrid_astar;
  h.heuristic = HybridAStarHeuristic::kAdmissible;
  h.max_planning_time_s = reference.max_planning_time_s;
  h.max_expansions = reference.max_expansions;
  h.goal_position_tolerance_m = options.goal_position_tolerance_m;
  h.goal_heading_tolerance_rad = options.goal_heading_tolerance_rad;
  h.record_search_tree = false;
  std::string why;
  if (!h.IsValid(&why)) return finish("hybrid A* options: " + why);
  try {
    const CircleFootprintChecker checker(map, options.footprint, options.collision_checker);
    HybridAStar search(options.vehicle, h);
    const HybridAStarResult r = search.Plan(world.start, world.goal(), checker);
    if (!r.IsSolutionUsable()) return finish(std::string(ToString(r.status)) + ": " + r.message);
    out.ok = true;
    out.length_m = r.statistics.path_length_m;
    return finish("found");
  } catch (const std::exception& e) {
    return finish(std::string("hybrid A*: ") + e.what());
  }
}

// ---------------------------------------------------------------- command line

std::string EvalUsage() {
  return "usage: rteb_eval --experiment goal-alignment|narrow-gap|density|maps\n"
         "                 [--planner rteb,teb] [--runs N] [--seed S] [--jobs J] [--out DIR]\n"
         "                 [--options FILE.yaml] [--svg none|first|all] [--maps FILE[:TEST]...]\n"
         "                 [--scenarios V,V,...] [--worlds N] [--time-limit S] [--rate HZ]\n"
         "                 [--sensor-range M] [--no-gnss] [--reference-time S]\n"
         "                 [--reference-expansions N] [--no-reference] [--no-progress]\n"
         "see docs/evaluation.md\n";
}

// The experiment's scenario values: the lateral displacements (m) of goal alignment, the
// densities (fractions; values over 1 are percent) or the narrow-gap pairs, the defaults when
// --scenarios is not given; an error for a value out of range or given twice. Empty for maps.
Result<std::vector<double>> ScenarioValues(const EvalConfig& config) {
  using R = Result<std::vector<double>>;
  std::vector<double> values = config.scenarios;
  switch (config.experiment) {
    case Experiment::kGoalAlignment:
      if (values.empty()) values = {2.0, 2.5, 3.0, 3.5, 4.0};
      for (double lateral : values)
        if (!(lateral >= 0.5 && lateral <= 10.0))
          return R::Error("--scenarios: lateral displacement " + Fixed(lateral, 2) + " m is outside [0.5, 10] m");
      if (!AllDifferent(values, 0.01)) return R::Error("--scenarios: a lateral displacement is given twice");
      break;
    case Experiment::kDensity:
      if (values.empty()) values = {0.2, 0.3, 0.4, 0.5};
      for (double& d : values) {
        const double given = d;
        if (d > 1.0) d /= 100.0;  // given in percent
        if (!(d >= 0.0 && d <= 0.6)) return R::Error("--scenarios: density " + Fixed(given, 2) + " is outside [0, 0.6] (or 0..60 %)");
      }
      if (!AllDifferent(values, 1e-4)) return R::Error("--scenarios: a density is given twice");
      break;
    case Experiment::kNarrowGap:
      if (values.empty()) values = {0, 1, 2, 3};
      for (double v : values)
        if (v != std::floor(v) || v < 0 || v > 3) return R::Error("--scenarios: narrow-gap pairs are 0, 1, 2 or 3");
      if (!AllDifferent(values, 1.0)) return R::Error("--scenarios: a narrow-gap pair is given twice");
      break;
    case Experiment::kMaps:
      values.clear();
      break;
  }
  return R::Ok(values);
}

Result<EvalConfig> ParseEvalArguments(const std::vector<std::string>& args) {
  using R = Result<EvalConfig>;
  EvalConfig c;
  bool have_experiment = false, have_maps = false, have_scenarios = false, have_worlds = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    // The flag's value: absent when the next argument is another flag or empty ("" from a
    // shell variable that was never set is a mistake, not a value).
    auto value = [&](std::string* out) {
      if (i + 1 >= args.size() || args[i + 1].empty() || args[i + 1].rfind("--", 0) == 0) return false;
      *out = args[++i];
      return true;
    };
    std::string v;
    long long n = 0;
    double d = 0.0;
    if (a == "--experiment") {
      if (!value(&v)) return R::Error("--experiment needs a value (goal-alignment, narrow-gap, density or maps)");
      const Result<Experiment> e = ParseExperiment(v);
      if (!e) return R::Error("--experiment: " + e.error());
      c.experiment = e.value();
      have_experiment = true;
    } else if (a == "--planner") {
      if (!value(&v)) return R::Error("--planner needs a list, e.g. rteb,teb");
      c.planners.clear();
      for (const std::string& p : SplitList(v, ',')) {
        if (p != "rteb" && p != "teb") return R::Error("--planner: unknown planner '" + p + "' (rteb or teb)");
        if (std::find(c.planners.begin(), c.planners.end(), p) != c.planners.end())
          return R::Error("--planner: '" + p + "' given twice");
        c.planners.push_back(p);
      }
    } else if (a == "--runs") {
      if (!value(&v) || !ParseInt(v, 1, 100000, &n)) return R::Error("--runs needs an integer >= 1");
      c.runs = static_cast<int>(n);
    } else if (a == "--seed") {
      if (!value(&v) || !ParseInt(v, 0, 4000000000LL, &n)) return R::Error("--seed needs an integer in [0, 4e9]");
      c.seed = static_cast<std::uint32_t>(n);
    } else if (a == "--jobs") {
      if (!value(&v) || !ParseInt(v, 1, 256, &n)) return R::Error("--jobs needs an integer in [1, 256]");
      c.jobs = static_cast<int>(n);
    } else if (a == "--out") {
      if (!value(&v)) return R::Error("--out needs a folder");
      c.out_dir = v;
    } else if (a == "--options") {
      if (!value(&v)) return R::Error("--options needs a YAML file");
      c.options_path = v;
    } else if (a == "--svg") {
      if (!value(&v)) return R::Error("--svg needs none, first or all");
      if (v == "none") {
        c.svg = SvgMode::kNone;
      } else if (v == "first") {
        c.svg = SvgMode::kFirst;
      } else if (v == "all") {
        c.svg = SvgMode::kAll;
      } else {
        return R::Error("--svg: '" + v + "' is not none, first or all");
      }
    } else if (a == "--maps") {
      while (i + 1 < args.size() && args[i + 1].rfind("--", 0) != 0) {
        if (args[i + 1].empty()) return R::Error("--maps: an empty map file name");
        c.maps.push_back(args[++i]);
      }
      if (c.maps.empty()) return R::Error("--maps needs at least one map file");
      have_maps = true;
    } else if (a == "--scenarios") {
      if (!value(&v)) return R::Error("--scenarios needs a comma-separated list of numbers");
      c.scenarios.clear();
      for (const std::string& s : SplitList(v, ',')) {
        if (!ParseNumber(s, &d)) return R::Error("--scenarios: '" + s + "' is not a number");
        c.scenarios.push_back(d);
      }
      have_scenarios = true;
    } else if (a == "--worlds") {
      if (!value(&v) || !ParseInt(v, 1, 1000, &n)) return R::Error("--worlds needs an integer in [1, 1000]");
      c.narrow_worlds = static_cast<int>(n);
      have_worlds = true;
    } else if (a == "--time-limit") {
      if (!value(&v) || !ParseNumber(v, &d) || d <= 0) return R::Error("--time-limit needs seconds > 0");
      c.sim.time_limit_s = d;
    } else if (a == "--rate") {
      if (!value(&v) || !ParseNumber(v, &d) || d < 1 || d > 100) return R::Error("--rate needs 1..100 Hz");
      c.sim.control_rate_hz = d;
    } else if (a == "--sensor-range") {
      if (!value(&v) || !ParseNumber(v, &d) || d <= 0) return R::Error("--sensor-range needs metres > 0");
      c.sim.sensor_range_m = d;
    } else if (a == "--no-gnss") {
      c.sim.use_gnss = false;
    } else if (a == "--reference-time") {
      if (!value(&v) || !ParseNumber(v, &d) || d <= 0) return R::Error("--reference-time needs seconds > 0");
      c.reference.max_planning_time_s = d;
    } else if (a == "--reference-expansions") {
      if (!value(&v) || !ParseInt(v, 1, 2000000000LL, &n)) return R::Error("--reference-expansions needs an integer >= 1");
      c.reference.max_expansions = static_cast<int>(n);
    } else if (a == "--no-reference") {
      c.reference.enabled = false;
    } else if (a == "--no-progress") {
      c.progress = false;
    } else if (a == "--help" || a == "-h") {
      c.help = true;
      return R::Ok(c);
    } else {
      return R::Error("unknown argument '" + a + "'");
    }
  }
  if (!have_experiment) return R::Error("--experiment is required");
  if (have_maps && c.experiment != Experiment::kMaps) return R::Error("--maps is only for --experiment maps");
  if (have_scenarios && c.experiment == Experiment::kMaps)
    return R::Error("--scenarios does not apply to --experiment maps (use --maps FILE:TEST)");
  if (have_worlds && c.experiment != Experiment::kNarrowGap) return R::Error("--worlds is only for --experiment narrow-gap");
  const Result<std::vector<double>> scenarios = ScenarioValues(c);
  if (!scenarios) return R::Error(scenarios.error());
  return R::Ok(c);
}

PlannerOptions ParkingAdjustment(PlannerOptions options) {
  options.goal_aligner.approach_in_reverse = true;
  options.teb.min_obstacle_dist_m = 0.25;
  options.teb.inflation_dist_m = 0.4;
  return options;
}

// ---------------------------------------------------------------- the experiment's layout

Result<ExperimentPlan> PrepareExperiment(const EvalConfig& config) {
  using R = Result<ExperimentPlan>;
  ExperimentPlan plan;
  plan.experiment = config.experiment;
  plan.planners = config.planners;
  if (plan.planners.empty()) return R::Error("no planner selected");

  PlannerOptions base;
  if (!config.options_path.empty()) {
    const Result<PlannerOptions> loaded = LoadPlannerOptions(config.options_path);
    if (!loaded) return R::Error("--options: " + loaded.error());
    base = loaded.value();
    plan.notes.push_back("planner options from " + config.options_path);
  } else if (config.experiment == Experiment::kGoalAlignment) {
    base = ParkingAdjustment(base);
    plan.notes.push_back(
        "parking adjustment of the default options (no --options given): goal_aligner.approach_in_reverse = true, "
        "teb.min_obstacle_dist_m = 0.25, teb.inflation_dist_m = 0.4 (the default 0.5 m clearance does not fit the slot)");
  }
  for (const std::string& p : plan.planners) {
    PlannerOptions o = base;
    if (p == "teb") o = TebBaselineOptions(o);
    std::string why;
    if (!o.IsValid(&why)) return R::Error("planner options: " + why);
    plan.options.push_back(o);
  }
  const Footprint& footprint = base.footprint;
  const std::uint32_t seed = config.seed;
  int runs = config.runs;
  if (runs <= 0) {
    switch (config.experiment) {
      case Experiment::kGoalAlignment: runs = 10; break;
      case Experiment::kNarrowGap: runs = 20; break;
      case Experiment::kDensity: runs = 5; break;
      case Experiment::kMaps: runs = 1; break;
    }
  }
  const int n_planners = static_cast<int>(plan.planners.size());
  const Result<std::vector<double>> scenario_values = ScenarioValues(config);
  if (!scenario_values) return R::Error(scenario_values.error());

  // Adds a case whose world comes from `spec`; strict: an unusable start/goal is an error.
  auto add_case = [&](int scenario, const std::string& spec, std::uint32_t world_seed, bool strict,
                      const std::string& rename) -> Status {
    Result<World> world = MakeWorld(spec, world_seed);
    if (!world) return Status::Error(world.error());
    EvalCase c;
    c.scenario = scenario;
    c.spec = spec;
    c.world_seed = world_seed;
    c.world = std::move(world.value());
    if (!rename.empty()) c.world.name = rename;
    const Status valid = ValidateWorld(c.world, footprint);
    if (!valid) {
      if (strict) return Status::Error("world '" + spec + "': " + valid.message());
      c.invalid_reason = valid.message();
      plan.notes.push_back("not run: " + c.world.name + " (" + valid.message() + ")");
    }
    plan.cases.push_back(std::move(c));
    return Status::Ok();
  };
  auto add_jobs = [&](int case_index, int first_run, int count, std::uint32_t seed0) {
    if (!plan.cases[static_cast<std::size_t>(case_index)].invalid_reason.empty()) return;
    for (int r = first_run; r < first_run + count; ++r)
      for (int p = 0; p < n_planners; ++p)
        plan.jobs.push_back(EvalJob{case_index, p, r, seed0 + static_cast<std::uint32_t>(r - 1)});
  };

  switch (config.experiment) {
    case Experiment::kGoalAlignment: {
      const std::vector<double>& laterals = scenario_values.value();
      for (std::size_t i = 0; i < laterals.size(); ++i) {
        const double lateral = laterals[i];
        // The paper's scenarios keep their names (S1 = 2.0 m ... S5 = 4.0 m) in any subset.
        const double paper_index = (lateral - 2.0) / 0.5 + 1.0;
        const bool paper = std::abs(paper_index - std::round(paper_index)) < 1e-9 && paper_index > 0.5 && paper_index < 5.5;
        const std::string label =
            paper ? "S" + std::to_string(static_cast<int>(std::round(paper_index))) : "L" + Fixed(lateral, 2);
        plan.scenarios.push_back({label, "lateral " + Fixed(lateral, paper ? 1 : 2) + " m"});
        const Status s = add_case(static_cast<int>(i), "parking:" + Fixed(lateral, 2), seed, true, "");
        if (!s) return R::Error(s.message());
        add_jobs(static_cast<int>(plan.cases.size()) - 1, 1, runs, seed);
      }
      break;
    }
    case Experiment::kDensity: {
      const std::vector<double>& densities = scenario_values.value();
      for (std::size_t i = 0; i < densities.size(); ++i) {
        const double density = densities[i];
        // As many decimals as tell the densities apart (20 %, 20.4 %).
        char percent[32];
        std::snprintf(percent, sizeof(percent), "%.4g %%", 100.0 * density);
        plan.scenarios.push_back({percent, std::string("density ") + percent});
        // Each run is a different world (seed + run - 1) with the same noise seed.
        for (int r = 1; r <= runs; ++r) {
          const std::uint32_t world_seed = seed + static_cast<std::uint32_t>(r - 1);
          const Status s = add_case(static_cast<int>(i), "density:" + Fixed(density, 4), world_seed, true, "");
          if (!s) return R::Error(s.message());
          add_jobs(static_cast<int>(plan.cases.size()) - 1, r, 1, seed);  // sim seed = world seed
        }
      }
      break;
    }
    case Experiment::kNarrowGap: {
      std::vector<int> pairs;
      for (double v : scenario_values.value()) pairs.push_back(static_cast<int>(v));
      plan.scenarios.push_back({"narrow gaps", std::to_string(config.narrow_worlds) + " worlds x " +
                                                   std::to_string(pairs.size()) + " start/goal pairs x " +
                                                   std::to_string(runs) + " runs"});
      for (int w = 0; w < config.narrow_worlds; ++w) {
        for (int pair : pairs) {
          const std::uint32_t world_seed = seed + static_cast<std::uint32_t>(w);
          const Status s = add_case(0, "narrow:" + std::to_string(pair), world_seed, true, "");
          if (!s) return R::Error(s.message());
          add_jobs(static_cast<int>(plan.cases.size()) - 1, 1, runs, seed);
        }
      }
      break;
    }
    case Experiment::kMaps: {
      std::vector<std::string> entries = config.maps;
      if (entries.empty()) {
        const std::string dir = DefaultMapsDir();
        std::error_code ec;
        for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
          if (fs::exists(e.path() / "map.yaml")) entries.push_back((e.path() / "map.yaml").string());
        if (ec || entries.empty()) return R::Error("no MRPB maps found in '" + dir + "' (give --maps FILE...)");
        std::sort(entries.begin(), entries.end());
      }
      for (const std::string& entry : entries) {
        // FILE:TEST (an explicit test, checked strictly) or FILE (every test of its config.txt).
        std::string file = entry;
        int test = 0;
        const auto colon = entry.find_last_of(':');
        long long n = 0;
        if (colon != std::string::npos && ParseInt(entry.substr(colon + 1), 1, 1000000, &n)) {
          file = entry.substr(0, colon);
          test = static_cast<int>(n);
        }
        std::error_code ec;
        if (!fs::is_regular_file(file, ec)) return R::Error("map '" + file + "' cannot be read (no such file)");
        const fs::path path(file);
        const std::string label = path.parent_path().filename().string().empty()
                                      ? path.stem().string()
                                      : (path.filename() == "map.yaml" ? path.parent_path().filename().string()
                                                                       : path.stem().string());
        int first = test, last = test;
        if (test == 0) {
          const auto pairs = ReadMrpbConfig((path.parent_path() / "config.txt").string());
          if (!pairs) return R::Error("map '" + file + "': no start/goal poses: " + pairs.error());
          if (pairs.value().empty()) return R::Error("map '" + file + "': config.txt has no complete start/goal pair");
          first = 1;
          last = static_cast<int>(pairs.value().size());
        }
        for (int t = first; t <= last; ++t) {
          // One scenario a label: the same test twice, or two maps whose names give the same
          // label, would pool their runs and write their pictures over each other.
          const std::string scenario = label + " #" + std::to_string(t);
          for (const auto& existing : plan.scenarios)
            if (existing.name == scenario)
              return R::Error("--maps: '" + scenario + "' is given twice (the same map and test, or two maps named '" +
                              label + "')");
          plan.scenarios.push_back({scenario, file + ", test " + std::to_string(t)});
          const Status s = add_case(static_cast<int>(plan.scenarios.size()) - 1, "map:" + file + ":" + std::to_string(t),
                                    seed, test != 0, "map_" + label + "_test" + std::to_string(t));
          if (!s) return R::Error(s.message());
          add_jobs(static_cast<int>(plan.cases.size()) - 1, 1, runs, seed);
        }
      }
      break;
    }
  }
  return R::Ok(std::move(plan));
}

int ParallelFor(int n, int threads, const std::function<void(int)>& fn, const std::atomic<bool>* stop) {
  std::atomic<int> next{0};
  std::atomic<int> ran{0};
  auto worker = [&]() {
    for (;;) {
      if (stop != nullptr && stop->load()) return;
      const int i = next.fetch_add(1);
      if (i >= n) return;
      fn(i);
      ran.fetch_add(1);
    }
  };
  const int count = std::max(1, std::min(threads, n));
  if (count == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < count; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  return ran.load();
}

void ComputeReferences(const EvalConfig& config, ExperimentPlan* plan, const std::atomic<bool>* stop) {
  if (plan->options.empty()) return;
  const PlannerOptions options = plan->options.front();  // vehicle and footprint are the same for all
  std::mutex mutex;
  int done = 0;
  Progress progress("reference paths (admissible hybrid A*)", static_cast<int>(plan->cases.size()), config.progress);
  ParallelFor(static_cast<int>(plan->cases.size()), config.jobs, [&](int i) {
    EvalCase& c = plan->cases[static_cast<std::size_t>(i)];
    if (c.invalid_reason.empty()) {
      c.reference = ComputeReference(c.world, options, config.reference);
    } else {
      c.reference.message = "not computed: " + c.invalid_reason;
    }
    std::lock_guard<std::mutex> lock(mutex);
    progress.Update(++done, -1);
  }, stop);
  progress.Finish(done, -1);
}

// ---------------------------------------------------------------- one run

namespace {

std::string WithExtraFields(const std::string& record, const EvalRunResult& r, Experiment experiment) {
  std::string out = record;
  if (!out.empty() && out.back() == '}') out.pop_back();
  std::ostringstream os;
  os << ", \"experiment\": " << JsonString(ToString(experiment)) << ", \"scenario\": " << JsonString(r.scenario_name)
     << ", \"world_seed\": " << r.world_seed << ", \"run\": " << r.run << ", \"sim_seed\": " << r.sim_seed
     << ", \"straight_line_m\": " << JsonNumber(r.straight_line_m)
     << ", \"reference_length_m\": " << JsonNumber(r.reference_length_m)
     << ", \"path_ratio\": " << JsonNumber(r.path_ratio) << ", \"svg\": " << JsonString(r.svg_path) << "}";
  return out + os.str();
}

EvalRunResult BaseResult(const ExperimentPlan& plan, int case_index, int planner_index) {
  const EvalCase& c = plan.cases[static_cast<std::size_t>(case_index)];
  EvalRunResult r;
  r.scenario = c.scenario;
  r.case_index = case_index;
  r.scenario_name = plan.scenarios[static_cast<std::size_t>(c.scenario)].name;
  r.world = c.world.name;
  r.world_seed = c.world_seed;
  r.planner = plan.planners[static_cast<std::size_t>(planner_index)];
  r.straight_line_m = c.world.route.empty() ? 0.0 : Distance(c.world.start, c.world.goal());
  r.reference_length_m = c.reference.ok ? c.reference.length_m : kNaN;
  return r;
}

}  // namespace

EvalRunResult RunEvalJob(const ExperimentPlan& plan, int job_index, const SimOptions& sim, const std::string& svg_path) {
  const EvalJob& job = plan.jobs[static_cast<std::size_t>(job_index)];
  const EvalCase& c = plan.cases[static_cast<std::size_t>(job.case_index)];
  EvalRunResult r = BaseResult(plan, job.case_index, job.planner_index);
  r.job = job_index;
  r.run = job.run;
  r.sim_seed = job.sim_seed;
  SimOptions s = sim;
  s.seed = job.sim_seed;
  s.record_cycles = true;  // for the pooled planning times; the cycle log is not written
  const PlannerOptions& options = plan.options[static_cast<std::size_t>(job.planner_index)];
  RunRecord record = RunClosedLoop(c.world, options, s);
  r.metrics = record.metrics;
  r.plan_ms.reserve(record.cycles.size());
  for (const CycleRecord& cycle : record.cycles) r.plan_ms.push_back(cycle.plan_ms);
  r.driven = record.driven;
  r.last_message = record.last_message;
  // The reference ends at the exact goal, a successful run within the tolerance of it: the
  // rest of the way (the final position error) is added to what was driven, so that stopping
  // short does not make the run look shorter than the reference.
  const double driven_to_goal = r.metrics.distance_m + r.metrics.final_position_error_m;
  if (r.metrics.success && c.reference.ok && driven_to_goal > 0.0) r.path_ratio = c.reference.length_m / driven_to_goal;
  if (!svg_path.empty()) {
    const std::string title = c.world.name + " / " + PlannerLabel(r.planner) + " / run " + std::to_string(r.run);
    if (WriteRunSvg(c.world, record, options.footprint, title, svg_path)) {
      r.svg_path = svg_path;
    } else {
      r.svg_error = "cannot write the picture '" + svg_path + "'";
    }
  }
  record.cycles.clear();
  r.json = WithExtraFields(RunToJson(c.world, r.planner, record), r, plan.experiment);
  return r;
}

// A result without a run (its metrics and message only): its JSON record from those fields.
void SetJsonWithoutRun(const ExperimentPlan& plan, int case_index, EvalRunResult* r) {
  RunRecord record;
  record.metrics = r->metrics;
  record.last_message = r->last_message;
  r->json = WithExtraFields(RunToJson(plan.cases[static_cast<std::size_t>(case_index)].world, r->planner, record), *r,
                            plan.experiment);
}

EvalRunResult InvalidCaseResult(const ExperimentPlan& plan, int case_index, int planner_index) {
  EvalRunResult r = BaseResult(plan, case_index, planner_index);
  r.metrics.end_reason = "invalid";
  r.last_message = plan.cases[static_cast<std::size_t>(case_index)].invalid_reason;
  SetJsonWithoutRun(plan, case_index, &r);
  return r;
}

// ---------------------------------------------------------------- aggregates

MeanSd ComputeMeanSd(const std::vector<double>& values) {
  MeanSd out;
  out.n = static_cast<int>(values.size());
  if (values.empty()) return out;
  double sum = 0.0;
  for (double v : values) sum += v;
  out.mean = sum / out.n;
  double sq = 0.0;
  for (double v : values) sq += (v - out.mean) * (v - out.mean);
  out.sd = out.n > 1 ? std::sqrt(sq / (out.n - 1)) : 0.0;
  return out;
}

std::string FormatMeanSd(const MeanSd& value, int precision) {
  if (value.n == 0 || !std::isfinite(value.mean)) return "—";
  if (value.n == 1) return Fixed(value.mean, precision);
  return Fixed(value.mean, precision) + " ± " + Fixed(value.sd, precision);
}

std::vector<EvalAggregate> Aggregate(const ExperimentPlan& plan, const std::vector<EvalRunResult>& results) {
  std::vector<EvalAggregate> out;
  for (std::size_t s = 0; s < plan.scenarios.size(); ++s) {
    for (const std::string& planner : plan.planners) {
      EvalAggregate a;
      a.scenario = static_cast<int>(s);
      a.scenario_name = plan.scenarios[s].name;
      a.planner = planner;
      std::vector<double> distance, time, effort, ratio, recoveries, plan_ms;
      for (const EvalRunResult& r : results) {
        if (r.scenario != static_cast<int>(s) || r.planner != planner) continue;
        const RunMetrics& m = r.metrics;
        if (m.end_reason == "invalid") {  // never ran: not a run, so not a failed one either
          ++a.invalid;
          continue;
        }
        ++a.runs;
        if (m.success) {
          ++a.successes;
          distance.push_back(m.distance_m);
          time.push_back(m.time_s);
          effort.push_back(m.control_effort);
          if (std::isfinite(r.path_ratio)) {
            ratio.push_back(r.path_ratio);
          } else {
            ++a.ratio_missing;
          }
        }
        if (m.collision) ++a.collisions;
        if (m.timeout) ++a.timeouts;
        if (m.end_reason == "stuck") ++a.stuck;
        recoveries.push_back(m.recoveries);
        a.total_recoveries += m.recoveries;
        plan_ms.insert(plan_ms.end(), r.plan_ms.begin(), r.plan_ms.end());
      }
      if (a.runs > 0) {
        a.success_rate = static_cast<double>(a.successes) / a.runs;
        a.collision_rate = static_cast<double>(a.collisions) / a.runs;
        a.timeout_rate = static_cast<double>(a.timeouts) / a.runs;
      }
      a.distance_m = ComputeMeanSd(distance);
      a.time_s = ComputeMeanSd(time);
      a.control_effort = ComputeMeanSd(effort);
      a.path_ratio = ComputeMeanSd(ratio);
      a.recoveries = ComputeMeanSd(recoveries);
      a.cycles = static_cast<int>(plan_ms.size());
      if (!plan_ms.empty()) {
        a.plan_ms_median = Percentile(plan_ms, 0.5);
        a.plan_ms_p95 = Percentile(plan_ms, 0.95);
        a.plan_ms_max = *std::max_element(plan_ms.begin(), plan_ms.end());
        a.planning_hz_median = a.plan_ms_median > 0.0 ? 1000.0 / a.plan_ms_median : kNaN;
      }
      out.push_back(a);
    }
  }
  return out;
}

// ---------------------------------------------------------------- writers

namespace {

struct MetricRow {
  std::string name;
  std::function<std::string(const EvalAggregate&)> cell;
};

std::vector<MetricRow> MetricRows() {
  return {
      {"runs", [](const EvalAggregate& a) { return std::to_string(a.runs); }},
      {"success", [](const EvalAggregate& a) { return Rate(a.successes, a.runs); }},
      {"collision", [](const EvalAggregate& a) { return Rate(a.collisions, a.runs); }},
      {"timeout (incl. stuck)",
       [](const EvalAggregate& a) { return Rate(a.timeouts, a.runs) + ", " + std::to_string(a.stuck) + " stuck"; }},
      {"not run (invalid start/goal)", [](const EvalAggregate& a) { return std::to_string(a.invalid); }},
      {"traverse distance [m] †", [](const EvalAggregate& a) { return FormatMeanSd(a.distance_m, 2); }},
      {"traverse time [s] †", [](const EvalAggregate& a) { return FormatMeanSd(a.time_s, 1); }},
      {"control effort ∫(v²+ω²)dt †", [](const EvalAggregate& a) { return FormatMeanSd(a.control_effort, 2); }},
      {"path ratio (reference / driven) †",
       [](const EvalAggregate& a) {
         std::string s = FormatMeanSd(a.path_ratio, 3);
         if (a.ratio_missing > 0) s += " (n/a for " + std::to_string(a.ratio_missing) + ")";
         return s;
       }},
      {"recoveries per run", [](const EvalAggregate& a) { return FormatMeanSd(a.recoveries, 1); }},
      {"planning time median / p95 / max [ms]",
       [](const EvalAggregate& a) {
         return Fixed(a.plan_ms_median, 2) + " / " + Fixed(a.plan_ms_p95, 2) + " / " + Fixed(a.plan_ms_max, 1);
       }},
      {"planning frequency, median [Hz]", [](const EvalAggregate& a) { return Fixed(a.planning_hz_median, 0); }},
      // The rate the planner keeps up in 95 % of the cycles (docs/DESIGN.md section 10's "maximum
      // sustained rate"): 1 / the 95th percentile of the planning time.
      {"planning frequency, sustained in 95 % of cycles [Hz]",
       [](const EvalAggregate& a) { return a.plan_ms_p95 > 0.0 ? Fixed(1000.0 / a.plan_ms_p95, 0) : std::string("—"); }},
  };
}

}  // namespace

std::string ResultsMarkdown(const EvalConfig& config, const ExperimentPlan& plan,
                            const std::vector<EvalAggregate>& aggregates, const std::vector<EvalRunResult>& results) {
  std::ostringstream md;
  md << "# rteb_eval: " << ToString(plan.experiment) << "\n\n";
  md << "Planners: ";
  for (std::size_t p = 0; p < plan.planners.size(); ++p)
    md << (p ? ", " : "") << PlannerLabel(plan.planners[p])
       << (plan.planners[p] == "teb" ? " (recovery off)" : " (recovery on)");
  // The rate and the time limit as given (10, 2.5, 0.3), in the JSON's 6-digit form.
  md << ". Seed " << config.seed << ", control " << JsonNumber(config.sim.control_rate_hz) << " Hz, time limit "
     << JsonNumber(config.sim.time_limit_s) << " s, sensor range " << Fixed(config.sim.sensor_range_m, 1) << " m, "
     << (config.sim.use_gnss ? "simulated RTK-GPS" : "true pose") << ", goal tolerance "
     << Fixed(config.sim.goal_position_tolerance_m, 2) << " m / " << Fixed(config.sim.goal_heading_tolerance_rad, 2)
     << " rad.\n\n";
  md << "Scenarios: ";
  for (std::size_t s = 0; s < plan.scenarios.size(); ++s)
    md << (s ? "; " : "") << plan.scenarios[s].name << " = " << plan.scenarios[s].description;
  md << ".\n\n";

  const std::vector<MetricRow> rows = MetricRows();
  const bool any_invalid = std::any_of(aggregates.begin(), aggregates.end(), [](const EvalAggregate& a) { return a.invalid > 0; });
  if (aggregates.size() <= 10) {
    md << "| metric |";
    for (const EvalAggregate& a : aggregates)
      md << " " << MdCell(plan.scenarios.size() > 1 ? a.scenario_name + " " + PlannerLabel(a.planner) : PlannerLabel(a.planner)) << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < aggregates.size(); ++i) md << "---|";
    md << "\n";
    for (const MetricRow& row : rows) {
      if (row.name.rfind("not run", 0) == 0 && !any_invalid) continue;
      md << "| " << row.name << " |";
      for (const EvalAggregate& a : aggregates) md << " " << MdCell(row.cell(a)) << " |";
      md << "\n";
    }
  } else {  // transposed: one row per (scenario, planner)
    md << "| scenario | planner |";
    for (const MetricRow& row : rows)
      if (row.name != "runs" && !(row.name.rfind("not run", 0) == 0 && !any_invalid)) md << " " << row.name << " |";
    md << "\n|---|---|";
    for (const MetricRow& row : rows)
      if (row.name != "runs" && !(row.name.rfind("not run", 0) == 0 && !any_invalid)) md << "---|";
    md << "\n";
    for (const EvalAggregate& a : aggregates) {
      md << "| " << MdCell(a.scenario_name) << " | " << PlannerLabel(a.planner) << " |";
      for (const MetricRow& row : rows)
        if (row.name != "runs" && !(row.name.rfind("not run", 0) == 0 && !any_invalid)) md << " " << MdCell(row.cell(a)) << " |";
      md << "\n";
    }
  }
  md << "\n† mean ± sample standard deviation over the successful runs only (— when no run succeeded). "
        "Path ratio = reference length (admissible hybrid A* on the full ground-truth map) / driven length. "
        "Planning times are wall-clock per control cycle, pooled over all cycles of all runs; frequency = 1 / median. "
        "Timeout counts runs stopped at the time limit and runs that made no progress (stuck).\n";

  md << "\n## Reference paths\n\n";
  int failed_refs = 0;
  for (const EvalCase& c : plan.cases)
    if (!c.reference.ok) ++failed_refs;
  if (plan.cases.size() <= 30 || failed_refs > 0) {
    for (const EvalCase& c : plan.cases) {
      if (plan.cases.size() > 30 && c.reference.ok) continue;
      md << "- " << c.world.name << ": "
         << (c.reference.ok ? Fixed(c.reference.length_m, 2) + " m"
                            : "n/a (" + c.reference.message + "; its path ratio is n/a)")
         << " (" << Fixed(c.reference.planning_time_s, 2) << " s)\n";
    }
  }
  md << "- " << plan.cases.size() - static_cast<std::size_t>(failed_refs) << " of " << plan.cases.size()
     << " references found (budget " << Fixed(config.reference.max_planning_time_s, 1) << " s, "
     << config.reference.max_expansions << " expansions)\n";

  std::vector<const EvalRunResult*> failed;
  for (const EvalRunResult& r : results)
    if (Failed(r)) failed.push_back(&r);
  if (!failed.empty()) {
    md << "\n## Failed runs\n\n| world | planner | run | end | time [s] | distance [m] | last planner message |\n"
          "|---|---|---|---|---|---|---|\n";
    const std::size_t shown = std::min<std::size_t>(failed.size(), 60);
    for (std::size_t i = 0; i < shown; ++i) {
      const EvalRunResult& r = *failed[i];
      std::string message = r.last_message;
      if (message.size() > 160) message = message.substr(0, 157) + "...";
      md << "| " << MdCell(r.world) << " | " << PlannerLabel(r.planner) << " | " << r.run << " | " << r.metrics.end_reason
         << " | " << Fixed(r.metrics.time_s, 1) << " | " << Fixed(r.metrics.distance_m, 2) << " | " << MdCell(message)
         << " |\n";
    }
    if (shown < failed.size()) md << "\n(" << failed.size() - shown << " more in results.csv)\n";
  }
  if (!plan.notes.empty()) {
    md << "\n## Notes\n\n";
    for (const std::string& n : plan.notes) md << "- " << n << "\n";
  }
  return md.str();
}

std::string ResultsCsv(const ExperimentPlan& plan, const std::vector<EvalRunResult>& results) {
  std::ostringstream csv;
  csv << "experiment,scenario,world,world_seed,planner,run,sim_seed,success,collision,timeout,end_reason,distance_m,"
         "time_s,control_effort,path_ratio,reference_length_m,straight_line_m,final_position_error_m,"
         "final_heading_error_rad,plan_ms_median,plan_ms_p95,plan_ms_max,planning_hz_median,cycles,recoveries,"
         "direction_changes,svg,last_message\n";
  auto num = [](double v) { return std::isfinite(v) ? JsonNumber(v) : std::string(); };
  for (const EvalRunResult& r : results) {
    const RunMetrics& m = r.metrics;
    csv << ToString(plan.experiment) << "," << CsvField(r.scenario_name) << "," << CsvField(r.world) << ","
        << r.world_seed << "," << r.planner << "," << r.run << "," << r.sim_seed << "," << (m.success ? 1 : 0) << ","
        << (m.collision ? 1 : 0) << "," << (m.timeout ? 1 : 0) << "," << CsvField(m.end_reason) << ","
        << num(m.distance_m) << "," << num(m.time_s) << "," << num(m.control_effort) << "," << num(r.path_ratio)
        << "," << num(r.reference_length_m) << "," << num(r.straight_line_m) << "," << num(m.final_position_error_m)
        << "," << num(m.final_heading_error_rad) << "," << num(m.plan_ms_median) << "," << num(m.plan_ms_p95) << ","
        << num(m.plan_ms_max) << "," << num(m.planning_hz_median) << "," << m.cycles << "," << m.recoveries << ","
        << m.direction_changes << "," << CsvField(r.svg_path) << "," << CsvField(r.last_message) << "\n";
  }
  return csv.str();
}

std::string ResultsJson(const EvalConfig& config, const ExperimentPlan& plan, const std::vector<EvalAggregate>& aggregates,
                        const std::vector<EvalRunResult>& results) {
  std::ostringstream js;
  auto mean_sd = [](const MeanSd& v) {
    return "{\"n\": " + std::to_string(v.n) + ", \"mean\": " + JsonNumber(v.mean) + ", \"sd\": " + JsonNumber(v.sd) + "}";
  };
  js << "{\"experiment\": " << JsonString(ToString(plan.experiment)) << ",\n \"config\": {\"seed\": " << config.seed
     << ", \"jobs\": " << config.jobs << ", \"planners\": [";
  for (std::size_t p = 0; p < plan.planners.size(); ++p) js << (p ? ", " : "") << JsonString(plan.planners[p]);
  js << "], \"options\": " << JsonString(config.options_path) << ", \"control_rate_hz\": "
     << JsonNumber(config.sim.control_rate_hz) << ", \"time_limit_s\": " << JsonNumber(config.sim.time_limit_s)
     << ", \"sensor_range_m\": " << JsonNumber(config.sim.sensor_range_m)
     << ", \"use_gnss\": " << (config.sim.use_gnss ? "true" : "false")
     << ", \"reference_time_s\": " << JsonNumber(config.reference.max_planning_time_s)
     << ", \"reference_expansions\": " << config.reference.max_expansions << "},\n \"scenarios\": [";
  for (std::size_t s = 0; s < plan.scenarios.size(); ++s)
    js << (s ? ", " : "") << "{\"name\": " << JsonString(plan.scenarios[s].name)
       << ", \"description\": " << JsonString(plan.scenarios[s].description) << "}";
  js << "],\n \"references\": [";
  for (std::size_t i = 0; i < plan.cases.size(); ++i) {
    const EvalCase& c = plan.cases[i];
    js << (i ? ",\n  " : "\n  ") << "{\"world\": " << JsonString(c.world.name) << ", \"ok\": " << (c.reference.ok ? "true" : "false")
       << ", \"length_m\": " << JsonNumber(c.reference.length_m) << ", \"message\": " << JsonString(c.reference.message)
       << ", \"planning_time_s\": " << JsonNumber(c.reference.planning_time_s) << "}";
  }
  js << "],\n \"aggregates\": [";
  for (std::size_t i = 0; i < aggregates.size(); ++i) {
    const EvalAggregate& a = aggregates[i];
    js << (i ? ",\n  " : "\n  ") << "{\"scenario\": " << JsonString(a.scenario_name) << ", \"planner\": "
       << JsonString(a.planner) << ", \"runs\": " << a.runs << ", \"successes\": " << a.successes
       << ", \"collisions\": " << a.collisions << ", \"timeouts\": " << a.timeouts << ", \"stuck\": " << a.stuck
       << ", \"invalid\": " << a.invalid << ", \"success_rate\": " << JsonNumber(a.success_rate)
       << ", \"collision_rate\": " << JsonNumber(a.collision_rate) << ", \"timeout_rate\": " << JsonNumber(a.timeout_rate)
       << ", \"distance_m\": " << mean_sd(a.distance_m) << ", \"time_s\": " << mean_sd(a.time_s)
       << ", \"control_effort\": " << mean_sd(a.control_effort) << ", \"path_ratio\": " << mean_sd(a.path_ratio)
       << ", \"recoveries\": " << mean_sd(a.recoveries) << ", \"total_recoveries\": " << a.total_recoveries
       << ", \"plan_ms_median\": " << JsonNumber(a.plan_ms_median) << ", \"plan_ms_p95\": " << JsonNumber(a.plan_ms_p95)
       << ", \"plan_ms_max\": " << JsonNumber(a.plan_ms_max)
       << ", \"planning_hz_median\": " << JsonNumber(a.planning_hz_median) << ", \"cycles\": " << a.cycles << "}";
  }
  js << "],\n \"runs\": [";
  for (std::size_t i = 0; i < results.size(); ++i) js << (i ? ",\n  " : "\n  ") << results[i].json;
  js << "],\n \"notes\": [";
  for (std::size_t i = 0; i < plan.notes.size(); ++i) js << (i ? ", " : "") << JsonString(plan.notes[i]);
  js << "]}\n";
  return js.str();
}

// ---------------------------------------------------------------- the program

namespace {

bool WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc | std::ios::binary);
  out << text;
  out.flush();
  return static_cast<bool>(out);
}

}  // namespace

int RunEvaluationCli(const std::vector<std::string>& args, const std::atomic<bool>* stop) {
  const Result<EvalConfig> parsed = ParseEvalArguments(args);
  if (!parsed) {
    std::fprintf(stderr, "rteb_eval: %s\n%s", parsed.error().c_str(), EvalUsage().c_str());
    return 2;
  }
  EvalConfig config = parsed.value();
  if (config.help) {
    std::fputs(EvalUsage().c_str(), stdout);
    return 0;
  }
  Result<ExperimentPlan> prepared = PrepareExperiment(config);
  if (!prepared) {
    std::fprintf(stderr, "rteb_eval: %s\n", prepared.error().c_str());
    return 1;
  }
  ExperimentPlan plan = std::move(prepared.value());
  const fs::path out_dir = config.out_dir.empty() ? fs::path("build/eval") / ToString(config.experiment) : fs::path(config.out_dir);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir)) {
    std::fprintf(stderr, "rteb_eval: cannot create the output folder '%s'%s%s\n", out_dir.string().c_str(),
                 ec ? ": " : "", ec ? ec.message().c_str() : "");
    return 1;
  }
  if (config.svg != SvgMode::kNone) {
    fs::create_directories(out_dir / "svg", ec);
    if (ec) {
      std::fprintf(stderr, "rteb_eval: cannot create '%s': %s\n", (out_dir / "svg").string().c_str(), ec.message().c_str());
      return 1;
    }
  }
  std::ofstream jsonl(out_dir / "runs.jsonl", std::ios::trunc);
  if (!jsonl) {
    std::fprintf(stderr, "rteb_eval: cannot write '%s'\n", (out_dir / "runs.jsonl").string().c_str());
    return 1;
  }
  std::fprintf(stderr, "rteb_eval: %s, %zu world%s, %zu runs, %d job%s, output %s\n", ToString(config.experiment),
               plan.cases.size(), plan.cases.size() == 1 ? "" : "s", plan.jobs.size(), config.jobs,
               config.jobs == 1 ? "" : "s", out_dir.string().c_str());

  ComputeReferences(config, &plan, stop);

  std::vector<EvalRunResult> invalid_results;
  for (std::size_t c = 0; c < plan.cases.size(); ++c) {
    if (plan.cases[c].invalid_reason.empty()) continue;
    for (std::size_t p = 0; p < plan.planners.size(); ++p) {
      invalid_results.push_back(InvalidCaseResult(plan, static_cast<int>(c), static_cast<int>(p)));
      jsonl << invalid_results.back().json << "\n";
    }
  }
  jsonl.flush();
  bool write_error = !jsonl;

  // The first case of every scenario (for --svg first).
  std::vector<int> first_case(plan.scenarios.size(), -1);
  for (std::size_t c = 0; c < plan.cases.size(); ++c)
    if (first_case[static_cast<std::size_t>(plan.cases[c].scenario)] < 0)
      first_case[static_cast<std::size_t>(plan.cases[c].scenario)] = static_cast<int>(c);

  const int n_jobs = static_cast<int>(plan.jobs.size());
  std::vector<EvalRunResult> job_results(plan.jobs.size());
  std::vector<char> finished(plan.jobs.size(), 0);
  std::mutex mutex;
  int done = 0, failed = 0;
  Progress progress("runs", n_jobs, config.progress);
  ParallelFor(
      n_jobs, config.jobs,
      [&](int i) {
        const EvalJob& job = plan.jobs[static_cast<std::size_t>(i)];
        const EvalCase& c = plan.cases[static_cast<std::size_t>(job.case_index)];
        std::string svg;
        if (config.svg == SvgMode::kAll ||
            (config.svg == SvgMode::kFirst && job.run == 1 &&
             first_case[static_cast<std::size_t>(c.scenario)] == job.case_index))
          svg = (out_dir / "svg" / (c.world.name + "_" + plan.planners[static_cast<std::size_t>(job.planner_index)] +
                                    "_run" + std::to_string(job.run) + ".svg"))
                    .string();
        EvalRunResult r;
        try {
          r = RunEvalJob(plan, i, config.sim, svg);
        } catch (const std::exception& e) {  // a bug, not an expected failure: record it, keep going
          r = InvalidCaseResult(plan, job.case_index, job.planner_index);
          r.job = i;
          r.run = job.run;
          r.sim_seed = job.sim_seed;
          r.metrics.end_reason = "error";
          r.last_message = std::string("exception: ") + e.what();
          SetJsonWithoutRun(plan, job.case_index, &r);  // the record says so too
        }
        std::lock_guard<std::mutex> lock(mutex);
        jsonl << r.json << "\n";
        jsonl.flush();
        if (!jsonl) write_error = true;
        if (!r.svg_error.empty()) {
          std::fprintf(stderr, "rteb_eval: %s\n", r.svg_error.c_str());
          write_error = true;
        }
        if (Failed(r)) ++failed;
        job_results[static_cast<std::size_t>(i)] = std::move(r);
        finished[static_cast<std::size_t>(i)] = 1;
        progress.Update(++done, failed);
      },
      stop);
  progress.Finish(done, failed);
  const bool interrupted = done < n_jobs;

  std::vector<EvalRunResult> results = std::move(invalid_results);
  for (std::size_t i = 0; i < job_results.size(); ++i)
    if (finished[i]) results.push_back(std::move(job_results[i]));
  if (interrupted)
    plan.notes.push_back("interrupted: " + std::to_string(done) + " of " + std::to_string(n_jobs) + " runs finished");
  const std::vector<EvalAggregate> aggregates = Aggregate(plan, results);
  const std::string md = ResultsMarkdown(config, plan, aggregates, results);
  bool ok = !write_error;
  ok = WriteFile(out_dir / "results.md", md) && ok;
  ok = WriteFile(out_dir / "results.csv", ResultsCsv(plan, results)) && ok;
  ok = WriteFile(out_dir / "results.json", ResultsJson(config, plan, aggregates, results)) && ok;
  std::fputs(md.c_str(), stdout);
  std::printf("\nresults: %s (and results.csv, results.json, runs.jsonl)\n", (out_dir / "results.md").string().c_str());
  int svgs = 0;
  for (const EvalRunResult& r : results)
    if (!r.svg_path.empty() && ++svgs <= 12) std::printf("picture: %s\n", r.svg_path.c_str());
  if (svgs > 12) std::printf("... %d pictures in %s\n", svgs, (out_dir / "svg").string().c_str());
  if (!ok) {
    std::fprintf(stderr, "rteb_eval: could not write every result file in '%s'\n", out_dir.string().c_str());
    return 1;
  }
  return interrupted ? 130 : 0;
}

}  // namespace rteb::sim
