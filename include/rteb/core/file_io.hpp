#pragma once

#include <cstddef>
#include <string>

#include "rteb/core/export.hpp"
#include "rteb/core/result.hpp"

namespace rteb {

/// Reads a whole file into a string, as bytes. Every failure is an error value, "cannot open
/// '<path>': <why>" or "cannot read '<path>': <why>", for: a missing file, a path that is not a regular file (a directory, a device), a
/// file larger than `max_bytes`, or an error while reading (EIO); nothing throws. The map and
/// option loaders read their files through it.
RTEB_CORE_EXPORT Result<std::string> ReadFile(const std::string& path, std::size_t max_bytes = std::size_t{1} << 30);

}  // namespace rteb
