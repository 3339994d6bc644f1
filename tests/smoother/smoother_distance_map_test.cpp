// rteb::Smoother on rteb::DistanceMap's interpolated fields (d_obs and F_v computed from the
// grid, as in the planner), on the corridor of the analytic tests.

#include <algorithm>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "analytic_worlds.hpp"
#include "rteb/smoother/smoother.hpp"
#include "rteb/voronoi/distance_map.hpp"

namespace rteb {
namespace {

using smoother_testing::CorridorWorld;
using smoother_testing::PathThrough;
using smoother_testing::ZigZag;

TEST(SmootherOnDistanceMap, ZigZagInCorridorGetsClearerAndSmoother) {
  CorridorWorld world;
  DistanceMap map;
  ASSERT_TRUE(map.Build(world.grid).ok());
  const Field2D& clearance = map.DistanceField();
  const Path input = PathThrough(ZigZag(2.0, 18.0, 0.25, 3.0, 0.5, 4.0), Direction::kForward);
  Smoother::Options options;
  options.max_solver_time_s = 10.0;  // never reached, even in sanitizer builds
  options.resample_spacing_m = 0.0;  // compare point by point
  const Smoother smoother(options, AckermannModel::Hunter2(), Footprint::Hunter2());
  Smoother::Summary summary;
  const Path out = smoother.Smooth(input, map.VoronoiField(), clearance, world.grid, &summary);
  ASSERT_EQ(summary.status, SmootherStatus::kSmoothed) << summary.BriefReport();

  double min_in = std::numeric_limits<double>::infinity(), min_out = min_in, mean_in = 0.0, mean_out = 0.0;
  for (std::size_t i = 0; i < input.size(); ++i) {
    const double a = clearance(input.poses[i].pose.x(), input.poses[i].pose.y());
    const double b = clearance(out.poses[i].pose.x(), out.poses[i].pose.y());
    min_in = std::min(min_in, a);
    min_out = std::min(min_out, b);
    mean_in += a / static_cast<double>(input.size());
    mean_out += b / static_cast<double>(input.size());
  }
  EXPECT_GE(min_out, min_in);
  EXPECT_GT(mean_out, mean_in + 0.03);  // the input averages 1.78 m of the 2.0 m possible
  const std::vector<double> k = DiscreteCurvature(out);
  int within = 0;
  for (std::size_t i = 1; i + 1 < k.size(); ++i) within += k[i] <= 1.05 * smoother.max_curvature();
  EXPECT_GE(within, static_cast<int>(0.98 * static_cast<double>(k.size() - 2)));
  EXPECT_LT(summary.final_cost.total(), summary.initial_cost.total());
}

}  // namespace
}  // namespace rteb
