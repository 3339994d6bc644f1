// Hybrid A* on the scenario worlds (tests/support/scenario_worlds.hpp): one Plan call
// per iteration against a prebuilt distance map (building the map is the distance-map
// component's cost, measured there). Counters: expansions, path length, direction changes and
// whether the plan succeeded (1) — a failed plan is reported, never hidden.
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "rteb/hybrid_astar/hybrid_astar.hpp"
#include "rteb/voronoi/distance_map.hpp"
#include "support/scenario_worlds.hpp"

namespace rteb {
namespace {

void RunScenario(benchmark::State& state, const std::string& name, HybridAStarHeuristic heuristic) {
  const testing::Scenario s = testing::ScenarioByName(name);
  DistanceMap map;
  if (!map.Build(s.grid).ok()) {
    state.SkipWithError("distance map build failed");
    return;
  }
  const CircleFootprintChecker checker(map, s.vehicle.footprint, CircleFootprintChecker::Options());
  HybridAStar::Options options;
  options.heuristic = heuristic;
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
  return 0;
}
const int kRegistered = RegisterAll();

}  // namespace
}  // namespace rteb
BENCHMARK_MAIN();
