// Loads a map through the installed rteb and checks a few facts about it.
#include <cstdio>

#include <rteb/rteb.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: rteb_consumer MAP_YAML\n");
    return 2;
  }
  rteb::Result<rteb::OccupancyGrid> map = rteb::LoadRosMap(argv[1]);
  if (!map) {
    std::fprintf(stderr, "%s\n", map.error().c_str());
    return 1;
  }
  const rteb::OccupancyGrid& grid = map.value();
  const rteb::AckermannModel model = rteb::AckermannModel::Hunter2();
  std::printf("rteb %s: %d x %d cells, %zu occupied; hunter2 rho_min %.3f m\n", rteb::kVersion, grid.width(),
              grid.height(), grid.Count(rteb::CellState::kOccupied), model.MinTurningRadius());
  return grid.width() > 0 && grid.Count(rteb::CellState::kOccupied) > 0 ? 0 : 1;
}
