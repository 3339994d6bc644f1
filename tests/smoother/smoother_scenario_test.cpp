// rteb::Smoother on hybrid A*'s recovery paths in the scenario worlds (wall_gap, narrow_gap,
// parallel_park, u_turn), with DistanceMap's fields and the default options (the paper's
// weights, resampling to 0.3 m), as the planner runs it.

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rteb/smoother/smoother.hpp"
#include "scenario_paths.hpp"

namespace rteb {
namespace {

using smoother_testing::PlanScenario;
using smoother_testing::ScenarioPath;

struct Stats {
  double min_clearance = std::numeric_limits<double>::infinity();
  double mean_clearance = 0.0;
};

Stats ClearanceStats(const Path& p, const Field2D& clearance) {
  Stats s;
  for (const auto& pp : p.poses) {
    const double c = clearance(pp.pose.x(), pp.pose.y());
    s.min_clearance = std::min(s.min_clearance, c);
    s.mean_clearance += c / static_cast<double>(p.size());
  }
  return s;
}

// The same-direction segments of a path, each with its two end poses.
std::vector<Path> Segments(const Path& p) {
  std::vector<std::size_t> cuts = p.Cusps();
  cuts.insert(cuts.begin(), 0);
  cuts.push_back(p.size() - 1);
  std::vector<Path> out;
  for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
    Path s;
    s.poses.assign(p.poses.begin() + static_cast<std::ptrdiff_t>(cuts[c]),
                   p.poses.begin() + static_cast<std::ptrdiff_t>(cuts[c + 1]) + 1);
    out.push_back(s);
  }
  return out;
}

struct Outcome {
  ScenarioPath plan;
  Path resampled;  // the path the solver starts from
  Path smoothed;
  Smoother::Summary summary;
  double max_curvature = 0.0;
};

Outcome SmoothScenario(testing::Scenario scenario) {
  Outcome o;
  o.plan = PlanScenario(std::move(scenario));
  if (!o.plan.ok) return o;
  Smoother::Options options;
  options.max_solver_time_s = 10.0;  // never reached, so that no result depends on the machine
  const Smoother smoother(options, o.plan.scenario.vehicle.model, o.plan.scenario.vehicle.footprint);
  o.max_curvature = smoother.max_curvature();
  o.resampled = ResamplePath(o.plan.path, options.resample_spacing_m);
  o.smoothed = smoother.Smooth(o.plan.path, o.plan.map->VoronoiField(), o.plan.map->DistanceField(),
                               o.plan.scenario.grid, &o.summary);
  return o;
}

void ExpectCommonProperties(const Outcome& o) {
  ASSERT_EQ(o.summary.status, SmootherStatus::kSmoothed) << o.summary.BriefReport();
  const Field2D& clearance = o.plan.map->DistanceField();
  // Minimum clearance never decreases (against the input's own poses).
  EXPECT_GE(ClearanceStats(o.smoothed, clearance).min_clearance,
            ClearanceStats(o.plan.path, clearance).min_clearance);
  // |kappa| <= 1.05 kappa_max at >= 98 % of interior points.
  const std::vector<double> k_out = DiscreteCurvature(o.smoothed);
  int within = 0;
  for (std::size_t i = 1; i + 1 < k_out.size(); ++i) within += k_out[i] <= 1.05 * o.max_curvature;
  EXPECT_GE(within, static_cast<int>(0.98 * static_cast<double>(k_out.size() - 2)));
  // No worse than the path the solver started from where that was within the limit, segment by
  // segment: a segment the guard gave back unresampled must be the input's own.
  const std::vector<Path> seg_out = Segments(o.smoothed), seg_start = Segments(o.resampled),
                          seg_in = Segments(o.plan.path);
  ASSERT_EQ(seg_out.size(), seg_in.size());
  ASSERT_EQ(seg_start.size(), seg_in.size());
  for (std::size_t s = 0; s < seg_out.size(); ++s) {
    if (seg_out[s].size() != seg_start[s].size()) {
      ASSERT_EQ(seg_out[s].size(), seg_in[s].size()) << "segment " << s;
      for (std::size_t i = 0; i < seg_in[s].size(); ++i)
        EXPECT_EQ(seg_out[s].poses[i].pose, seg_in[s].poses[i].pose) << "segment " << s << ", pose " << i;
      continue;
    }
    const std::vector<double> a = DiscreteCurvature(seg_start[s]), b = DiscreteCurvature(seg_out[s]);
    for (std::size_t i = 1; i + 1 < a.size(); ++i) {
      if (a[i] <= o.max_curvature) {
        EXPECT_LE(b[i], 1.05 * o.max_curvature) << "segment " << s << ", point " << i;
      }
    }
  }
  // Start, goal and cusps exactly preserved, the number of cusps unchanged.
  EXPECT_EQ(o.smoothed.poses.front().pose, o.plan.path.poses.front().pose);
  EXPECT_EQ(o.smoothed.poses.back().pose, o.plan.path.poses.back().pose);
  const std::vector<std::size_t> cusps_in = o.plan.path.Cusps(), cusps_out = o.smoothed.Cusps();
  ASSERT_EQ(cusps_out.size(), cusps_in.size());
  for (std::size_t c = 0; c < cusps_in.size(); ++c) {
    EXPECT_EQ(o.smoothed.poses[cusps_out[c]].pose, o.plan.path.poses[cusps_in[c]].pose);
    EXPECT_EQ(o.smoothed.poses[cusps_out[c]].direction, o.plan.path.poses[cusps_in[c]].direction);
  }
  // The total cost decreases.
  EXPECT_LT(o.summary.final_cost.total(), o.summary.initial_cost.total());
}

// Prints the world's row of the "Measured effect" table in docs/smoother.md: points, minimum and
// mean clearance, largest interior |kappa|, the share of interior points within 1.05 kappa_max,
// and J, each before (the input resampled to the solver's spacing) -> after.
void PrintTableRow(const std::string& name, const Outcome& o) {
  const Field2D& clearance = o.plan.map->DistanceField();
  auto curvature = [&o](const Path& p, double* max_kappa, double* within_share) {
    const std::vector<double> k = DiscreteCurvature(p);
    int within = 0;
    *max_kappa = 0.0;
    for (std::size_t i = 1; i + 1 < k.size(); ++i) {
      *max_kappa = std::max(*max_kappa, k[i]);
      within += k[i] <= 1.05 * o.max_curvature;
    }
    *within_share = 100.0 * within / static_cast<double>(k.size() - 2);
  };
  const Stats a = ClearanceStats(o.resampled, clearance), b = ClearanceStats(o.smoothed, clearance);
  double ka, kb, wa, wb;
  curvature(o.resampled, &ka, &wa);
  curvature(o.smoothed, &kb, &wb);
  std::printf("| %s | %zu | %.3f → %.3f | %.3f → %.3f | %.3f → %.3f | %.0f %% → %.0f %% | %.4g → %.4g |\n",
              name.c_str(), o.smoothed.size(), a.min_clearance, b.min_clearance, a.mean_clearance,
              b.mean_clearance, ka, kb, wa, wb, o.summary.initial_cost.total(), o.summary.final_cost.total());
}

class SmootherScenario : public ::testing::TestWithParam<std::string> {};

testing::Scenario ByName(const std::string& name) {
  if (name == "wall_gap") return testing::WallGap();
  if (name == "narrow_gap") return testing::NarrowGap();
  if (name == "parallel_park") return testing::ParallelPark();
  return testing::UTurn();
}

TEST_P(SmootherScenario, KeepsTheGuaranteesOnHybridAStarPaths) {
  const Outcome o = SmoothScenario(ByName(GetParam()));
  ASSERT_TRUE(o.plan.ok) << o.plan.message;
  ExpectCommonProperties(o);
  PrintTableRow(GetParam(), o);
}

INSTANTIATE_TEST_SUITE_P(Worlds, SmootherScenario,
                         ::testing::Values("wall_gap", "narrow_gap", "parallel_park", "u_turn"));

// The paper's purpose: the path moves into free space where the gap is.
TEST(SmootherScenarioClearance, MeanClearanceIncreasesInTheGapWorlds) {
  for (const std::string name : {"wall_gap", "narrow_gap"}) {
    const Outcome o = SmoothScenario(ByName(name));
    ASSERT_TRUE(o.plan.ok) << o.plan.message;
    ASSERT_EQ(o.summary.status, SmootherStatus::kSmoothed) << name << ": " << o.summary.BriefReport();
    const Field2D& clearance = o.plan.map->DistanceField();
    // Against the resampled input, the same number of points along the same curve.
    EXPECT_GT(ClearanceStats(o.smoothed, clearance).mean_clearance,
              ClearanceStats(o.resampled, clearance).mean_clearance)
        << name;
  }
}

}  // namespace
}  // namespace rteb
