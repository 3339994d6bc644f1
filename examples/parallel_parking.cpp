// Plans a parallel-parking manoeuvre with rteb's hybrid A* (the paper's primitives, cost and
// heuristic) and writes an SVG picture of the map, the search tree and the path.
//
//   parallel_parking [lateral_displacement_m = 3.0] [output.svg = parallel_parking.svg] [--no-tree]
//
// The world: a kerb with two parked boxes and a slot between them; the Hunter 2.0 starts beside
// the front box, `lateral_displacement_m` away from the slot's centre line, and must end in the
// slot facing the same way. Forward motion is drawn blue, reverse motion red, the search tree
// grey, and the vehicle's footprint every metre.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "rteb/core/ackermann_model.hpp"
#include "rteb/core/footprint.hpp"
#include "rteb/core/occupancy_grid.hpp"
#include "rteb/hybrid_astar/hybrid_astar.hpp"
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

  // The picture: 40 px per metre, y up.
  const double px = 40.0, w = grid.width() * grid.resolution(), h = grid.height() * grid.resolution();
  auto X = [&](double x) { return x * px; };
  auto Y = [&](double y) { return (h - y) * px; };
  std::ofstream svg(out);
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w * px << "' height='" << h * px << "'>\n"
      << "<rect width='100%' height='100%' fill='white'/>\n";
  for (int j = 0; j < grid.height(); ++j) {  // occupied runs of each row
    for (int i = 0; i < grid.width(); ++i) {
      if (!grid.IsOccupied(i, j)) continue;
      int k = i;
      while (k + 1 < grid.width() && grid.IsOccupied(k + 1, j)) ++k;
      svg << "<rect x='" << X(i * 0.1) << "' y='" << Y((j + 1) * 0.1) << "' width='" << (k - i + 1) * 0.1 * px
          << "' height='" << 0.1 * px << "' fill='#444'/>\n";
      i = k;
    }
  }
  for (const rteb::SearchTreeEdge& e : result.search_tree) {
    svg << "<line x1='" << X(e.from.x()) << "' y1='" << Y(e.from.y()) << "' x2='" << X(e.to.x()) << "' y2='"
        << Y(e.to.y()) << "' stroke='#bbb' stroke-width='1'/>\n";
  }
  auto draw_body = [&](const rteb::Pose2& p, const char* colour) {
    const auto c = body.Corners(p);
    svg << "<polygon fill='none' stroke='" << colour << "' stroke-width='1.5' points='";
    for (const auto& q : c) svg << X(q.x()) << "," << Y(q.y()) << " ";
    svg << "'/>\n";
  };
  const auto& poses = result.path.poses;
  double since = 1e9;
  for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
    const bool fwd = poses[i].direction == rteb::Direction::kForward;
    svg << "<line x1='" << X(poses[i].pose.x()) << "' y1='" << Y(poses[i].pose.y()) << "' x2='"
        << X(poses[i + 1].pose.x()) << "' y2='" << Y(poses[i + 1].pose.y()) << "' stroke='"
        << (fwd ? "#1f5fd0" : "#d02020") << "' stroke-width='3'/>\n";
    since += rteb::Distance(poses[i].pose, poses[i + 1].pose);
    if (since >= 1.0) {
      draw_body(poses[i].pose, fwd ? "#1f5fd0" : "#d02020");
      since = 0.0;
    }
  }
  draw_body(start, "#20a020");
  draw_body(goal, "#e0a000");
  svg << "<text x='10' y='20' font-family='sans-serif' font-size='14'>" << result.BriefReport() << "</text>\n"
      << "</svg>\n";
  std::cout << "wrote " << out << "\n";
  return result.IsSolutionUsable() ? 0 : 1;
}
