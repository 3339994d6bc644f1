#pragma once

/// The umbrella header: every public rteb component.
#include "rteb/core.hpp"
#include "rteb/goal_aligner/goal_aligner.hpp"
#include "rteb/hal.hpp"
#include "rteb/hybrid_astar/hybrid_astar.hpp"
#include "rteb/planner/global_path.hpp"
#include "rteb/planner/planner.hpp"
#include "rteb/smoother/smoother.hpp"
#include "rteb/teb/teb_optimizer.hpp"
#include "rteb/voronoi/distance_map.hpp"
