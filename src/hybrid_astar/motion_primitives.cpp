#include "rteb/hybrid_astar/motion_primitives.hpp"

#include <algorithm>
#include <cmath>

#include "rteb/hybrid_astar/arc.hpp"

namespace rteb {

std::vector<double> SteeringSamples(double max_steering_rad, double steering_resolution) {
  std::vector<double> samples = {0.0};
  if (!(steering_resolution > 0.0) || !(max_steering_rad > 0.0)) return samples;
  for (int k = 1; k * steering_resolution < 1.0 - 1e-9; ++k) {
    samples.push_back(k * steering_resolution * max_steering_rad);
    samples.push_back(-k * steering_resolution * max_steering_rad);
  }
  samples.push_back(max_steering_rad);
  samples.push_back(-max_steering_rad);
  std::sort(samples.begin(), samples.end());
  return samples;
}

std::vector<double> ArcLengthSamples(double max_arc_length_m, double arc_resolution) {
  std::vector<double> samples;
  if (!(arc_resolution > 0.0) || !(max_arc_length_m > 0.0)) return samples;
  for (int k = 0; 1.0 + k * arc_resolution < 2.0 - 1e-9; ++k) samples.push_back(max_arc_length_m * (1.0 + k * arc_resolution));
  samples.push_back(2.0 * max_arc_length_m);
  return samples;
}

std::vector<MotionPrimitive> BuildMotionPrimitives(const AckermannModel& model, double steering_resolution,
                                                   double arc_resolution, double max_arc_length_m,
                                                   bool allow_reverse) {
  std::vector<MotionPrimitive> primitives;
  const auto steering = SteeringSamples(model.max_steering_rad, steering_resolution);
  const auto lengths = ArcLengthSamples(max_arc_length_m, arc_resolution);
  for (int dir : {1, -1}) {
    if (dir < 0 && !allow_reverse) break;
    for (double delta : steering) {
      for (double len : lengths) {
        MotionPrimitive p;
        p.steering_rad = delta;
        p.curvature_per_m = model.CurvatureOfSteering(delta);
        p.arc_length_m = dir * len;
        p.delta = PropagateArc(Pose2(), p.curvature_per_m, p.arc_length_m);
        primitives.push_back(p);
      }
    }
  }
  return primitives;
}

}  // namespace rteb
