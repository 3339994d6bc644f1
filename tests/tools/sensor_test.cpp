#include "sensor.hpp"

#include <gtest/gtest.h>

namespace rteb::sim {
namespace {

TEST(RangeSensor, RevealsWithinRangeAndRespectsOcclusion) {
  OccupancyGrid truth(200, 200, 0.1);
  // A wall at x = 12 m, 2 m tall, and a box hidden behind it at x = 13 m.
  for (int y = 90; y < 110; ++y) truth.Set(120, y, CellState::kOccupied);
  for (int y = 98; y < 102; ++y) truth.Set(130, y, CellState::kOccupied);
  // An obstacle out of range.
  truth.Set(195, 100, CellState::kOccupied);
  OccupancyGrid known(200, 200, 0.1, Pose2(), CellState::kUnknown);
  RangeSensor sensor(RangeSensor::Options{});
  const int revealed = sensor.Observe(truth, {5.05, 10.05}, &known);
  EXPECT_GT(revealed, 10);
  for (int y = 92; y < 108; ++y) EXPECT_EQ(known.At(120, y), CellState::kOccupied) << y;
  for (int y = 98; y < 102; ++y) EXPECT_EQ(known.At(130, y), CellState::kUnknown);  // occluded
  EXPECT_EQ(known.At(195, 100), CellState::kUnknown);                                 // beyond 8 m
  EXPECT_EQ(known.At(100, 100), CellState::kFree);
  EXPECT_EQ(known.At(50, 150), CellState::kFree);     // 5 m away: in range
  EXPECT_EQ(known.At(50, 190), CellState::kUnknown);  // 9 m away: out of range
  // Nothing revealed is wrong.
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x)
      if (known.At(x, y) != CellState::kUnknown) {
        EXPECT_EQ(known.At(x, y), truth.At(x, y));
      }
  // Observing again reveals no new obstacle.
  EXPECT_EQ(sensor.Observe(truth, {5.05, 10.05}, &known), 0);
}

TEST(ExtractWindow, CopiesCellsAroundTheCentre) {
  OccupancyGrid map(100, 100, 0.1, Pose2(-5.0, -5.0, 0.0));
  map.Set(50, 50, CellState::kOccupied);
  const OccupancyGrid w = ExtractWindow(map, {0.05, 0.05}, 2.0);
  EXPECT_EQ(w.width(), 20);
  const CellIndex c = w.WorldToCell({0.05, 0.05});
  EXPECT_EQ(w.At(c), CellState::kOccupied);
  EXPECT_EQ(w.Count(CellState::kOccupied), 1u);
  const OccupancyGrid edge = ExtractWindow(map, {-4.95, -4.95}, 2.0);
  EXPECT_EQ(edge.At(0, 0), CellState::kUnknown);  // outside the map
}

}  // namespace
}  // namespace rteb::sim
