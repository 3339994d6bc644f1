#include "rteb/hal/geodesy.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

#include "rteb/core/angle.hpp"

namespace rteb::hal {

namespace {
constexpr double kDegToRad = rteb::kPi / 180.0;
constexpr double kRadToDeg = 180.0 / rteb::kPi;
}  // namespace

bool GeodeticPoint::IsValid(std::string* why) const {
  auto fail = [why](const char* msg) {
    if (why) *why = std::string("GeodeticPoint: ") + msg;
    return false;
  };
  if (!(std::isfinite(latitude_deg) && latitude_deg >= -90.0 && latitude_deg <= 90.0)) {
    return fail("latitude_deg must be finite and in [-90, 90]");
  }
  if (!(std::isfinite(longitude_deg) && longitude_deg >= -180.0 && longitude_deg <= 180.0)) {
    return fail("longitude_deg must be finite and in [-180, 180]");
  }
  if (!std::isfinite(height_m)) return fail("height_m must be finite");
  return true;
}

Eigen::Vector3d GeodeticToEcef(const GeodeticPoint& point) {
  const double phi = point.latitude_deg * kDegToRad;
  const double lambda = point.longitude_deg * kDegToRad;
  const double sin_phi = std::sin(phi), cos_phi = std::cos(phi);
  const double e2 = Wgs84::kEccentricitySquared;
  // Prime-vertical radius of curvature.
  const double n = Wgs84::kSemiMajorAxisM / std::sqrt(1.0 - e2 * sin_phi * sin_phi);
  const double h = point.height_m;
  return {(n + h) * cos_phi * std::cos(lambda), (n + h) * cos_phi * std::sin(lambda),
          (n * (1.0 - e2) + h) * sin_phi};
}

GeodeticPoint EcefToGeodetic(const Eigen::Vector3d& ecef_m) {
  // Heikkinen (1982), in the notation of Zhu (1994).
  const double a = Wgs84::kSemiMajorAxisM;
  const double b = Wgs84::kSemiMinorAxisM;
  const double e2 = Wgs84::kEccentricitySquared;
  const double ep2 = Wgs84::kSecondEccentricitySquared;
  const double x = ecef_m.x(), y = ecef_m.y(), z = ecef_m.z();
  const double p = std::hypot(x, y);
  const double z2 = z * z;
  const double f = 54.0 * b * b * z2;
  const double g = p * p + (1.0 - e2) * z2 - e2 * (a * a - b * b);
  const double c = e2 * e2 * f * p * p / (g * g * g);
  const double s = std::cbrt(1.0 + c + std::sqrt(c * c + 2.0 * c));
  const double k = s + 1.0 + 1.0 / s;
  const double big_p = f / (3.0 * k * k * g * g);
  const double q = std::sqrt(1.0 + 2.0 * e2 * e2 * big_p);
  // The radicand is >= 0 analytically; rounding can make it a hair negative at the poles.
  const double radicand =
      0.5 * a * a * (1.0 + 1.0 / q) - big_p * (1.0 - e2) * z2 / (q * (1.0 + q)) - 0.5 * big_p * p * p;
  const double r0 = -(big_p * e2 * p) / (1.0 + q) + std::sqrt(std::max(0.0, radicand));
  const double t = p - e2 * r0;
  const double u = std::sqrt(t * t + z2);
  const double v = std::sqrt(t * t + (1.0 - e2) * z2);
  const double z0 = b * b * z / (a * v);
  GeodeticPoint out;
  out.height_m = u * (1.0 - b * b / (a * v));
  out.latitude_deg = std::atan2(z + ep2 * z0, p) * kRadToDeg;
  out.longitude_deg = std::atan2(y, x) * kRadToDeg;
  return out;
}

LocalEnuFrame::LocalEnuFrame(const GeodeticPoint& datum) : datum_(datum) {
  std::string why;
  if (!datum.IsValid(&why)) throw std::invalid_argument("LocalEnuFrame: datum: " + why);
  datum_ecef_ = GeodeticToEcef(datum);
  const double phi = datum.latitude_deg * kDegToRad;
  const double lambda = datum.longitude_deg * kDegToRad;
  const double sp = std::sin(phi), cp = std::cos(phi), sl = std::sin(lambda), cl = std::cos(lambda);
  rotation_ << -sl, cl, 0.0,  //
      -sp * cl, -sp * sl, cp,  //
      cp * cl, cp * sl, sp;
}

Eigen::Vector3d LocalEnuFrame::EcefToEnu(const Eigen::Vector3d& ecef_m) const {
  return rotation_ * (ecef_m - datum_ecef_);
}

Eigen::Vector3d LocalEnuFrame::EnuToEcef(const Eigen::Vector3d& enu_m) const {
  return rotation_.transpose() * enu_m + datum_ecef_;
}

Eigen::Vector3d LocalEnuFrame::GeodeticToEnu(const GeodeticPoint& point) const {
  return EcefToEnu(GeodeticToEcef(point));
}

GeodeticPoint LocalEnuFrame::EnuToGeodetic(const Eigen::Vector3d& enu_m) const {
  return EcefToGeodetic(EnuToEcef(enu_m));
}

}  // namespace rteb::hal
