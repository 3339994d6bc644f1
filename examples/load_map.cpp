// Loads a map — ROS (YAML + PGM) or Moving AI (.map) — prints what it holds, checks the
// Hunter 2.0 footprint at a pose, writes the map back out in the ROS format and draws it, with
// the body at that pose, as an SVG picture.
//
//   load_map [MAP_YAML_OR_DOT_MAP [X Y THETA]]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <rteb/core.hpp>

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(RTEB_DATA_DIR) + "/maps/mrpb/track/map.yaml";
  // Either format by the file's name; Moving AI maps carry no resolution: 0.1 m cells here.
  rteb::Result<rteb::OccupancyGrid> map = rteb::LoadMap(path, 0.1);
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
  const rteb::Footprint body = rteb::Footprint::Hunter2();
  const bool hit = rteb::FootprintCollides(grid, body, pose);
  std::printf("Hunter 2.0 at (%.2f, %.2f, %.2f): %s\n", pose.x(), pose.y(), pose.theta(), hit ? "in collision" : "free");

  const rteb::Status saved = rteb::SaveRosMap(grid, "load_map_copy.yaml");
  std::printf("%s\n", saved ? "wrote load_map_copy.yaml + load_map_copy.pgm" : saved.message().c_str());

  // The picture: occupied cells dark, unknown grey, the body red where it collides.
  const double w = grid.width() * grid.resolution(), h = grid.height() * grid.resolution();
  rteb::SvgWriter svg(grid.origin().x(), grid.origin().y(), w, h, std::max(2.0, 800.0 / std::max(w, h)));
  svg.Cells(grid, rteb::CellState::kUnknown, "#b0b0b0");
  svg.Cells(grid, rteb::CellState::kOccupied, "#303030");
  svg.Body(body, pose, hit ? "#d62728" : "#1f77b4", 2.0);
  svg.Text(pose.position(), hit ? "in collision" : "free");
  const bool drawn = svg.Save("load_map.svg");
  std::printf("%s\n", drawn ? "wrote load_map.svg" : "could not write load_map.svg");
  return saved && drawn ? 0 : 1;
}
