#pragma once

// Scenario worlds shared by the tests and benchmarks of hybrid A*, the smoother, the band and
// the planner (issue 4): each world is an occupancy grid with a start pose, a goal pose and a
// vehicle. Header-only and self-contained (rteb::core only).
//
// Conventions: metres and radians; poses are rear-axle poses in the grid's frame "map"; the
// grids' origin is (0, 0, 0); cells are 0.1 m unless stated. The 20 m worlds are solvable by both
// Hunter2Vehicle() and SmallRobot() (sizes that depend on the vehicle are derived from it).

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "rteb/core/ackermann_model.hpp"
#include "rteb/core/angle.hpp"
#include "rteb/core/footprint.hpp"
#include "rteb/core/occupancy_grid.hpp"
#include "rteb/core/pose2.hpp"

namespace rteb {
namespace testing {

/// A vehicle: kinematic limits and body.
struct Vehicle {
  std::string name;
  AckermannModel model;
  Footprint footprint;
};

/// The paper's AgileX Hunter 2.0 (APPROXIMATE preset: wheelbase 0.65 m, steering 0.37 rad so
/// rho_min ~ 1.7 m, body 0.98 m x 0.75 m).
inline Vehicle Hunter2Vehicle() { return {"hunter2", AckermannModel::Hunter2(), Footprint::Hunter2()}; }

/// A second, small robot: wheelbase 0.4 m, steering limit 0.5 rad (rho_min ~ 0.73 m), body
/// 0.6 m x 0.4 m with 0.1 m behind the rear axle.
inline Vehicle SmallRobot() {
  Vehicle v;
  v.name = "small";
  v.model.wheelbase_m = 0.4;
  v.model.max_steering_rad = 0.5;
  v.model.max_speed_mps = 1.0;
  v.model.max_reverse_speed_mps = 0.5;
  v.footprint = Footprint{0.5, 0.1, 0.4};
  return v;
}

/// The car of the 50 m worlds: wheelbase 2.0 m, steering limit 15 degrees (rho_min ~ 7.46 m),
/// body 4.0 m x 2.0 m with the rear axle 1.0 m from the rear bumper.
inline Vehicle LargeCar() {
  Vehicle v;
  v.name = "car";
  v.model.wheelbase_m = 2.0;
  v.model.max_steering_rad = 15.0 * kPi / 180.0;
  v.model.max_speed_mps = 3.0;
  v.model.max_reverse_speed_mps = 1.5;
  v.footprint = Footprint{3.0, 1.0, 2.0};
  return v;
}

/// A planning problem.
struct Scenario {
  std::string name;
  OccupancyGrid grid;
  Pose2 start;
  Pose2 goal;
  Vehicle vehicle;
};

/// Occupies every cell whose centre lies in [x0_m, x1_m) x [y0_m, y1_m) (clipped to the grid).
inline void FillRect(OccupancyGrid* grid, double x0_m, double y0_m, double x1_m, double y1_m,
                     CellState state = CellState::kOccupied) {
  const double r = grid->resolution();
  const int i0 = std::max(0, static_cast<int>(std::ceil(x0_m / r - 0.5)));
  const int i1 = std::min(grid->width(), static_cast<int>(std::ceil(x1_m / r - 0.5)));
  const int j0 = std::max(0, static_cast<int>(std::ceil(y0_m / r - 0.5)));
  const int j1 = std::min(grid->height(), static_cast<int>(std::ceil(y1_m / r - 0.5)));
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) grid->Set(i, j, state);
}

/// An empty square map of `size_m` metres at `resolution_m`.
inline OccupancyGrid EmptyGrid(double size_m, double resolution_m = 0.1) {
  const int n = static_cast<int>(std::lround(size_m / resolution_m));
  return OccupancyGrid(n, n, resolution_m);
}

/// `open`: 20 m x 20 m, empty; the goal is 12 m ahead and 6 m to the left, turned by 90 degrees.
inline Scenario Open(const Vehicle& v = Hunter2Vehicle()) {
  return {"open", EmptyGrid(20.0), Pose2(3.0, 5.0, 0.0), Pose2(15.0, 11.0, kPi / 2.0), v};
}

/// A wall across the straight line from start (3, 10, 0) to goal (17, 10, 0), 0.4 m thick at
/// x = 10 m, with one opening of `opening_m` for y in [12.5, 12.5 + opening_m) — off the line.
inline Scenario WallWithOpening(const std::string& name, double opening_m, const Vehicle& v) {
  Scenario s{name, EmptyGrid(20.0), Pose2(3.0, 10.0, 0.0), Pose2(17.0, 10.0, 0.0), v};
  FillRect(&s.grid, 9.8, 0.0, 10.2, 12.5);
  FillRect(&s.grid, 9.8, 12.5 + opening_m, 10.2, 20.0);
  return s;
}

/// `wall_gap`: a wall with a 2.5 m opening off the straight line.
inline Scenario WallGap(const Vehicle& v = Hunter2Vehicle()) { return WallWithOpening("wall_gap", 2.5, v); }

/// `narrow_gap`: the same wall with a 1.5 m opening (0.375 m to spare on each side of the
/// 0.75 m-wide Hunter 2.0).
inline Scenario NarrowGap(const Vehicle& v = Hunter2Vehicle()) { return WallWithOpening("narrow_gap", 1.5, v); }

/// `parallel_park`: a kerb (y < 4 m) with two parked boxes on it, each the vehicle's length +
/// 0.4 m long and its width + 0.5 m deep (the goal, centred in the lane, keeps 0.25 m from the kerb); the slot between them is 2.5 vehicle lengths long. The
/// goal is centred in the slot, heading 0 (+x); the start has the same heading, `lateral_m`
/// (the paper's lateral displacement, 2.0 to 4.0 m) further from the kerb, level with the front
/// of the front box — so the natural manoeuvre reverses into the slot. A wall 2 m beyond the
/// start bounds the road.
inline Scenario ParallelPark(double lateral_m = 2.0, const Vehicle& v = Hunter2Vehicle()) {
  if (!(lateral_m >= 0.5 && lateral_m <= 6.0))
    throw std::invalid_argument("ParallelPark: lateral_m must be in [0.5, 6] m");
  Scenario s{"parallel_park", EmptyGrid(20.0), Pose2(), Pose2(), v};
  const Footprint& f = v.footprint;
  const double box_len = f.length() + 0.4, box_depth = f.width_m + 0.5, slot = 2.5 * f.length();
  const double kerb = 4.0, rear_box_x = 6.0;
  FillRect(&s.grid, 0.0, 0.0, 20.0, kerb);
  FillRect(&s.grid, rear_box_x, kerb, rear_box_x + box_len, kerb + box_depth);
  const double front_box_x = rear_box_x + box_len + slot;
  FillRect(&s.grid, front_box_x, kerb, front_box_x + box_len, kerb + box_depth);
  const double lane_y = kerb + box_depth / 2.0;
  const double slot_centre = rear_box_x + box_len + slot / 2.0;
  // Rear-axle x that centres the body in the slot.
  s.goal = Pose2(slot_centre - (f.front_m - f.rear_m) / 2.0, lane_y, 0.0);
  s.start = Pose2(front_box_x + box_len + f.rear_m, lane_y + lateral_m, 0.0);
  FillRect(&s.grid, 0.0, s.start.y() + 2.0 + f.width_m / 2.0, 20.0, 20.0);
  return s;
}

/// `u_turn`: a dead-end corridor along +x (x in [8, 18] m, 1.25 m wider than the vehicle, too
/// narrow to turn in); the start is 3 m from its end facing it, the goal is outside in the open
/// part of the map (x < 8 m) facing the other way. Leaving needs reversing.
inline Scenario UTurn(const Vehicle& v = Hunter2Vehicle()) {
  Scenario s{"u_turn", EmptyGrid(20.0), Pose2(15.0, 10.0, 0.0), Pose2(4.0, 10.0, kPi), v};
  const double half = (v.footprint.width_m + 1.25) / 2.0;
  FillRect(&s.grid, 8.0, 0.0, 20.0, 10.0 - half);
  FillRect(&s.grid, 8.0, 10.0 + half, 20.0, 20.0);
  FillRect(&s.grid, 18.0, 0.0, 20.0, 20.0);
  return s;
}

/// `open50`: 50 m x 50 m at 0.1 m, empty; start (5, 5, 0), goal (45, 10, pi); LargeCar().
inline Scenario Open50() {
  return {"open50", EmptyGrid(50.0), Pose2(5.0, 5.0, 0.0), Pose2(45.0, 10.0, kPi), LargeCar()};
}

/// `wall50`: open50 plus a wall over x in [24.5, 25.5) m and the full height except an opening
/// for y in (40, 46) m.
inline Scenario Wall50() {
  Scenario s = Open50();
  s.name = "wall50";
  FillRect(&s.grid, 24.5, 0.0, 25.5, 40.0);
  FillRect(&s.grid, 24.5, 46.0, 25.5, 50.0);
  return s;
}

/// The names of the five 20 m worlds, in the order.
inline std::vector<std::string> TwentyMetreScenarioNames() {
  return {"open", "wall_gap", "narrow_gap", "parallel_park", "u_turn"};
}

/// A scenario by name: one of TwentyMetreScenarioNames() (built for `v`; parallel_park with a
/// 2.0 m lateral displacement), "open50" or "wall50" (always LargeCar()). Throws
/// std::invalid_argument for other names.
inline Scenario ScenarioByName(const std::string& name, const Vehicle& v = Hunter2Vehicle()) {
  if (name == "open") return Open(v);
  if (name == "wall_gap") return WallGap(v);
  if (name == "narrow_gap") return NarrowGap(v);
  if (name == "parallel_park") return ParallelPark(2.0, v);
  if (name == "u_turn") return UTurn(v);
  if (name == "open50") return Open50();
  if (name == "wall50") return Wall50();
  throw std::invalid_argument("ScenarioByName: unknown scenario '" + name + "'");
}

}  // namespace testing
}  // namespace rteb
