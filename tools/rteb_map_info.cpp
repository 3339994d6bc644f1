// rteb_map_info: loads map files (ROS map_server YAML or Moving AI .map) and reports what they
// hold, including the MRPB start/goal poses of a `config.txt` beside the map and whether the
// Hunter 2.0 footprint is free there.
//
//   rteb_map_info MAP [MAP...]
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <rteb/core.hpp>

#include "scenario.hpp"

int main(int argc, char** argv) {
  const char* usage = "usage: rteb_map_info MAP.yaml|MAP.map [...] (Moving AI maps at 0.1 m a cell)\n";
  if (argc < 2) {
    std::fputs(usage, stderr);
    return 2;
  }
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(usage, stdout);
      return 0;
    }
    if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "rteb_map_info: unknown option '%s'\n%s", a.c_str(), usage);
      return 2;
    }
  }
  std::printf("rteb %s\n", rteb::kVersion);
  const rteb::Footprint body = rteb::Footprint::Hunter2();
  int failures = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string path = argv[i];
    rteb::Result<rteb::OccupancyGrid> map = rteb::LoadMap(path, rteb::sim::kMovingAiCellM);
    if (!map) {
      std::fprintf(stderr, "error: %s\n", map.error().c_str());
      ++failures;
      continue;
    }
    const rteb::OccupancyGrid& g = map.value();
    const double area = g.width() * g.height() * g.resolution() * g.resolution();
    std::printf("%s\n  %d x %d cells at %.3f m (%.1f m^2), origin (%.2f, %.2f, %.2f)\n", path.c_str(), g.width(),
                g.height(), g.resolution(), area, g.origin().x(), g.origin().y(), g.origin().theta());
    std::printf("  free %.1f %%, occupied %.1f %%, unknown %.1f %%\n", 100.0 * g.Count(rteb::CellState::kFree) / g.size(),
                100.0 * g.Count(rteb::CellState::kOccupied) / g.size(),
                100.0 * g.Count(rteb::CellState::kUnknown) / g.size());
    const std::string config = path.substr(0, path.find_last_of('/') + 1) + "config.txt";
    const auto read = rteb::sim::ReadMrpbConfig(config);
    if (!read && std::ifstream(config).good()) {  // a config.txt that is there but malformed
      std::fprintf(stderr, "error: %s\n", read.error().c_str());
      ++failures;
    }
    const std::vector<std::pair<rteb::Pose2, rteb::Pose2>> pairs =
        read ? read.value() : std::vector<std::pair<rteb::Pose2, rteb::Pose2>>();
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const bool s_hit = rteb::FootprintCollides(g, body, pairs[k].first);
      const bool g_hit = rteb::FootprintCollides(g, body, pairs[k].second);
      std::printf("  test %zu: start (%.2f, %.2f, %.2f) %s, goal (%.2f, %.2f, %.2f) %s, %.1f m apart\n", k + 1,
                  pairs[k].first.x(), pairs[k].first.y(), pairs[k].first.theta(), s_hit ? "BLOCKED" : "free",
                  pairs[k].second.x(), pairs[k].second.y(), pairs[k].second.theta(), g_hit ? "BLOCKED" : "free",
                  rteb::Distance(pairs[k].first, pairs[k].second));
    }
  }
  return failures == 0 ? 0 : 1;
}
