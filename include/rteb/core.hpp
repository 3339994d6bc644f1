#pragma once

/// rteb::core: geometry, vehicle model, footprint, occupancy grid, map I/O, trajectories.
#include "rteb/core/ackermann_model.hpp"
#include "rteb/core/angle.hpp"
#include "rteb/core/collision.hpp"
#include "rteb/core/field2d.hpp"
#include "rteb/core/file_io.hpp"
#include "rteb/core/footprint.hpp"
#include "rteb/core/map_io.hpp"
#include "rteb/core/occupancy_grid.hpp"
#include "rteb/core/path.hpp"
#include "rteb/core/pose2.hpp"
#include "rteb/core/result.hpp"
#include "rteb/core/svg_writer.hpp"
#include "rteb/core/trajectory.hpp"
#include "rteb/version.hpp"
