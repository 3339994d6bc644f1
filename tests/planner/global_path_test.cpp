#include "rteb/planner/global_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

namespace rteb {
namespace {

TEST(RouteFollower, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(RouteFollower::Options().IsValid(&why)) << why;
  RouteFollower::Options bad;
  bad.spacing_m = 0.0;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("spacing_m"), std::string::npos);
}

TEST(RouteFollower, StraightSegmentsThroughTheWaypoints) {
  RouteFollower f;
  f.SetRoute({Pose2(10, 0, 0), Pose2(10, 10, kPi / 2)});
  const GlobalPath p = f.Update(Pose2(0, 0, 0));
  ASSERT_GE(p.size(), 200u);
  EXPECT_NEAR(p.front().x(), 0.0, 1e-12);
  EXPECT_NEAR(p.back().x(), 10.0, 1e-12);
  EXPECT_NEAR(p.back().y(), 10.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.back().theta(), kPi / 2);
  for (std::size_t i = 1; i < p.size(); ++i) EXPECT_LE(Distance(p[i - 1], p[i]), 0.1 + 1e-9);
  // The corner at (10, 0) is on the path: first leg heads east, second north.
  EXPECT_NEAR(p[10].theta(), 0.0, 1e-12);
  EXPECT_NEAR(p[150].theta(), kPi / 2, 1e-12);
}

TEST(RouteFollower, SkipsWaypointsWithinTheRadiusButNeverTheGoal) {
  RouteFollower f;
  f.SetRoute({Pose2(5, 0, 0), Pose2(10, 0, 0), Pose2(12, 0, 0)});
  f.Update(Pose2(0, 0, 0));
  EXPECT_EQ(f.next_waypoint(), 0u);
  f.Update(Pose2(3.5, 0.5, 0));  // 1.58 m from the first waypoint
  EXPECT_EQ(f.next_waypoint(), 1u);
  const GlobalPath p = f.Update(Pose2(11.0, 0.0, 0));
  EXPECT_EQ(f.next_waypoint(), 2u);  // the goal stays even though it is within 2 m
  EXPECT_NEAR(p.back().x(), 12.0, 1e-12);
  // Once skipped, a waypoint does not come back when the robot moves away again.
  f.Update(Pose2(0, 0, 0));
  EXPECT_EQ(f.next_waypoint(), 2u);
  RouteFollower empty;
  EXPECT_TRUE(empty.Update(Pose2()).empty());
}

// The global path of a route of waypoints, seen from `robot`.
GlobalPath RouteFrom(const Pose2& robot, std::vector<Pose2> waypoints) {
  RouteFollower f;
  EXPECT_TRUE(f.SetRoute(std::move(waypoints)));
  return f.Update(robot);
}

TEST(SelectLocalGoal, FarthestFreePoseInsideTheWindow) {
  OccupancyGrid map(100, 100, 0.1, Pose2(-5.0, -5.0, 0.0));  // 10 m window centred on the robot
  const GlobalPath path = RouteFrom(Pose2(0, 0, 0), {Pose2(20, 0, 0)});
  const Footprint fp = Footprint::Hunter2();
  const auto free_goal = SelectLocalGoal(path, map, fp, 1.0, 100.0);
  ASSERT_TRUE(free_goal);
  EXPECT_NEAR(free_goal->pose.x(), 4.0, 0.11);  // 1 m margin to the edge at x = 5
  EXPECT_NEAR(free_goal->length_m, free_goal->pose.x(), 1e-9);
  // An obstacle around x = 3.5 pulls the goal back in front of it.
  for (int y = 45; y < 55; ++y)
    for (int x = 82; x < 88; ++x) map.Set(x, y, CellState::kOccupied);
  const auto blocked = SelectLocalGoal(path, map, fp, 1.0, 100.0);
  ASSERT_TRUE(blocked);
  const double gx = blocked->pose.x();
  EXPECT_TRUE(gx < 3.2 - 0.815 || gx > 3.8 + 0.165) << gx;
  EXPECT_FALSE(FootprintCollides(map, fp, blocked->pose));
  // A length limit.
  const auto near = SelectLocalGoal(path, map, fp, 1.0, 1.0);
  ASSERT_TRUE(near);
  EXPECT_NEAR(near->pose.x(), 1.0, 0.11);
}

TEST(SelectLocalGoal, ASparsePathGivesAGoalAtTheWindowsEdge) {
  // Two poses 49 m apart: the goal is on the segment, not the robot's own pose.
  OccupancyGrid map(100, 100, 0.1);
  const GlobalPath path = {Pose2(1, 5, 0), Pose2(50, 5, 0)};
  const auto goal = SelectLocalGoal(path, map, Footprint::Hunter2(), 0.5, 1e9);
  ASSERT_TRUE(goal);
  EXPECT_GT(goal->pose.x(), 9.0);  // the body (0.82 m ahead of the axle) inside the 10 m map
  EXPECT_LE(goal->pose.x(), 9.5);  // the margin
  EXPECT_NEAR(goal->pose.y(), 5.0, 1e-12);
  EXPECT_NEAR(goal->length_m, goal->pose.x() - 1.0, 1e-9);
  // Headings between two poses are interpolated the short way round.
  const GlobalPath turning = {Pose2(1, 5, kPi - 0.1), Pose2(9, 5, -kPi + 0.1)};
  const auto middle = SelectLocalGoal(turning, map, 0.5, 0.0, 4.0, [](const Pose2&) { return true; });
  ASSERT_TRUE(middle);
  EXPECT_NEAR(middle->pose.x(), 5.0, 1e-9);
  EXPECT_NEAR(std::abs(middle->pose.theta()), kPi, 1e-9);
}

TEST(SelectLocalGoal, LengthIsCountedFromTheRobotsPlaceOnThePath) {
  OccupancyGrid map(200, 100, 0.1);
  const GlobalPath path = RouteFrom(Pose2(1, 5, 0), {Pose2(19, 5, 0)});
  const Eigen::Vector2d robot(10.0, 5.3);
  const double s = ProjectOntoPath(path, robot);
  EXPECT_NEAR(s, 9.0, 1e-9);
  const auto goal = SelectLocalGoal(path, map, 0.5, s, 3.0, [](const Pose2&) { return true; });
  ASSERT_TRUE(goal);
  EXPECT_NEAR(goal->pose.x(), 13.0, 0.11);  // 3 m ahead of the robot, not 3 m from the path's start
  // The projection takes the first of equally near points, and keeps to [min_s, max_s].
  const GlobalPath out_and_back = {Pose2(0, 0, 0), Pose2(10, 0, 0), Pose2(0, 0, kPi)};
  EXPECT_NEAR(ProjectOntoPath(out_and_back, Eigen::Vector2d(3, 1)), 3.0, 1e-9);
  EXPECT_NEAR(ProjectOntoPath(out_and_back, Eigen::Vector2d(3, 1), 10.0), 17.0, 1e-9);
  EXPECT_NEAR(ProjectOntoPath(out_and_back, Eigen::Vector2d(3, 1), 0.0, 2.0), 2.0, 1e-9);
  EXPECT_EQ(ProjectOntoPath({Pose2(4, 4, 0)}, Eigen::Vector2d(0, 0)), 0.0);
}

TEST(SelectLocalGoal, RobotWithinTheMarginOfAFixedMapStillFindsAGoal) {
  OccupancyGrid map(200, 200, 0.1);  // a fixed 20 m map, the robot 0.3 m from its west edge
  const GlobalPath path = RouteFrom(Pose2(0.3, 10, 0), {Pose2(15, 10, 0)});
  const Footprint fp = Footprint::Hunter2();
  const auto goal = SelectLocalGoal(path, map, fp, 0.5, 8.0);
  ASSERT_TRUE(goal);
  EXPECT_NEAR(goal->pose.x(), 8.3, 0.11);  // the length limit, not the edge
  // Leaving the window after entering it still ends the scan: a path out to x = 5 and back
  // off the map's west edge ends on the way back, inside the margin.
  const GlobalPath out_and_back = RouteFrom(Pose2(0.3, 10, 0), {Pose2(5, 10, 0), Pose2(-3, 10, kPi)});
  const auto last = SelectLocalGoal(out_and_back, map, fp, 0.5, 100.0);
  ASSERT_TRUE(last);
  EXPECT_GT(last->length_m, 4.7);  // after the turn at x = 5
  EXPECT_GE(last->pose.x(), 0.5);
  EXPECT_LT(last->pose.x(), 5.0);
  // A path that only runs along the edge band, or starts off the map, finds nothing.
  EXPECT_FALSE(SelectLocalGoal(RouteFrom(Pose2(0.3, 10, kPi / 2), {Pose2(0.3, 18, kPi / 2)}), map, fp, 0.5, 100.0));
  EXPECT_FALSE(SelectLocalGoal(RouteFrom(Pose2(-1.0, 10, 0), {Pose2(15, 10, 0)}), map, fp, 0.5, 100.0));
}

TEST(RouteFollower, RefusesNonFiniteWaypointsAndRoutesInAnotherFrame) {
  RouteFollower f;
  EXPECT_FALSE(f.SetRoute({Pose2(5, 0, 0), Pose2(std::nan(""), 0, 0)}));
  EXPECT_TRUE(f.route().empty());
  EXPECT_TRUE(f.Update(Pose2(0, 0, 0)).empty());
  ASSERT_TRUE(f.SetRoute({Pose2(5, 0, 0)}));
  EXPECT_TRUE(f.Update(Pose2(std::nan(""), 0, 0)).empty());
  ASSERT_TRUE(f.SetRoute({Pose2(5e6, 4e6, 0)}));  // UTM-sized coordinates: ~6e7 poses at 0.1 m
  EXPECT_TRUE(f.Update(Pose2(0, 0, 0)).empty());
  ASSERT_TRUE(f.SetRoute({Pose2(5, 0, 0)}));
  EXPECT_EQ(f.Update(Pose2(0, 0, 0)).size(), 51u);
}

}  // namespace
}  // namespace rteb
