#pragma once

#include <string>

#include "rteb/core/occupancy_grid.hpp"
#include "rteb/teb/export.hpp"
#include "rteb/teb/teb_options.hpp"
#include "rteb/teb/timed_elastic_band.hpp"

namespace rteb {

/// The verdict of the feasibility check.
enum class FeasibilityStatus {
  kNotChecked,       ///< No check ran (yet).
  kFeasible,         ///< The checked part of the band is collision-free and within the limits.
  kInvalidInput,     ///< The band has fewer than two poses, or the grid is empty.
  kNonFinite,        ///< A pose or time interval is NaN or infinite.
  kNonPositiveTime,  ///< A time interval is <= 0.
  kVelocityLimit,    ///< A checked segment drives faster than the speed limits (plus tolerance).
  kTurningRadius,    ///< A checked segment turns tighter than rho_min (minus tolerance).
  kNonHolonomic,     ///< A checked segment moves sideways: its chord leaves the mean heading.
  kCollision,        ///< The footprint hits a blocking cell at a checked (interpolated) pose.
};

/// The name of a feasibility status.
inline const char* ToString(FeasibilityStatus s) {
  switch (s) {
    case FeasibilityStatus::kNotChecked: return "not_checked";
    case FeasibilityStatus::kFeasible: return "feasible";
    case FeasibilityStatus::kInvalidInput: return "invalid_input";
    case FeasibilityStatus::kNonFinite: return "non_finite";
    case FeasibilityStatus::kNonPositiveTime: return "non_positive_time";
    case FeasibilityStatus::kVelocityLimit: return "velocity_limit";
    case FeasibilityStatus::kTurningRadius: return "turning_radius";
    case FeasibilityStatus::kNonHolonomic: return "non_holonomic";
    case FeasibilityStatus::kCollision: return "collision";
  }
  return "invalid";
}

/// What the feasibility check found. Starts as "not checked".
struct FeasibilityReport {
  FeasibilityStatus status = FeasibilityStatus::kNotChecked;
  /// Human-readable reason, naming the segment and the offending value.
  std::string why = "not checked";
  /// The first failing segment (pose index i for segment i -> i+1), or -1.
  int segment = -1;
  /// Number of poses the check covered (start included).
  int checked_poses = 0;
  /// Number of footprint collision checks run (interpolated poses included).
  int collision_checks = 0;

  /// True only for kFeasible.
  bool feasible() const { return status == FeasibilityStatus::kFeasible; }
};

/// The feasibility check that decides whether RTEB's recovery runs (docs/DESIGN.md section 6):
/// every pose and interval of the band must be finite and every interval > 0; over the first
/// `options.feasibility.check_poses` poses (extended to `lookahead_m` of band length when that
/// is > 0), each segment's signed speed must lie within [-max_reverse_speed, max_speed] plus
/// `velocity_tolerance`, its turning radius (SegmentTurningRadius) must be at least
/// rho_min (1 - turning_radius_tolerance), and the exact footprint (rteb::FootprintCollides)
/// must be free at poses interpolated along it no more than interpolation_step_m /
/// interpolation_step_rad apart; beyond that part, up to `collision_lookahead_m` of band length,
/// only the footprint is checked. The first failure along the band is reported.
/// The band and grid are in the same (map) frame. Thread-safe (pure function).
RTEB_TEB_EXPORT FeasibilityReport CheckFeasibility(const TimedElasticBand& band, const OccupancyGrid& grid,
                                                   const TebOptions& options);

}  // namespace rteb
