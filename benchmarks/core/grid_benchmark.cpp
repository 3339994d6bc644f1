// Grid <-> world conversions and the exact footprint check: the per-point costs every planner
// component pays.
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "rteb/core/collision.hpp"
#include "rteb/core/occupancy_grid.hpp"

namespace rteb {
namespace {

std::vector<Eigen::Vector2d> RandomPoints(int n, double extent) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, extent);
  std::vector<Eigen::Vector2d> pts(static_cast<std::size_t>(n));
  for (auto& p : pts) p = {u(rng), u(rng)};
  return pts;
}

void BM_GridWorldToCell(benchmark::State& state) {
  const OccupancyGrid grid(200, 200, 0.1, Pose2(0.0, 0.0, 0.2));
  const auto pts = RandomPoints(1024, 20.0);
  for (auto _ : state) {
    long sum = 0;
    for (const auto& p : pts) {
      const CellIndex c = grid.WorldToCell(p);
      sum += c.x + c.y;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(pts.size()));
}
BENCHMARK(BM_GridWorldToCell);

void BM_GridCellCenter(benchmark::State& state) {
  const OccupancyGrid grid(200, 200, 0.1, Pose2(-10.0, -10.0, 0.0));
  for (auto _ : state) {
    double sum = 0.0;
    for (int y = 0; y < grid.height(); y += 4)
      for (int x = 0; x < grid.width(); x += 4) sum += grid.CellCenter(x, y).x();
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * 50 * 50);
}
BENCHMARK(BM_GridCellCenter);

void BM_FootprintCollides(benchmark::State& state) {
  OccupancyGrid grid(200, 200, 0.1);
  std::mt19937 rng(1);
  std::bernoulli_distribution occ(0.02);
  for (auto& c : grid.mutable_cells()) c = occ(rng) ? CellState::kOccupied : CellState::kFree;
  const Footprint fp = Footprint::Hunter2();
  const auto pts = RandomPoints(256, 18.0);
  for (auto _ : state) {
    int hits = 0;
    for (std::size_t i = 0; i < pts.size(); ++i)
      hits += FootprintCollides(grid, fp, Pose2(pts[i].x() + 1.0, pts[i].y() + 1.0, 0.1 * static_cast<double>(i)));
    benchmark::DoNotOptimize(hits);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(pts.size()));
}
BENCHMARK(BM_FootprintCollides);

}  // namespace
}  // namespace rteb

BENCHMARK_MAIN();
