#include "scenario.hpp"

#include <cmath>
#include <cstdlib>
#include <regex>
#include <sstream>

#include "rteb/core/collision.hpp"
#include "rteb/core/file_io.hpp"
#include "rteb/core/map_io.hpp"
#include "text.hpp"

namespace rteb::sim {
namespace {

bool ParseDouble(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*out);
}

}  // namespace

Result<Pose2> ParsePose(const std::string& text) {
  const auto parts = SplitList(text, ',');
  double v[3];
  if (parts.size() != 3 || !ParseDouble(parts[0], &v[0]) || !ParseDouble(parts[1], &v[1]) ||
      !ParseDouble(parts[2], &v[2]))
    return Result<Pose2>::Error("pose '" + text + "' must be three finite numbers x,y,theta");
  return Result<Pose2>::Ok(Pose2(v[0], v[1], v[2]));
}

Result<std::vector<std::pair<Pose2, Pose2>>> ReadMrpbConfig(const std::string& path) {
  using Pairs = std::vector<std::pair<Pose2, Pose2>>;
  Result<std::string> text = ReadFile(path);
  if (!text) return Result<Pairs>::Error("MRPB config: " + text.error());
  std::istringstream in(text.value());
  Pairs pairs;
  const std::regex line_re("name=\"(initial|goal)_pose_([xya])\"\\s+default=\"([^\"]*)\"");
  const char* const names[2][3] = {{"initial_pose_x", "initial_pose_y", "initial_pose_a"},
                                   {"goal_pose_x", "goal_pose_y", "goal_pose_a"}};
  double v[2][3] = {{0, 0, 0}, {0, 0, 0}};
  bool seen[2][3] = {{false, false, false}, {false, false, false}};
  int seen_count = 0;
  auto fail = [&path, &pairs](const std::string& what) {
    return Result<Pairs>::Error("MRPB config '" + path + "', test " + std::to_string(pairs.size() + 1) + ": " + what);
  };
  auto missing = [&]() {
    std::string list;
    for (int w = 0; w < 2; ++w)
      for (int axis = 0; axis < 3; ++axis)
        if (!seen[w][axis]) list += (list.empty() ? "" : ", ") + std::string(names[w][axis]);
    return list;
  };
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (!std::regex_search(line, m, line_re)) continue;
    const int which = m[1] == "initial" ? 0 : 1;
    const int axis = m[2] == "x" ? 0 : (m[2] == "y" ? 1 : 2);
    double value;
    if (!ParseDouble(m[3], &value)) return fail(std::string(names[which][axis]) + " '" + m[3].str() + "' is not a number");
    // A key seen again before its test is complete: the test above lacks a line.
    if (seen[which][axis]) return fail(std::string(names[which][axis]) + " given twice; missing " + missing());
    v[which][axis] = value;
    seen[which][axis] = true;
    if (++seen_count == 6) {
      pairs.emplace_back(Pose2(v[0][0], v[0][1], v[0][2]), Pose2(v[1][0], v[1][1], v[1][2]));
      seen_count = 0;
      for (auto& row : seen)
        for (bool& b : row) b = false;
    }
  }
  if (seen_count > 0) return fail("incomplete, missing " + missing());
  return Result<Pairs>::Ok(std::move(pairs));
}

Result<World> MakeWorld(const std::string& spec, std::uint32_t seed) {
  auto fail = [&spec](const std::string& what) { return Result<World>::Error("world '" + spec + "': " + what); };
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string arg = colon == std::string::npos ? std::string() : spec.substr(colon + 1);
  double value = 0.0;
  if (kind == "density") {
    if (!ParseDouble(arg, &value)) return fail("expected density:D with D a number, e.g. density:0.3");
    DensityWorldResult r = MakeDensityWorld(value, seed);
    if (!r.ok) return fail(r.error);
    return Result<World>::Ok(std::move(r.world));
  }
  if (kind == "narrow") {
    if (!ParseDouble(arg, &value) || value < 0 || value > 3 || value != std::floor(value))
      return fail("expected narrow:P with P = 0, 1, 2 or 3");
    return Result<World>::Ok(MakeNarrowGapWorld(seed, static_cast<int>(value)));
  }
  if (kind == "parking") {
    if (!ParseDouble(arg, &value) || value < 0.5 || value > 10.0)
      return fail("expected parking:L with the lateral displacement L in [0.5, 10] m");
    return Result<World>::Ok(MakeParkingWorld(value));
  }
  if (kind == "map") {
    std::string file = arg;
    int test = 1;
    const auto last = arg.find_last_of(':');
    if (last != std::string::npos && ParseDouble(arg.substr(last + 1), &value)) {
      if (!(value >= 1.0 && value <= 1e6 && value == std::floor(value)))
        return fail("the test number '" + arg.substr(last + 1) + "' must be a whole number in [1, 1e6]");
      file = arg.substr(0, last);
      test = static_cast<int>(value);
    }
    if (file.empty()) return fail("expected map:FILE[:TEST]");
    Result<OccupancyGrid> grid = LoadMap(file, kMovingAiCellM);
    if (!grid) return fail(grid.error());
    const std::string config = file.substr(0, file.find_last_of('/') + 1) + "config.txt";
    const auto pairs = ReadMrpbConfig(config);
    if (!pairs) return fail("no start/goal poses: " + pairs.error());
    if (test < 1 || test > static_cast<int>(pairs.value().size()))
      return fail("test " + std::to_string(test) + " not in '" + config + "' (it has " +
                  std::to_string(pairs.value().size()) + ")");
    World w;
    w.name = "map_" + file.substr(file.find_last_of('/') == std::string::npos ? 0 : file.find_last_of('/') + 1) +
             "_test" + std::to_string(test);
    w.truth = std::move(grid.value());
    w.start = pairs.value()[static_cast<std::size_t>(test - 1)].first;
    w.route = {pairs.value()[static_cast<std::size_t>(test - 1)].second};
    w.density = MeasuredDensity(w.truth);
    return Result<World>::Ok(std::move(w));
  }
  return fail("unknown kind '" + kind + "' (density:D, narrow:P, parking:L or map:FILE[:TEST])");
}

Status ValidateWorld(const World& world, const Footprint& footprint) {
  if (world.route.empty()) return Status::Error(world.name + ": no goal");
  if (!world.truth.ContainsWorld(world.start.position())) return Status::Error(world.name + ": the start lies outside the map");
  if (!world.truth.ContainsWorld(world.goal().position())) return Status::Error(world.name + ": the goal lies outside the map");
  if (FootprintCollides(world.truth, footprint, world.start))
    return Status::Error(world.name + ": the start is inside an obstacle (for this footprint)");
  if (FootprintCollides(world.truth, footprint, world.goal()))
    return Status::Error(world.name + ": the goal is inside an obstacle (for this footprint)");
  return Status::Ok();
}

}  // namespace rteb::sim
