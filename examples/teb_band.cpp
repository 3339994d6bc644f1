// Optimise a timed elastic band past a round obstacle, follow it for a few control cycles with
// warm starts, and print each cycle's summary and Ackermann command.
//
//   teb_band
#include <cmath>
#include <cstdio>

#include "rteb/core/occupancy_grid.hpp"
#include "rteb/teb/teb_optimizer.hpp"
#include "rteb/voronoi/distance_map.hpp"

int main() {
  // A 20 m x 10 m map at 0.1 m with one round obstacle of radius 0.6 m at (8, 0.3).
  rteb::OccupancyGrid grid(200, 100, 0.1, rteb::Pose2(-2.0, -5.0, 0.0));
  for (int y = 0; y < grid.height(); ++y)
    for (int x = 0; x < grid.width(); ++x)
      if ((grid.CellCenter(x, y) - Eigen::Vector2d(8.0, 0.3)).norm() <= 0.6) grid.Set(x, y, rteb::CellState::kOccupied);
  rteb::DistanceMap map;
  if (!map.Build(grid).ok()) return 1;

  rteb::TebOptimizer optimizer;  // TEB reference defaults, Hunter 2.0 vehicle
  rteb::TebRequest request;
  request.start = rteb::Pose2(0.0, 0.0, 0.0);
  request.goal = rteb::Pose2(15.0, 0.0, 0.0);
  request.clearance = &map.DistanceField();
  request.grid = &grid;

  constexpr double kControlPeriodS = 0.1;
  for (int cycle = 0; cycle < 5; ++cycle) {
    const rteb::TebSummary summary = optimizer.Optimize(request);
    std::printf("cycle %d: %s\n", cycle, summary.BriefReport().c_str());
    const rteb::TebCommand cmd = optimizer.Command();
    if (cmd.stop) {
      std::printf("  stop: %s\n", cmd.why.c_str());
      return 0;
    }
    std::printf("  command: v = %.3f m/s, steering = %.3f rad\n", cmd.speed_mps, cmd.steering_rad);
    // Pretend the robot followed the band's first segment for one control period.
    const rteb::TimedElasticBand& band = optimizer.band();
    const double t = std::min(1.0, kControlPeriodS / band.dt(0));
    request.start = rteb::InterpolatePose(band.pose(0), band.pose(1), t);
    request.start_v_mps = band.SegmentSpeed(0);
    request.start_omega_radps = band.SegmentAngularSpeed(0);
  }
  const rteb::Trajectory trajectory = optimizer.band().ToTrajectory();
  std::printf("final band: %zu poses, %.2f s, %.2f m\n", trajectory.size(), trajectory.Duration(), trajectory.Length());
  return 0;
}
