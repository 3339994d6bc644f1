// Plans a parallel-parking manoeuvre with rteb's hybrid A* (the paper's primitives, cost and
// heuristic), smooths it over the Voronoi field, and writes an SVG picture of the map, the
// search tree, the raw path and the smoothed one.
//
//   parallel_parking [lateral_displacement_m = 3.0] [output.svg = parallel_parking.svg] [--no-tree]
//
// The world: a kerb with two parked boxes and a slot between them; the Hunter 2.0 starts beside
// the front box, `lateral_displacement_m` away from the slot's centre line, and must end in the
// slot facing the same way. Forward motion is drawn blue, reverse motion red, the search tree
// grey, and the vehicle's footprint every metre.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "rteb/core/ackermann_model.hpp"
#include "rteb/core/footprint.hpp"
#include "rteb/core/occupancy_grid.hpp"
#include "rteb/core/svg_writer.hpp"
#include "rteb/hybrid_astar/hybrid_astar.hpp"
#include "rteb/smoother/smoother.hpp"
#include "rteb/voronoi/distance_map.hpp"

namespace {

void Fill(rteb::OccupancyGrid* grid, double x0, double y0, double x1, double y1) {
  const double r = grid->resolution();
  for (int j = 0; j < grid->height(); ++j)
    for (int i = 0; i < grid->width(); ++i) {
      const double cx = (i + 0.5) * r, cy = (j + 0.5) * r;
      if (cx >= x0 && cx < x1 && cy >= y0 && cy < y1) grid->Set(i, j, rteb::CellState::kOccupied);
    }
}

}  // namespace

int main(int argc, char** argv) {
  double lateral = 3.0;
  std::string out = "parallel_parking.svg";
  bool tree = true;
  int positional = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--no-tree") {
      tree = false;
    } else if (positional == 0) {
      lateral = std::atof(a.c_str());
      ++positional;
    } else {
      out = a;
      ++positional;
    }
  }
  if (!(lateral >= 0.5 && lateral <= 6.0)) {
    std::cerr << "lateral displacement must be in [0.5, 6] m\n";
    return 2;
  }

  // The world (metres, map frame; 0.1 m cells).
  const rteb::AckermannModel model = rteb::AckermannModel::Hunter2();
  const rteb::Footprint body = rteb::Footprint::Hunter2();
  rteb::OccupancyGrid grid(200, 120, 0.1);
  const double kerb = 4.0, box_len = body.length() + 0.4, box_depth = body.width_m + 0.5;
  const double slot = 2.5 * body.length(), rear_box = 6.0, front_box = rear_box + box_len + slot;
  Fill(&grid, 0.0, 0.0, 20.0, kerb);
  Fill(&grid, rear_box, kerb, rear_box + box_len, kerb + box_depth);
  Fill(&grid, front_box, kerb, front_box + box_len, kerb + box_depth);
  const double lane = kerb + box_depth / 2.0;
  const rteb::Pose2 goal(rear_box + box_len + slot / 2.0 - (body.front_m - body.rear_m) / 2.0, lane, 0.0);
  const rteb::Pose2 start(front_box + box_len + body.rear_m, lane + lateral, 0.0);

  // Clearance and collision checking, then the search.
  rteb::DistanceMap map;
  if (const rteb::Status st = map.Build(grid); !st.ok()) {
    std::cerr << "distance map: " << st.message() << "\n";
    return 1;
  }
  const rteb::CircleFootprintChecker checker(map, body, rteb::CircleFootprintChecker::Options());
  rteb::HybridAStar::Options options;  // the paper's defaults
  options.record_search_tree = tree;
  rteb::HybridAStar planner(model, options);
  const rteb::HybridAStarResult result = planner.Plan(start, goal, checker);
  std::cout << result.BriefReport() << "\n";

  // The smoother pushes the recovery path into free space over the Voronoi field (the planner
  // does this before it reinitialises the band from the path).
  rteb::Path smoothed = result.path;
  rteb::Smoother::Summary smoothing;
  if (result.IsSolutionUsable()) {
    const rteb::Smoother smoother(rteb::Smoother::Options(), model, body);
    smoothed = smoother.Smooth(result.path, map.VoronoiField(), map.DistanceField(), grid, &smoothing);
    std::cout << "smoother: " << smoothing.BriefReport() << "\n";
  }

  // The picture: 40 px per metre, y up.
  rteb::SvgWriter svg(0.0, 0.0, grid.width() * grid.resolution(), grid.height() * grid.resolution(), 40.0);
  svg.Cells(grid, rteb::CellState::kOccupied, "#444");
  for (const rteb::SearchTreeEdge& e : result.search_tree) svg.Line(e.from.position(), e.to.position(), "#bbb", 1.0);
  auto draw_path = [&](const rteb::Path& path, const char* forward, const char* reverse, double width, bool bodies) {
    double since = 1e9;
    for (std::size_t i = 0; i + 1 < path.poses.size(); ++i) {
      const bool fwd = path.poses[i].direction == rteb::Direction::kForward;
      svg.Line(path.poses[i].pose.position(), path.poses[i + 1].pose.position(), fwd ? forward : reverse, width);
      since += rteb::Distance(path.poses[i].pose, path.poses[i + 1].pose);
      if (bodies && since >= 1.0) {
        svg.Body(body, path.poses[i].pose, fwd ? forward : reverse, 1.0);
        since = 0.0;
      }
    }
  };
  draw_path(result.path, "#1f5fd0", "#d02020", 3.0, true);  // raw hybrid A*: blue forward, red reverse
  draw_path(smoothed, "#20c0c0", "#ff60ff", 2.0, false);    // smoothed: cyan forward, magenta reverse
  svg.Body(body, start, "#20a020", 2.0);
  svg.Body(body, goal, "#e0a000", 2.0);
  svg.Text({0.2, grid.height() * grid.resolution() - 0.4}, result.BriefReport(), 14);
  svg.Text({0.2, grid.height() * grid.resolution() - 0.9},
           "raw: blue forward / red reverse; smoothed: cyan / magenta; smoother " +
               std::string(rteb::ToString(smoothing.status)),
           14);
  if (!svg.Save(out)) {
    std::cerr << "cannot write " << out << "\n";
    return 1;
  }
  std::cout << "wrote " << out << "\n";
  return result.IsSolutionUsable() ? 0 : 1;
}
