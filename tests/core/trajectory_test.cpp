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
