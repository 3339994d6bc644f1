// The timed-elastic-band optimiser on the benchmark world of issue 6: a 20 m x 20 m grid at
// 0.1 m with scattered round obstacles, the clearance read from rteb::DistanceMap, a band across
// the diagonal with a fixed number of poses (min_samples = max_samples = N, dt_ref = T / (N-1)).
//   BM_TebOptimize/N        cold start (fresh optimiser: straight-line band, problem build)
//   BM_TebOptimizeWarm/50   the second cycle of a warm-started band (robot 0.1 s further on)
//   BM_TebLinearSolver/<s>  BM_TebOptimize/50 with each Ceres linear solver
//   BM_TebRecovery/straight, /path  the two optimisations of BM_PlannerCycle/recovery
//                           (benchmarks/planner): the cold straight band through the wall and the
//                           band initialised from the planner's recovery path (recorded)
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "rteb/teb/teb_optimizer.hpp"
#include "rteb/voronoi/distance_map.hpp"
#include "teb_scenarios.hpp"

namespace rteb {
namespace {

struct World {
  OccupancyGrid grid{200, 200, 0.1};
  DistanceMap map;
  Pose2 start{1.5, 1.5, kPi / 4.0};
  Pose2 goal{18.5, 18.5, kPi / 4.0};
  World() {
    teb_test::RasterizeDiscs(teb_test::ScatteredDiscs(25, 42), &grid);
    if (!map.Build(grid).ok()) std::abort();
  }
  TebRequest Request() const {
    TebRequest r;
    r.start = start;
    r.goal = goal;
    r.clearance = &map.DistanceField();
    r.grid = &grid;
    return r;
  }
};

const World& TheWorld() {
  static const World world;
  return world;
}

TebOptions OptionsFor(int poses, TebLinearSolver solver = TebOptions().linear_solver) {
  TebOptions o;
  const double distance = (TheWorld().goal.position() - TheWorld().start.position()).norm();
  o.dt_ref_s = distance / o.model.max_speed_mps / (poses - 1);
  o.dt_hysteresis_s = o.dt_ref_s / 3.0;
  o.min_dt_s = std::min(o.min_dt_s, o.dt_ref_s / 4.0);
  o.min_samples = poses;
  o.max_samples = poses;
  o.linear_solver = solver;
  return o;
}

struct Totals {
  double iterations = 0, jacobians = 0, costs = 0, feasible = 0, poses = 0, build_ms = 0, solve_ms = 0,
         check_ms = 0;
  void Add(const TebSummary& s) {
    iterations += s.inner_iterations;
    jacobians += s.jacobian_evaluations;
    costs += s.cost_evaluations;
    feasible += s.status == TebStatus::kFeasible;
    poses += s.poses;
    build_ms += s.build_time_ms;
    solve_ms += s.solve_time_ms;
    check_ms += s.feasibility_time_ms;
  }
  void Report(benchmark::State& state) const {
    const double n = static_cast<double>(state.iterations());
    state.counters["lm_iterations"] = iterations / n;
    state.counters["jacobian_evals"] = jacobians / n;
    state.counters["cost_evals"] = costs / n;
    state.counters["feasible"] = feasible / n;
    state.counters["poses"] = poses / n;
    state.counters["build_ms"] = build_ms / n;
    state.counters["solve_ms"] = solve_ms / n;
    state.counters["check_ms"] = check_ms / n;
  }
};

void RunCold(benchmark::State& state, const TebOptions& options) {
  const World& w = TheWorld();
  const TebRequest request = w.Request();
  Totals totals;
  for (auto _ : state) {
    TebOptimizer opt(options);
    const TebSummary s = opt.Optimize(request);
    benchmark::DoNotOptimize(s.final_cost);
    totals.Add(s);
  }
  totals.Report(state);
}

void BM_TebOptimize(benchmark::State& state) { RunCold(state, OptionsFor(static_cast<int>(state.range(0)))); }
BENCHMARK(BM_TebOptimize)->Arg(20)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_TebOptimizeWarm(benchmark::State& state) {
  const World& w = TheWorld();
  const TebOptions options = OptionsFor(static_cast<int>(state.range(0)));
  constexpr double kControlPeriodS = 0.1;
  Totals totals;
  for (auto _ : state) {
    state.PauseTiming();
    auto opt = std::make_unique<TebOptimizer>(options);
    opt->Optimize(w.Request());
    // The robot followed the band for one control period.
    const TimedElasticBand& band = opt->band();
    TebRequest next = w.Request();
    next.start = InterpolatePose(band.pose(0), band.pose(1), std::min(1.0, kControlPeriodS / band.dt(0)));
    next.start_v_mps = band.SegmentSpeed(0);
    next.start_omega_radps = band.SegmentAngularSpeed(0);
    state.ResumeTiming();
    const TebSummary s = opt->Optimize(next);
    benchmark::DoNotOptimize(s.final_cost);
    state.PauseTiming();
    totals.Add(s);
    opt.reset();
    state.ResumeTiming();
  }
  totals.Report(state);
}
BENCHMARK(BM_TebOptimizeWarm)->Arg(50)->Unit(benchmark::kMillisecond);

// The planner benchmark's recovery world (teb_scenarios.hpp) with its distance map.
struct RecoveryWorld : teb_test::RecoveryWorld {
  DistanceMap map;
  RecoveryWorld() {
    if (!map.Build(grid).ok()) std::abort();
  }
  TebRequest Request(bool with_path) const {
    TebRequest r;
    r.start = start;
    r.goal = goal;
    r.clearance = &map.DistanceField();
    r.grid = &grid;
    if (with_path) r.initial_path = &path;
    return r;
  }
};

const RecoveryWorld& TheRecoveryWorld() {
  static const RecoveryWorld world;
  return world;
}

void BM_TebRecovery(benchmark::State& state, bool with_path) {
  const RecoveryWorld& w = TheRecoveryWorld();
  const TebRequest request = w.Request(with_path);
  Totals totals;
  for (auto _ : state) {
    TebOptimizer opt;  // the planner's defaults: TebOptions() with the hunter2 vehicle
    const TebSummary s = opt.Optimize(request);
    benchmark::DoNotOptimize(s.final_cost);
    totals.Add(s);
  }
  totals.Report(state);
}
BENCHMARK_CAPTURE(BM_TebRecovery, straight, false)->Name("BM_TebRecovery/straight")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TebRecovery, path, true)->Name("BM_TebRecovery/path")->Unit(benchmark::kMillisecond);

void RegisterLinearSolvers() {
  const TebLinearSolver solvers[] = {
      TebLinearSolver::kSparseNormalCholeskySuiteSparse, TebLinearSolver::kSparseNormalCholeskyEigen,
      TebLinearSolver::kSparseNormalCholeskyCxSparse,    TebLinearSolver::kDenseNormalCholesky,
      TebLinearSolver::kDenseQr,                         TebLinearSolver::kDenseSchur,
      TebLinearSolver::kSparseSchur,                     TebLinearSolver::kIterativeSchur,
      TebLinearSolver::kCgnr};
  for (TebLinearSolver s : solvers) {
    benchmark::RegisterBenchmark((std::string("BM_TebLinearSolver/") + ToString(s)).c_str(),
                                 [s](benchmark::State& state) { RunCold(state, OptionsFor(50, s)); })
        ->Unit(benchmark::kMillisecond);
  }
}
const int kRegistered = (RegisterLinearSolvers(), 0);

}  // namespace
}  // namespace rteb

BENCHMARK_MAIN();
