// rteb::voronoi benchmarks: the full pipeline (d_obs with labels, Voronoi diagram, d_vor, field),
// the exact EDT alone, and the incremental update after one 8x8 block moves by one cell.
// Maps: seeded random blocks covering about 20 % of the cells (the tests' scenario generator).
#include <benchmark/benchmark.h>

#include <vector>

#include "../../src/voronoi/site_distance_transform.hpp"
#include "../../tests/voronoi/voronoi_scenarios.hpp"
#include "rteb/voronoi/distance_map.hpp"

namespace rteb {
namespace {

OccupancyGrid BenchMap(int side) { return voronoi_scenarios::RandomBlocks(side, 0.2, 1234, 2, 12); }

void BM_VoronoiFullBuild(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const OccupancyGrid grid = BenchMap(side);
  DistanceMap map;
  for (auto _ : state) {
    const Status st = map.Build(grid);
    benchmark::DoNotOptimize(st);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(grid.size()));
}
BENCHMARK(BM_VoronoiFullBuild)->Arg(200)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);

// The exact EDT with labels alone (no diagram, d_vor or field), on the same kind of map.
void BM_DistanceOnlyFullBuild(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const OccupancyGrid grid = BenchMap(side);
  voronoi_internal::SiteDistanceTransform edt;
  for (auto _ : state) {
    edt.Reset(side, side, false, voronoi_internal::kInfSq);
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x)
        if (grid.At(x, y) == CellState::kOccupied) edt.SetSiteFlag(edt.Pad(x, y), true);
    edt.FullBuild();
    benchmark::DoNotOptimize(edt.sqdist_data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(grid.size()));
}
BENCHMARK(BM_DistanceOnlyFullBuild)->Arg(1000)->Unit(benchmark::kMillisecond);

// One 8x8 obstacle in free space moves one cell to the right (and back on the next iteration):
// 8 cells occupied, 8 cleared, then Update() (d_obs, diagram, d_vor, field).
void BM_VoronoiIncrementalMovingBlock(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  OccupancyGrid grid = BenchMap(side);
  // Clear a 40x40 area in the middle and put the block there, so it moves among free cells.
  const int cx = side / 2, cy = side / 2;
  for (int y = cy - 20; y < cy + 20; ++y)
    for (int x = cx - 20; x < cx + 20; ++x) grid.Set(x, y, CellState::kFree);
  int bx = cx - 4;
  const int by = cy - 4;
  for (int y = by; y < by + 8; ++y)
    for (int x = bx; x < bx + 8; ++x) grid.Set(x, y, CellState::kOccupied);
  DistanceMap map;
  if (!map.Build(grid).ok()) {
    state.SkipWithError("Build failed");
    return;
  }
  int dir = 1;
  std::vector<CellIndex> added(8), removed(8);
  std::size_t changed = 0;
  for (auto _ : state) {
    for (int k = 0; k < 8; ++k) {
      added[k] = {dir > 0 ? bx + 8 : bx - 1, by + k};
      removed[k] = {dir > 0 ? bx : bx + 7, by + k};
    }
    map.ExchangeObstacles(added, removed);
    const Status st = map.Update();
    benchmark::DoNotOptimize(st);
    changed += map.LastUpdateChangedCells();
    bx += dir;
    dir = -dir;
  }
  state.counters["changed_cells"] = benchmark::Counter(static_cast<double>(changed) / state.iterations());
}
BENCHMARK(BM_VoronoiIncrementalMovingBlock)->Arg(2000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rteb

BENCHMARK_MAIN();
