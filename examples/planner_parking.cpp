// Drives a Hunter 2.0 into a parallel-parking slot with rteb::Planner in closed loop (a
// kinematic bicycle model stands in for the robot) and writes an SVG of the map, the driven
// path, the bands and where the recovery ran.
//
//   planner_parking [lateral_displacement_m = 2.5] [output.svg = planner_parking.svg]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <rteb/rteb.hpp>

namespace {

void FillBox(rteb::OccupancyGrid* grid, double x0, double y0, double x1, double y1) {
  for (int j = 0; j < grid->height(); ++j)
    for (int i = 0; i < grid->width(); ++i) {
      const Eigen::Vector2d c = grid->CellCenter(i, j);
      if (c.x() >= x0 && c.x() < x1 && c.y() >= y0 && c.y() < y1) grid->Set(i, j, rteb::CellState::kOccupied);
    }
}

}  // namespace

int main(int argc, char** argv) {
  const double lateral = argc > 1 ? std::atof(argv[1]) : 2.5;
  const std::string out = argc > 2 ? argv[2] : "planner_parking.svg";
  if (!(lateral >= 1.0 && lateral <= 5.0)) {
    std::fprintf(stderr, "lateral displacement must be in [1, 5] m\n");
    return 2;
  }

  // A kerb, two parked boxes and a 4 m slot; the goal is in the slot facing +x.
  rteb::OccupancyGrid map(200, 100, 0.1);
  FillBox(&map, 0.0, 0.0, 20.0, 0.5);
  FillBox(&map, 9.0, 0.7, 11.0, 1.7);
  FillBox(&map, 15.0, 0.7, 17.0, 1.7);
  const rteb::Pose2 goal(12.675, 1.2, 0.0);
  rteb::RobotState state;
  state.pose = rteb::Pose2(goal.x() - 5.0, goal.y() + lateral, 0.0);

  // Parking: back into the slot from an intermediate pose ahead of it, and allow the band close
  // to the parked boxes.
  rteb::PlannerOptions options;
  options.goal_aligner.approach_in_reverse = true;
  options.teb.min_obstacle_dist_m = 0.1;
  options.teb.inflation_dist_m = 0.2;
  rteb::Planner planner(options);
  const rteb::GlobalPath path = {state.pose, goal};

  std::vector<Eigen::Vector2d> driven = {state.pose.position()}, recoveries;
  std::vector<rteb::Trajectory> bands;
  const double dt = 0.1, L = options.vehicle.wheelbase_m;
  rteb::PlanResult result;
  int cycle = 0;
  for (; cycle < 1200; ++cycle) {
    result = planner.Plan(state, path, map);
    if (result.status == rteb::PlanStatus::kGoalReached) break;
    if (result.diagnostics.recovery_ran) recoveries.push_back(state.pose.position());
    if (cycle % 20 == 0) bands.push_back(result.trajectory);
    // The robot: integrate the command (ideal actuators) for one cycle.
    const double v = result.command.stop ? 0.0 : result.command.speed_mps;
    const double w = v * std::tan(result.command.steering_rad) / L;
    const double th = state.pose.theta() + 0.5 * w * dt;
    state.pose = rteb::Pose2(state.pose.x() + v * std::cos(th) * dt, state.pose.y() + v * std::sin(th) * dt,
                             state.pose.theta() + w * dt);
    state.v_mps = v;
    state.omega_radps = w;
    driven.push_back(state.pose.position());
  }
  std::printf("%s after %.1f s: position error %.3f m, heading error %.3f rad, %zu recovery cycles\n",
              rteb::ToString(result.status), cycle * dt, rteb::Distance(state.pose, goal),
              std::abs(rteb::AngleDiff(state.pose.theta(), goal.theta())), recoveries.size());

  rteb::SvgWriter svg(0.0, 0.0, 20.0, 10.0, 60.0);
  svg.Cells(map, rteb::CellState::kOccupied, "#444");
  for (const rteb::Trajectory& band : bands) {
    std::vector<Eigen::Vector2d> pts;
    for (const auto& p : band.points) pts.push_back(p.pose.position());
    svg.Polyline(pts, "#2ca02c", 1.0, 0.6);
  }
  svg.Polyline(driven, "#1f5fd0", 3.0);
  for (const auto& p : recoveries) svg.Circle(p, 0.08, "#d62728");
  svg.Body(options.footprint, goal, "#e0a000", 2.0);
  svg.Body(options.footprint, state.pose, "#1f5fd0", 2.0);
  svg.Text({0.3, 9.5}, result.BriefReport(), 14);
  if (!svg.Save(out)) return 1;
  std::printf("wrote %s\n", out.c_str());
  return result.status == rteb::PlanStatus::kGoalReached ? 0 : 1;
}
