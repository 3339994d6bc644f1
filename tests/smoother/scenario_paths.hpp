#pragma once

// The smoother's real inputs: hybrid A* recovery paths in the scenario worlds of
// tests/support/scenario_worlds.hpp, with the DistanceMap the planner would use. Shared by the
// scenario tests and BM_Smoother.

#include <memory>
#include <string>

#include "rteb/hybrid_astar/collision_checker.hpp"
#include "rteb/hybrid_astar/hybrid_astar.hpp"
#include "rteb/voronoi/distance_map.hpp"
#include "scenario_worlds.hpp"

namespace rteb {
namespace smoother_testing {

/// A scenario with its distance map and hybrid A*'s path (default options, the paper's
/// heuristic). `ok` is false, with `message` saying why, when the map or the search failed.
struct ScenarioPath {
  testing::Scenario scenario;
  std::unique_ptr<DistanceMap> map;
  Path path;
  bool ok = false;
  std::string message;
};

inline ScenarioPath PlanScenario(testing::Scenario scenario) {
  ScenarioPath out;
  out.scenario = std::move(scenario);
  out.map = std::make_unique<DistanceMap>();
  const Status built = out.map->Build(out.scenario.grid);
  if (!built.ok()) {
    out.message = "DistanceMap::Build: " + built.message();
    return out;
  }
  const CircleFootprintChecker checker(*out.map, out.scenario.vehicle.footprint, CircleFootprintChecker::Options());
  HybridAStar search(out.scenario.vehicle.model);
  const HybridAStarResult result = search.Plan(out.scenario.start, out.scenario.goal, checker);
  if (!result.IsSolutionUsable()) {
    out.message = "HybridAStar: " + result.BriefReport();
    return out;
  }
  out.path = result.path;
  out.ok = true;
  return out;
}

}  // namespace smoother_testing
}  // namespace rteb
