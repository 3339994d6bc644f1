#pragma once

#include <vector>

#include "rteb/core/ackermann_model.hpp"
#include "rteb/core/path.hpp"
#include "rteb/core/pose2.hpp"
#include "rteb/hybrid_astar/export.hpp"

namespace rteb {

/// One control of the hybrid A* control set U (paper section "Hybrid A* with novel heuristic
/// cost"): drive an arc of signed length `arc_length_m` with constant steering `steering_rad`.
struct MotionPrimitive {
  /// Steering angle delta, radians (positive turns left).
  double steering_rad = 0.0;
  /// kappa = tan(delta) / L, 1/m.
  double curvature_per_m = 0.0;
  /// Signed arc length a of the rear axle, metres (negative = backwards).
  double arc_length_m = 0.0;
  /// The end pose in the start pose's frame (exact arc equations).
  Pose2 delta;

  Direction direction() const { return arc_length_m >= 0.0 ? Direction::kForward : Direction::kReverse; }
};

/// The steering samples of the paper: 0, then +-k r_s delta_max for k = 1, 2, ... while below
/// delta_max, then +-delta_max; ascending. `steering_resolution` is r_s in (0, 1].
RTEB_HYBRID_ASTAR_EXPORT std::vector<double> SteeringSamples(double max_steering_rad, double steering_resolution);

/// The arc-length magnitudes of the paper: s_max (1 + k r_a) for k = 0, 1, ... up to 2 s_max,
/// always ending with 2 s_max; ascending. `arc_resolution` is r_a in (0, 1].
RTEB_HYBRID_ASTAR_EXPORT std::vector<double> ArcLengthSamples(double max_arc_length_m, double arc_resolution);

/// The control set U: every steering sample with every arc length, forwards (a in
/// [s_max, 2 s_max]) and, when `allow_reverse`, backwards (a in [-2 s_max, -s_max]). Ordered by
/// direction (forward first), then steering, then length.
RTEB_HYBRID_ASTAR_EXPORT std::vector<MotionPrimitive> BuildMotionPrimitives(const AckermannModel& model,
                                                                            double steering_resolution,
                                                                            double arc_resolution,
                                                                            double max_arc_length_m,
                                                                            bool allow_reverse);

}  // namespace rteb
