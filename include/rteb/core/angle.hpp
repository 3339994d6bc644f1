#pragma once

#include <cmath>

namespace rteb {

/// pi, as a double.
inline constexpr double kPi = 3.14159265358979323846;
/// 2 pi, as a double.
inline constexpr double kTwoPi = 2.0 * kPi;

/// Wraps an angle in radians to (-pi, pi]. Non-finite input is returned unchanged, so that
/// callers' NaN checks still see it.
inline double WrapAngle(double angle_rad) {
  // Already in range: remainder would return the angle itself (|angle / 2 pi| < 1/2, or = 1/2
  // at pi, which rounds to the even quotient 0), so skip the library call.
  if (angle_rad > -kPi && angle_rad <= kPi) return angle_rad;
  // One turn out (the sum of two wrapped angles, say): a -+ 2 pi is exact there (Sterbenz) and
  // is remainder's answer (quotient +-1; at -pi the tie goes to 0, and -pi wraps to +pi below).
  if (angle_rad > kPi && angle_rad < 3.0 * kPi) return angle_rad - kTwoPi;
  if (angle_rad <= -kPi && angle_rad > -3.0 * kPi) return angle_rad + kTwoPi;
  if (!std::isfinite(angle_rad)) return angle_rad;
  double wrapped = std::remainder(angle_rad, kTwoPi);  // in [-pi, pi]
  if (wrapped <= -kPi) wrapped += kTwoPi;
  return wrapped;
}

/// The signed smallest rotation from `from_rad` to `to_rad`, in (-pi, pi].
inline double AngleDiff(double to_rad, double from_rad) { return WrapAngle(to_rad - from_rad); }

}  // namespace rteb
