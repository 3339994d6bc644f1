// Loads a ROS map (an MRPB map by default), builds the distance map and writes three PGM images:
// d_obs (white = far), the Voronoi diagram (black obstacles, white diagram, grey free space) and
// the Voronoi field F_v (white = 1).
//   voronoi_images [map.yaml] [output_prefix]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "rteb/core/map_io.hpp"
#include "rteb/voronoi/distance_map.hpp"

namespace {

// Writes a binary PGM, top image row = highest grid row (as ROS map images are stored).
bool WritePgm(const std::string& path, int width, int height, const std::function<unsigned char(int, int)>& pixel) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return false;
  out << "P5\n" << width << " " << height << "\n255\n";
  std::vector<unsigned char> row(static_cast<std::size_t>(width));
  for (int y = height - 1; y >= 0; --y) {
    for (int x = 0; x < width; ++x) row[static_cast<std::size_t>(x)] = pixel(x, y);
    out.write(reinterpret_cast<const char*>(row.data()), static_cast<std::streamsize>(row.size()));
  }
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string yaml = argc > 1 ? argv[1] : std::string(RTEB_DATA_DIR) + "/maps/mrpb/office02/map.yaml";
  const std::string prefix = argc > 2 ? argv[2] : "voronoi";
  const rteb::Result<rteb::OccupancyGrid> grid = rteb::LoadRosMap(yaml);
  if (!grid) {
    std::fprintf(stderr, "cannot load %s: %s\n", yaml.c_str(), grid.error().c_str());
    return 1;
  }
  rteb::DistanceMap::Options options;
  options.outside = rteb::OutsideMapPolicy::kWall;
  options.prune_spurs = true;
  rteb::DistanceMap map(options);
  const rteb::Status st = map.Build(grid.value());
  if (!st.ok()) {
    std::fprintf(stderr, "build failed: %s\n", st.message().c_str());
    return 1;
  }
  const int w = map.width(), h = map.height();
  const double d_scale = 3.0;  // metres mapped to white
  const bool ok =
      WritePgm(prefix + "_dobs.pgm", w, h,
               [&](int x, int y) {
                 const double d = std::min(map.ObstacleDistance(x, y), d_scale);
                 return static_cast<unsigned char>(std::lround(255.0 * d / d_scale));
               }) &&
      WritePgm(prefix + "_diagram.pgm", w, h,
               [&](int x, int y) {
                 if (map.ObstacleDistance(x, y) == 0.0) return static_cast<unsigned char>(0);
                 return static_cast<unsigned char>(map.IsVoronoi(x, y) ? 255 : 160);
               }) &&
      WritePgm(prefix + "_field.pgm", w, h, [&](int x, int y) {
        return static_cast<unsigned char>(std::lround(255.0 * std::clamp(map.FieldValue(x, y), 0.0, 1.0)));
      });
  if (!ok) {
    std::fprintf(stderr, "cannot write the images %s_*.pgm\n", prefix.c_str());
    return 1;
  }
  long voronoi_cells = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) voronoi_cells += map.IsVoronoi(x, y);
  std::printf("%s: %d x %d cells at %.3f m, %ld Voronoi cells; wrote %s_dobs.pgm, %s_diagram.pgm, %s_field.pgm\n",
              yaml.c_str(), w, h, map.resolution(), voronoi_cells, prefix.c_str(), prefix.c_str(), prefix.c_str());
  return 0;
}
