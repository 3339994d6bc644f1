// One rteb::Planner cycle on a 20 m x 20 m local map at 0.1 m with the hunter2 preset:
// BM_PlannerCycle/open — open space, the band warm-started from the previous cycle (no recovery);
// BM_PlannerCycle/recovery — a wall across the straight route with an opening off to the side,
// the band cold-started every cycle, so that it is infeasible and the recovery (hybrid A*,
// smoother, band reinitialisation) runs each time.
// The counters give each stage's median time over the iterations, in milliseconds.
#include <algorithm>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "rteb/planner/planner.hpp"

namespace rteb {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct StageTimes {
  std::vector<double> map, teb, feasibility, hybrid_astar, smoother, total;
  void Add(const PlanDiagnostics& d) {
    map.push_back(d.distance_map_ms);
    teb.push_back(d.teb_ms);
    feasibility.push_back(d.feasibility_ms);
    hybrid_astar.push_back(d.hybrid_astar_ms);
    smoother.push_back(d.smoother_ms);
    total.push_back(d.total_ms);
  }
  void Report(benchmark::State& state) const {
    state.counters["map_ms"] = Median(map);
    state.counters["teb_ms"] = Median(teb);
    state.counters["feasibility_ms"] = Median(feasibility);
    state.counters["hybrid_astar_ms"] = Median(hybrid_astar);
    state.counters["smoother_ms"] = Median(smoother);
    state.counters["total_ms"] = Median(total);
  }
};

void BM_PlannerCycleOpen(benchmark::State& state) {
  const OccupancyGrid map(200, 200, 0.1);
  Planner planner;
  RobotState robot;
  robot.pose = Pose2(2.0, 10.0, 0.0);
  const GlobalPath path = {robot.pose, Pose2(18.0, 10.0, 0.0)};
  PlanResult warmup = planner.Plan(robot, path, map);  // the band exists from here on
  if (warmup.status != PlanStatus::kOk) state.SkipWithError(("warm-up cycle: " + warmup.BriefReport()).c_str());
  StageTimes times;
  for (auto _ : state) {
    PlanResult r = planner.Plan(robot, path, map);
    benchmark::DoNotOptimize(r.command);
    if (r.diagnostics.recovery_ran || r.status != PlanStatus::kOk) {
      state.SkipWithError(("unexpected: " + r.BriefReport()).c_str());
      break;
    }
    times.Add(r.diagnostics);
  }
  times.Report(state);
}

void BM_PlannerCycleRecovery(benchmark::State& state) {
  OccupancyGrid map(200, 200, 0.1);
  for (int y = 0; y < 200; ++y) {
    if (y >= 135 && y < 160) continue;  // a 2.5 m opening, 3.5 to 6 m off the straight line
    for (int x = 90; x < 100; ++x) map.Set(x, y, CellState::kOccupied);
  }
  Planner planner;
  RobotState robot;
  robot.pose = Pose2(6.0, 10.0, 0.0);  // the wall 2.2 m ahead of the bumper
  const GlobalPath path = {robot.pose, Pose2(17.0, 10.0, 0.0)};
  StageTimes times;
  for (auto _ : state) {
    planner.Reset();  // a cold band: the straight line through the wall, so recovery runs
    PlanResult r = planner.Plan(robot, path, map);
    benchmark::DoNotOptimize(r.command);
    if (!r.diagnostics.recovery_ran || r.status != PlanStatus::kRecovered) {
      state.SkipWithError(("the recovery did not run or failed: " + r.BriefReport()).c_str());
      break;
    }
    times.Add(r.diagnostics);
  }
  times.Report(state);
}

BENCHMARK(BM_PlannerCycleOpen)->Name("BM_PlannerCycle/open")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlannerCycleRecovery)->Name("BM_PlannerCycle/recovery")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rteb

BENCHMARK_MAIN();
