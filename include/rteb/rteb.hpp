#pragma once

/// The umbrella header: every public rteb component.
#include "rteb/core.hpp"
#include "rteb/goal_aligner/goal_aligner.hpp"
