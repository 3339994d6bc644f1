// BM_Smoother/N: one Smoother::Smooth call on the narrow_gap recovery path (hybrid A* with
// default options in tests/support's narrow_gap world, DistanceMap's fields), resampled
// beforehand to N points, default smoother options otherwise (the paper's weights), one core.
// The time covers the whole call: the Ceres solve, the guards and the exact footprint check.


#include <benchmark/benchmark.h>

#include "rteb/smoother/smoother.hpp"
#include "scenario_paths.hpp"

namespace {

const rteb::smoother_testing::ScenarioPath& NarrowGapPath() {
  static const rteb::smoother_testing::ScenarioPath plan =
      rteb::smoother_testing::PlanScenario(rteb::testing::NarrowGap());
  return plan;
}

void BM_Smoother(benchmark::State& state) {
  const auto& plan = NarrowGapPath();
  if (!plan.ok) {
    state.SkipWithError(plan.message.c_str());
    return;
  }
  const int n = static_cast<int>(state.range(0));
  const rteb::Path input = rteb::ResamplePath(plan.path, plan.path.Length() / (n - 1));
  rteb::Smoother::Options options;
  options.resample_spacing_m = 0.0;  // the input already has N points
  const rteb::Smoother smoother(options, plan.scenario.vehicle.model, plan.scenario.vehicle.footprint);
  rteb::Smoother::Summary summary;
  for (auto _ : state) {
    rteb::Path out = smoother.Smooth(input, plan.map->VoronoiField(), plan.map->DistanceField(),
                                     plan.scenario.grid, &summary);
    benchmark::DoNotOptimize(out);
  }
  state.counters["points"] = static_cast<double>(input.size());
  state.counters["lm_iterations"] = summary.iterations;
  state.counters["solver_ms"] = summary.solver_time_s * 1e3;
  // The quality of the result, so that a faster setting is not bought with a worse path: J
  // before/after (the paper's weights) and the largest |kappa| after, 1/m (kappa_max 0.597).
  state.counters["J_in"] = summary.initial_cost.total();
  state.counters["J_out"] = summary.final_cost.total();
  state.counters["max_kappa_out"] = summary.max_curvature_out;
  state.SetLabel(rteb::ToString(summary.status));
}
BENCHMARK(BM_Smoother)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
