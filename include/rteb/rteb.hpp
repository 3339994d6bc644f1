#pragma once

/// The umbrella header: every public rteb component.
#include "rteb/core.hpp"
