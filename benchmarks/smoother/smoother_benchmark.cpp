// BM_Smoother/N: one Smoother::Smooth call on an N-point path, default options (the paper's
// weights), one core. The path is a zig-zag through the analytic 4 m corridor of the smoother's
// tests (tests/smoother/analytic_worlds.hpp): the fields are closed-form, so the time is the
// smoother's own (Ceres solve, guards, exact footprint check).

#include <benchmark/benchmark.h>

#include "analytic_worlds.hpp"
#include "rteb/smoother/smoother.hpp"

namespace {

using rteb::smoother_testing::CorridorWorld;

void BM_Smoother(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  CorridorWorld world;
  const rteb::Path input = rteb::smoother_testing::PathThrough(
      rteb::smoother_testing::ZigZag(2.0, 18.0, 16.0 / (n - 1), 3.0, 0.4, 4.0), rteb::Direction::kForward);
  const rteb::Smoother smoother(rteb::Smoother::Options(), rteb::AckermannModel::Hunter2(),
                                rteb::Footprint::Hunter2());
  rteb::Smoother::Summary summary;
  for (auto _ : state) {
    rteb::Path out = smoother.Smooth(input, world.voronoi, world.clearance, world.grid, &summary);
    benchmark::DoNotOptimize(out);
  }
  state.counters["points"] = static_cast<double>(input.size());
  state.counters["iterations"] = summary.iterations;
  state.counters["solver_ms"] = summary.solver_time_s * 1e3;
  state.SetLabel(rteb::ToString(summary.status));
}
BENCHMARK(BM_Smoother)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
