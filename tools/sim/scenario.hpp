#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "rteb/core/footprint.hpp"
#include "rteb/core/result.hpp"
#include "worlds.hpp"

namespace rteb::sim {

/// Parses "x,y,theta" (metres, radians).
Result<Pose2> ParsePose(const std::string& text);

/// Cell size at which the tools read Moving AI `.map` files, which carry none, metres.
constexpr double kMovingAiCellM = 0.1;

/// The start/goal pairs of an MRPB `config.txt` (launch-file lines initial_pose_x/y/a and
/// goal_pose_x/y/a, one block per test). An unreadable file, a value that is not a number and a
/// test missing a line (found where a key comes again before its test is complete, or at the
/// end) are errors naming the test; a file without any pose lines gives an empty list.
Result<std::vector<std::pair<Pose2, Pose2>>> ReadMrpbConfig(const std::string& path);

/// Builds a world from a specification:
///   density:D        MakeDensityWorld(D, seed), D in [0, 0.6] (e.g. density:0.3)
///   narrow:P         MakeNarrowGapWorld(seed, P), P in 0..3
///   parking:L        MakeParkingWorld(L), L the lateral displacement in metres
///   map:FILE[:N]     a ROS map (YAML + PGM) or Moving AI .map file with the start/goal of
///                    test N (1-based, default 1) of the config.txt beside it
/// Errors name the specification and the problem.
Result<World> MakeWorld(const std::string& spec, std::uint32_t seed);

/// Checks that the start and the goal lie inside the world and that the footprint is free at
/// both; the error says which is not.
Status ValidateWorld(const World& world, const Footprint& footprint);

}  // namespace rteb::sim
