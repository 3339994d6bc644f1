#pragma once

// Seeded scenario maps shared by the rteb::voronoi tests and benchmarks.

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "rteb/core/occupancy_grid.hpp"

namespace rteb {
namespace voronoi_scenarios {

/// Appends the ring of cells just outside `g` (x = -1 and width, y = -1 and height, corners
/// included): the sites of the wall that OutsideMapPolicy::kWall puts round the map.
inline void AppendWallRing(const OccupancyGrid& g, std::vector<CellIndex>* sites) {
  for (int x = -1; x <= g.width(); ++x) {
    sites->push_back({x, -1});
    sites->push_back({x, g.height()});
  }
  for (int y = 0; y < g.height(); ++y) {
    sites->push_back({-1, y});
    sites->push_back({g.width(), y});
  }
}

/// A side x side grid (resolution_m cells, origin `origin`) with random axis-aligned rectangular
/// blocks of min_block..max_block cells a side, added until at least `fraction` of the cells are
/// occupied. Deterministic for a given seed.
inline OccupancyGrid RandomBlocks(int side, double fraction, std::uint32_t seed, int min_block = 2,
                                  int max_block = 10, double resolution_m = 0.1, const Pose2& origin = Pose2()) {
  OccupancyGrid grid(side, side, resolution_m, origin);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> size(min_block, max_block);
  std::uniform_int_distribution<int> pos(0, side - 1);
  const auto target = static_cast<std::size_t>(fraction * static_cast<double>(grid.size()));
  std::size_t occupied = 0;
  auto& cells = grid.mutable_cells();
  while (occupied < target) {
    const int w = size(rng), h = size(rng), x0 = pos(rng), y0 = pos(rng);
    for (int y = y0; y < std::min(side, y0 + h); ++y) {
      for (int x = x0; x < std::min(side, x0 + w); ++x) {
        CellState& c = cells[grid.Index(x, y)];
        if (c != CellState::kOccupied) {
          c = CellState::kOccupied;
          ++occupied;
        }
      }
    }
  }
  return grid;
}

/// Random isolated cells (occupied with probability p_occupied, unknown with p_unknown).
inline OccupancyGrid RandomCells(int width, int height, double p_occupied, double p_unknown, std::uint32_t seed,
                                 double resolution_m = 0.1, const Pose2& origin = Pose2()) {
  OccupancyGrid grid(width, height, resolution_m, origin);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (auto& c : grid.mutable_cells()) {
    const double r = u(rng);
    c = r < p_occupied ? CellState::kOccupied : (r < p_occupied + p_unknown ? CellState::kUnknown : CellState::kFree);
  }
  return grid;
}

}  // namespace voronoi_scenarios
}  // namespace rteb
