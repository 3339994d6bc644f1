#include "rteb/core/trajectory.hpp"

#include <gtest/gtest.h>

namespace rteb {
namespace {

TEST(Trajectory, DurationAndLength) {
  Trajectory t;
  EXPECT_EQ(t.Duration(), 0.0);
  EXPECT_EQ(t.Length(), 0.0);
  t.points.push_back({Pose2(0, 0, 0), 0.0, 1.0, 0.0});
  t.points.push_back({Pose2(3, 4, 0), 2.5, 1.0, 0.0});
  t.points.push_back({Pose2(3, 5, 0), 3.0, 1.0, 0.0});
  EXPECT_DOUBLE_EQ(t.Duration(), 3.0);
  EXPECT_DOUBLE_EQ(t.Length(), 6.0);
  EXPECT_EQ(t.size(), 3u);
}

}  // namespace
}  // namespace rteb

#include "rteb/core/path.hpp"

namespace rteb {
namespace {

TEST(Path, LengthAndCusps) {
  Path p;
  EXPECT_TRUE(p.Cusps().empty());
  p.poses = {{Pose2(0, 0, 0), Direction::kForward},
             {Pose2(1, 0, 0), Direction::kForward},
             {Pose2(2, 0, 0), Direction::kReverse},
             {Pose2(1, 0, 0), Direction::kReverse},
             {Pose2(0, 0, 0), Direction::kForward},
             {Pose2(0, 1, 0), Direction::kForward}};
  EXPECT_DOUBLE_EQ(p.Length(), 5.0);
  const auto cusps = p.Cusps();
  ASSERT_EQ(cusps.size(), 2u);
  EXPECT_EQ(cusps[0], 2u);
  EXPECT_EQ(cusps[1], 4u);
}

}  // namespace
}  // namespace rteb
