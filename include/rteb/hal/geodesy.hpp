#pragma once

#include <string>

#include <Eigen/Core>

#include "rteb/hal/export.hpp"

namespace rteb::hal {

/// The WGS-84 ellipsoid (NIMA TR8350.2, table 3.1): defining constants and derived ones.
struct Wgs84 {
  /// Semi-major axis a, metres.
  static constexpr double kSemiMajorAxisM = 6378137.0;
  /// Flattening f = 1 / 298.257223563.
  static constexpr double kFlattening = 1.0 / 298.257223563;
  /// Semi-minor axis b = a (1 - f), metres.
  static constexpr double kSemiMinorAxisM = kSemiMajorAxisM * (1.0 - kFlattening);
  /// First eccentricity squared e^2 = f (2 - f).
  static constexpr double kEccentricitySquared = kFlattening * (2.0 - kFlattening);
  /// Second eccentricity squared e'^2 = (a^2 - b^2) / b^2.
  static constexpr double kSecondEccentricitySquared =
      kEccentricitySquared / ((1.0 - kFlattening) * (1.0 - kFlattening));
};

/// A geodetic position on WGS-84.
struct GeodeticPoint {
  /// Geodetic latitude, degrees, north positive, [-90, 90].
  double latitude_deg = 0.0;
  /// Longitude, degrees, east positive, [-180, 180].
  double longitude_deg = 0.0;
  /// Height above the ellipsoid (not above sea level), metres.
  double height_m = 0.0;

  /// True when all fields are finite and latitude/longitude are inside their ranges; otherwise
  /// `why` (if not null) names the field.
  RTEB_HAL_EXPORT bool IsValid(std::string* why) const;
};

/// Geodetic WGS-84 -> Earth-centred Earth-fixed Cartesian, metres. Exact closed form
/// (X = (N + h) cos(phi) cos(lambda), ... with N the prime-vertical radius of curvature).
/// Pure; thread-safe.
RTEB_HAL_EXPORT Eigen::Vector3d GeodeticToEcef(const GeodeticPoint& point);

/// ECEF -> geodetic WGS-84, by Heikkinen's exact closed form (M. Heikkinen, "Geschlossene
/// Formeln zur Berechnung raeumlicher geodaetischer Koordinaten aus rechtwinkligen
/// Koordinaten", Z. Vermess. 107, 1982; as presented by J. Zhu, IEEE TAES 30(3), 1994). No
/// iteration; valid everywhere including the poles, except within about 43 km of the Earth's
/// centre, where the result is meaningless (possibly NaN). The longitude is in (-180, 180].
/// Pure; thread-safe.
RTEB_HAL_EXPORT GeodeticPoint EcefToGeodetic(const Eigen::Vector3d& ecef_m);

/// A local East-North-Up tangent frame about a datum: the map frame of RTK-GPS localisation
/// (x east, y north, z up, metres, origin at the datum). Conversions are exact rotations and
/// translations of ECEF (no flat-earth approximation). Immutable after construction;
/// thread-safe.
class RTEB_HAL_EXPORT LocalEnuFrame {
 public:
  /// Throws std::invalid_argument when `datum` is not valid.
  explicit LocalEnuFrame(const GeodeticPoint& datum);

  const GeodeticPoint& datum() const { return datum_; }
  /// The datum in ECEF, metres.
  const Eigen::Vector3d& datum_ecef() const { return datum_ecef_; }
  /// Rows are the east, north and up unit vectors in ECEF: enu = R (ecef - datum_ecef).
  const Eigen::Matrix3d& ecef_to_enu_rotation() const { return rotation_; }

  /// ECEF position -> ENU about the datum, metres.
  Eigen::Vector3d EcefToEnu(const Eigen::Vector3d& ecef_m) const;
  /// ENU position -> ECEF, metres.
  Eigen::Vector3d EnuToEcef(const Eigen::Vector3d& enu_m) const;
  /// Geodetic -> ENU about the datum, metres.
  Eigen::Vector3d GeodeticToEnu(const GeodeticPoint& point) const;
  /// ENU about the datum -> geodetic.
  GeodeticPoint EnuToGeodetic(const Eigen::Vector3d& enu_m) const;

 private:
  GeodeticPoint datum_;
  Eigen::Vector3d datum_ecef_;
  Eigen::Matrix3d rotation_;
};

}  // namespace rteb::hal
