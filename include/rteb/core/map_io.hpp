#pragma once

#include <string>

#include "rteb/core/export.hpp"
#include "rteb/core/occupancy_grid.hpp"
#include "rteb/core/result.hpp"

namespace rteb {

/// How a ROS map image's pixel values become cell states (the map_server `mode` key).
enum class MapMode { kTrinary, kScale, kRaw };

/// Reads a map in the ROS / nav2 map_server format: a YAML file with the keys `image` (path
/// relative to the YAML file's folder, or absolute), `resolution` (m/cell), `origin` [x, y, yaw]
/// and optionally `negate` (0/1, default 0), `occupied_thresh` (default 0.65), `free_thresh`
/// (default 0.196) and `mode` (trinary, scale or raw; default trinary). The image must be a PGM
/// (P2 or P5, 8 or 16 bit). The image's first row is the map's top row (largest y), as in ROS.
///
/// Pixel -> state: with p = (maxval - v) / maxval (or v / maxval when negate is 1), p >
/// occupied_thresh is occupied, p < free_thresh is free, anything in between is unknown. In raw
/// mode p = v / 100 and v > 100 is unknown. The three-state grid keeps no intermediate costs, so
/// scale mode classifies like trinary.
///
/// Every malformed input (missing, unknown, repeated or mistyped keys, more than one YAML
/// document, non-finite numbers, a missing file or a folder, a truncated or garbled image, an
/// ASCII value with trailing characters) gives an error naming the file and the problem;
/// nothing throws, and a header claiming more pixels than the file holds is rejected before
/// anything is allocated. Bytes after a binary raster are ignored (map_saver writes a final
/// newline). The grid's frame is "map".
RTEB_CORE_EXPORT Result<OccupancyGrid> LoadRosMap(const std::string& yaml_path);

/// Writes `grid` as `<stem>.yaml` + `<stem>.pgm` beside it (`yaml_path` names the YAML file;
/// the image gets the same name with the extension .pgm) in trinary mode: occupied 0, free 254,
/// unknown 205, negate 0, occupied_thresh 0.65, free_thresh 0.196; the image's name is written
/// double-quoted, so any file name reads back. LoadRosMap of the result gives back the same
/// cells, resolution and origin. A `yaml_path` ending in .pgm (the image's own name) is an error.
RTEB_CORE_EXPORT Status SaveRosMap(const OccupancyGrid& grid, const std::string& yaml_path);

/// Reads a Moving AI benchmark `.map` file (header `type`, `height`, `width`, `map`, then one
/// line per row, top row first). Passable: '.', 'G', 'S'; blocked: '@', 'O', 'T', 'W'. Any
/// other character is an error, and so are a type other than octile, a repeated header key,
/// text after "map" or after the last row. The file's top row becomes the grid's highest row; the origin
/// is (0, 0, 0) and cells are `resolution_m` wide.
RTEB_CORE_EXPORT Result<OccupancyGrid> LoadMovingAiMap(const std::string& path, double resolution_m = 1.0);

/// Either format by the file's name: a path ending in ".map" (any case) is read with LoadMovingAiMap (at
/// `moving_ai_resolution_m`, which that format does not carry), any other with LoadRosMap.
RTEB_CORE_EXPORT Result<OccupancyGrid> LoadMap(const std::string& path, double moving_ai_resolution_m = 1.0);

}  // namespace rteb
