#include "rteb/teb/command.hpp"

#include <algorithm>
#include <cmath>

namespace rteb {

TebCommand ExtractCommand(const TimedElasticBand& band, const AckermannModel& model) {
  if (band.SegmentCount() < 1) return StopCommand("the band has no segment");
  const auto& a = band.pose_state(0);
  const auto& b = band.pose_state(1);
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(a[k]) || !std::isfinite(b[k])) return StopCommand("the band's first segment is not finite");
  const double dt = band.dt(0);
  if (!(std::isfinite(dt) && dt > 0.0)) return StopCommand("the band's first time interval is not > 0");
  TebCommand c;
  c.stop = false;
  c.why.clear();
  const double band_speed = band.SegmentSpeed(0);
  c.omega_radps = band.SegmentAngularSpeed(0);
  c.speed_mps = std::clamp(band_speed, -model.max_reverse_speed_mps, model.max_speed_mps);
  constexpr double kStandstillMps = 1e-3;
  if (std::abs(c.speed_mps) < kStandstillMps) {
    // Steer ahead for the turn the band starts: reversing, a positive yaw rate needs a negative
    // steering angle. A speed clamped to zero (reversing forbidden) turns nothing.
    const double direction = band_speed < 0.0 ? -1.0 : 1.0;
    c.steering_rad =
        std::abs(c.omega_radps) < 1e-9 ? 0.0 : std::copysign(model.max_steering_rad, c.omega_radps * direction);
    if (c.speed_mps != band_speed) c.omega_radps = 0.0;
  } else {
    // The band's curvature (its own speed has the command's sign and at least its size); a
    // clamped speed turns more slowly along it, not more tightly.
    const double curvature = c.omega_radps / band_speed;
    c.omega_radps = curvature * c.speed_mps;
    c.steering_rad =
        std::clamp(std::atan(model.wheelbase_m * curvature), -model.max_steering_rad, model.max_steering_rad);
  }
  return c;
}

}  // namespace rteb
