// Hybrid A* on the scenario worlds (tests/support/scenario_worlds.hpp): one Plan call
// per iteration against a prebuilt distance map (building the map is the distance-map
// component's cost, measured there). Counters: expansions, path length, direction changes and
// whether the plan succeeded (1) — a failed plan is reported, never hidden.
// BM_ReedsSheppShortest times the analytic shot's path alone over fixed random pose pairs;
// BM_HybridAStarFineBins the 50 m worlds with 0.5 m bins instead of their car's default 1 m.
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "rteb/hybrid_astar/hybrid_astar.hpp"
#include "rteb/hybrid_astar/reeds_shepp.hpp"
#include "rteb/voronoi/distance_map.hpp"
#include "support/scenario_worlds.hpp"

namespace rteb {
namespace {

void RunScenario(benchmark::State& state, const std::string& name, HybridAStarHeuristic heuristic,
                 double xy_bin_m = HybridAStar::Options().xy_bin_m) {
  const testing::Scenario s = testing::ScenarioByName(name);
  DistanceMap map;
  if (!map.Build(s.grid).ok()) {
    state.SkipWithError("distance map build failed");
    return;
  }
  const CircleFootprintChecker checker(map, s.vehicle.footprint, CircleFootprintChecker::Options());
  HybridAStar::Options options;
  options.heuristic = heuristic;
  options.xy_bin_m = xy_bin_m;
  options.max_planning_time_s = 10.0;
  HybridAStar planner(s.vehicle.model, options);
  HybridAStarResult result;
  for (auto _ : state) {
    result = planner.Plan(s.start, s.goal, checker);
    benchmark::DoNotOptimize(result.path.poses.data());
  }
  state.counters["found"] = result.IsSolutionUsable() ? 1.0 : 0.0;
  state.counters["expansions"] = result.statistics.expansions;
  state.counters["nodes"] = result.statistics.nodes_generated;
  state.counters["length_m"] = result.statistics.path_length_m;
  state.counters["direction_changes"] = result.statistics.direction_changes;
  state.counters["by_shot"] = result.statistics.goal_by_analytic_shot ? 1.0 : 0.0;
}

// Shortest over 1024 fixed pose pairs within 12 turning radii of each other (the shots of
// wall50's search are up to ~6 radii long); reported per call.
void BM_ReedsSheppShortest(benchmark::State& state) {
  const double radius = 7.46;  // wall50's car: wheelbase 2 m, 15 degrees of steering
  const ReedsShepp rs(radius);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> position(-12.0 * radius, 12.0 * radius), heading(-3.14159, 3.14159);
  std::vector<std::pair<Pose2, Pose2>> pairs;
  for (int i = 0; i < 1024; ++i)
    pairs.emplace_back(Pose2(position(rng), position(rng), heading(rng)), Pose2(position(rng), position(rng), heading(rng)));
  std::size_t i = 0;
  double total = 0.0;
  for (auto _ : state) {
    const ReedsSheppPath path = rs.Shortest(pairs[i].first, pairs[i].second);
    total += path.length_m;
    benchmark::DoNotOptimize(total);
    i = (i + 1) & 1023;
  }
  state.counters["mean_length_m"] = total / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ReedsSheppShortest)->Unit(benchmark::kMicrosecond);

const char* const kScenarios[] = {"open", "wall_gap", "narrow_gap", "parallel_park", "u_turn", "open50", "wall50"};

int RegisterAll() {
  for (const char* name : kScenarios) {
    benchmark::RegisterBenchmark((std::string("BM_HybridAStar/") + name).c_str(),
                                 [name](benchmark::State& st) { RunScenario(st, name, HybridAStarHeuristic::kPaper); })
        ->Unit(benchmark::kMillisecond);
  }
  for (const char* name : kScenarios) {
    benchmark::RegisterBenchmark((std::string("BM_HybridAStarAdmissible/") + name).c_str(),
                                 [name](benchmark::State& st) {
                                   RunScenario(st, name, HybridAStarHeuristic::kAdmissible);
                                 })
        ->Unit(benchmark::kMillisecond);
  }
  for (const char* name : kScenarios) {
    benchmark::RegisterBenchmark((std::string("BM_HybridAStarObstacleAware/") + name).c_str(),
                                 [name](benchmark::State& st) {
                                   RunScenario(st, name, HybridAStarHeuristic::kObstacleAware);
                                 })
        ->Unit(benchmark::kMillisecond);
  }
  // The 50 m worlds with the Hunter 2.0's bins (0.5 m, four times the bins of the default for
  // their car of 2 m wheelbase), the paper's heuristic and otherwise default options: a side
  // figure; the targets are measured with the defaults above.
  for (const char* name : {"open50", "wall50"}) {
    benchmark::RegisterBenchmark((std::string("BM_HybridAStarFineBins/") + name).c_str(),
                                 [name](benchmark::State& st) {
                                   RunScenario(st, name, HybridAStarHeuristic::kPaper, 0.5);
                                 })
        ->Unit(benchmark::kMillisecond);
  }
  return 0;
}
const int kRegistered = RegisterAll();

}  // namespace
}  // namespace rteb
BENCHMARK_MAIN();
