#include "rteb/hal/geodesy.hpp"

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace rteb::hal {
namespace {

/// Published reference positions: the "XYZ Reference position" and "NEU Reference position"
/// (WGS-84 latitude, east longitude, ellipsoidal height) headers of the MIT/UNAVCO PBO station
/// position files (IGS14), e.g. www-gpsg.mit.edu/~tah/MIT_IGS_AAC/.../ECFS.mit.final_igb14.pos.
/// The files round latitude/longitude to 1e-10 deg (~0.01 mm) and heights to 0.01 mm.
struct ReferencePoint {
  const char* name;
  double x, y, z;
  double latitude_deg, east_longitude_deg, height_m;
};
constexpr ReferencePoint kReferencePoints[] = {
    {"ECFS", -2447237.32873, -4718841.35070, 3514426.05680, 33.6476847832, 242.5883032626, 801.39372},
    {"ALON", 4470257.95052, 3084589.89713, 3332952.96923, 31.7079378745, 34.6066472758, 55.69258},
    {"PABH", -2439933.82519, -3589636.07883, 4657876.48441, 47.2127993837, 235.7954180838, 12.90106},
    {"VNDP", -2678090.45386, -4525437.02558, 3597431.90669, 34.5563130103, 239.3835457832, -11.52766},
    {"FREO", 741472.54322, -4821816.06863, 4095290.26264, 40.2016665369, 278.7421538648, 273.46061},
};

double ToSignedLongitude(double east_deg) { return east_deg > 180.0 ? east_deg - 360.0 : east_deg; }

// The published pairs were computed on GRS80, whose flattening differs from WGS-84's by 1e-10
// relative: ~0.1 mm in Z. 1 mm tolerance holds both that and the files' rounding.
constexpr double kReferenceToleranceM = 1e-3;

TEST(Geodesy, GeodeticToEcefMatchesPublishedStations) {
  for (const auto& p : kReferencePoints) {
    const Eigen::Vector3d ecef =
        GeodeticToEcef({p.latitude_deg, ToSignedLongitude(p.east_longitude_deg), p.height_m});
    EXPECT_NEAR(ecef.x(), p.x, kReferenceToleranceM) << p.name;
    EXPECT_NEAR(ecef.y(), p.y, kReferenceToleranceM) << p.name;
    EXPECT_NEAR(ecef.z(), p.z, kReferenceToleranceM) << p.name;
  }
}

TEST(Geodesy, EcefToGeodeticMatchesPublishedStations) {
  for (const auto& p : kReferencePoints) {
    const GeodeticPoint g = EcefToGeodetic({p.x, p.y, p.z});
    // 1e-8 deg is about 1.1 mm on the ground.
    EXPECT_NEAR(g.latitude_deg, p.latitude_deg, 1e-8) << p.name;
    EXPECT_NEAR(g.longitude_deg, ToSignedLongitude(p.east_longitude_deg), 1e-8) << p.name;
    EXPECT_NEAR(g.height_m, p.height_m, kReferenceToleranceM) << p.name;
  }
}

TEST(Geodesy, DefiningPointsOfTheEllipsoid) {
  // On the equator at the prime meridian: (a, 0, 0); at the north pole: (0, 0, b).
  const Eigen::Vector3d equator = GeodeticToEcef({0.0, 0.0, 0.0});
  EXPECT_NEAR(equator.x(), 6378137.0, 1e-9);
  EXPECT_NEAR(equator.y(), 0.0, 1e-9);
  EXPECT_NEAR(equator.z(), 0.0, 1e-9);
  const Eigen::Vector3d pole = GeodeticToEcef({90.0, 0.0, 100.0});
  EXPECT_NEAR(pole.z(), 6356752.314245 + 100.0, 1e-5);  // b of WGS-84, NIMA TR8350.2
  const GeodeticPoint back = EcefToGeodetic({0.0, 0.0, 6356752.314245 + 100.0});
  EXPECT_NEAR(back.latitude_deg, 90.0, 1e-12);
  EXPECT_NEAR(back.height_m, 100.0, 1e-5);
  const GeodeticPoint south = EcefToGeodetic({0.0, 0.0, -6356752.314245});
  EXPECT_NEAR(south.latitude_deg, -90.0, 1e-12);
  EXPECT_NEAR(south.height_m, 0.0, 1e-5);
  EXPECT_NEAR(Wgs84::kEccentricitySquared, 6.69437999014e-3, 1e-14);  // TR8350.2 table 3.3
}

TEST(Geodesy, EcefRoundTripIsSubMillimetreEverywhere) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> lat(-90.0, 90.0), lon(-180.0, 180.0), h(-500.0, 20000.0);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const GeodeticPoint g{lat(rng), lon(rng), h(rng)};
    const Eigen::Vector3d ecef = GeodeticToEcef(g);
    const Eigen::Vector3d again = GeodeticToEcef(EcefToGeodetic(ecef));
    worst = std::max(worst, (again - ecef).norm());
  }
  EXPECT_LT(worst, 1e-6);  // far below the 1 mm requirement
}

TEST(Geodesy, EnuFrameAxesAndInvalidDatum) {
  const LocalEnuFrame frame({52.2, 0.12, 30.0});
  const Eigen::Matrix3d r = frame.ecef_to_enu_rotation();
  EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  EXPECT_LT(frame.GeodeticToEnu({52.2, 0.12, 30.0}).norm(), 1e-9);
  // A point 10 m higher lies on the up axis.
  const Eigen::Vector3d up = frame.GeodeticToEnu({52.2, 0.12, 40.0});
  EXPECT_NEAR(up.z(), 10.0, 1e-9);
  EXPECT_NEAR(up.head<2>().norm(), 0.0, 1e-9);
  // A small step north increases y, a small step east increases x.
  EXPECT_GT(frame.GeodeticToEnu({52.2001, 0.12, 30.0}).y(), 11.0);
  EXPECT_GT(frame.GeodeticToEnu({52.2, 0.1201, 30.0}).x(), 6.8);
  EXPECT_THROW(LocalEnuFrame({91.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(LocalEnuFrame({0.0, std::nan(""), 0.0}), std::invalid_argument);
  std::string why;
  EXPECT_FALSE(GeodeticPoint({0.0, 181.0, 0.0}).IsValid(&why));
  EXPECT_NE(why.find("longitude_deg"), std::string::npos);
  EXPECT_TRUE(GeodeticPoint().IsValid(&why));
}

TEST(Geodesy, EnuRoundTripBelowOneMillimetreOverTenKilometres) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> lat(-89.0, 89.0), lon(-180.0, 180.0), planar(-10000.0, 10000.0),
      vertical(-200.0, 500.0);
  double worst = 0.0;
  for (int d = 0; d < 50; ++d) {
    const LocalEnuFrame frame({lat(rng), lon(rng), vertical(rng)});
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d enu(planar(rng), planar(rng), vertical(rng));
      const Eigen::Vector3d back = frame.GeodeticToEnu(frame.EnuToGeodetic(enu));
      worst = std::max(worst, (back - enu).norm());
    }
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(worst, 1e-6);  // in fact micrometres
}

TEST(Geodesy, EnuDistancesAreExactNotFlatEarth) {
  // 10 km north along a meridian: the ENU chord is shorter than the ellipsoidal arc and the far
  // point drops below the tangent plane by ~ d^2 / (2 R) = 7.8 m; a flat-earth shortcut gets 0.
  const LocalEnuFrame frame({45.0, 7.0, 0.0});
  const double m = Wgs84::kSemiMajorAxisM * (1.0 - Wgs84::kEccentricitySquared) /
                   std::pow(1.0 - Wgs84::kEccentricitySquared * 0.5, 1.5);  // meridian radius at 45 deg
  const double dlat_deg = 10000.0 / m * 180.0 / 3.14159265358979323846;
  const Eigen::Vector3d p = frame.GeodeticToEnu({45.0 + dlat_deg, 7.0, 0.0});
  EXPECT_NEAR(p.x(), 0.0, 1e-6);
  EXPECT_NEAR(p.y(), 10000.0, 0.5);
  EXPECT_NEAR(p.z(), -10000.0 * 10000.0 / (2.0 * m), 0.05);
}

}  // namespace
}  // namespace rteb::hal
