// Loads a ROS map (YAML + PGM), prints what it holds, checks the Hunter 2.0 footprint at a pose
// and writes the map back out.
//
//   load_map [MAP_YAML [X Y THETA]]
#include <cstdio>
#include <cstdlib>
#include <string>

#include <rteb/core.hpp>

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(RTEB_DATA_DIR) + "/maps/mrpb/track/map.yaml";
  rteb::Result<rteb::OccupancyGrid> map = rteb::LoadRosMap(path);
  if (!map) {
    std::fprintf(stderr, "%s\n", map.error().c_str());
    return 1;
  }
  const rteb::OccupancyGrid& grid = map.value();
  std::printf("%s: %d x %d cells at %.3f m, origin %.2f %.2f %.2f\n", path.c_str(), grid.width(), grid.height(),
              grid.resolution(), grid.origin().x(), grid.origin().y(), grid.origin().theta());
  std::printf("free %zu, occupied %zu, unknown %zu\n", grid.Count(rteb::CellState::kFree),
              grid.Count(rteb::CellState::kOccupied), grid.Count(rteb::CellState::kUnknown));

  const rteb::Pose2 pose = argc > 4 ? rteb::Pose2(std::atof(argv[2]), std::atof(argv[3]), std::atof(argv[4]))
                                    : rteb::Pose2(-6.202, 4.519, -1.577);  // MRPB track, test 1 start
  const bool hit = rteb::FootprintCollides(grid, rteb::Footprint::Hunter2(), pose);
  std::printf("Hunter 2.0 at (%.2f, %.2f, %.2f): %s\n", pose.x(), pose.y(), pose.theta(), hit ? "in collision" : "free");

  const rteb::Status saved = rteb::SaveRosMap(grid, "load_map_copy.yaml");
  std::printf("%s\n", saved ? "wrote load_map_copy.yaml + load_map_copy.pgm" : saved.message().c_str());
  return saved ? 0 : 1;
}
