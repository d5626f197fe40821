#include "models/earth.h"

#include <cmath>

#include <gtest/gtest.h>

#include "models/angle.h"
#include "tests/test_util.h"

namespace azt {
namespace {

TEST(Earth, EarthRateAtPoleAndEquator) {
  const Eigen::Vector3d eq = EarthRateNed(0.0);
  EXPECT_NEAR(eq.x(), kEarthRateRadPerS, 1e-20);
  EXPECT_NEAR(eq.z(), 0.0, 1e-20);
  const Eigen::Vector3d pole = EarthRateNed(kPi / 2);
  EXPECT_NEAR(pole.x(), 0.0, 1e-18);
  // North pole: the earth turns counter-clockwise seen from above, i.e. about
  // the up axis, which is -down.
  EXPECT_NEAR(pole.z(), -kEarthRateRadPerS, 1e-20);
  EXPECT_NEAR(EarthRateNed(-kPi / 2).z(), kEarthRateRadPerS, 1e-20);
  // Zurich: horizontal component 15.041 deg/h * cos(47.408 deg).
  const Eigen::Vector3d zh = EarthRateNed(DegToRad(47.408));
  EXPECT_NEAR(zh.norm(), kEarthRateRadPerS, 1e-20);
}

TEST(Earth, NormalGravityPublishedValues) {
  // WGS84 (NIMA TR8350.2): gamma_e = 9.7803253359, gamma_p = 9.8321849378.
  EXPECT_NEAR(NormalGravityMPerS2(0.0, 0.0), 9.7803253359, test::kGravityTolMPerS2);
  EXPECT_NEAR(NormalGravityMPerS2(kPi / 2, 0.0), 9.8321849378,
              test::kGravityTolMPerS2);
  // Somigliana's closed formula with the WGS84 constants k = 0.00193185265241
  // and e^2 = 0.00669437999013, independently of GeographicLib.
  for (double lat_deg : {10.0, 45.0, 47.408, 80.0}) {
    const double s2 = std::pow(std::sin(DegToRad(lat_deg)), 2);
    const double somigliana = 9.7803253359 * (1.0 + 0.00193185265241 * s2) /
                              std::sqrt(1.0 - 0.00669437999013 * s2);
    EXPECT_NEAR(NormalGravityMPerS2(DegToRad(lat_deg), 0.0), somigliana,
                test::kGravityTolMPerS2)
        << lat_deg;
  }
  // Free-air gradient about -3.086e-6 1/s^2.
  const double dg = NormalGravityMPerS2(0.8, 1000.0) - NormalGravityMPerS2(0.8, 0.0);
  EXPECT_NEAR(dg, -3.086e-3, 2e-5);
  const Eigen::Vector3d g = NormalGravityNed(0.8, 500.0);
  EXPECT_GT(g.z(), 9.7);
  EXPECT_NEAR(g.norm(), NormalGravityMPerS2(0.8, 500.0), 1e-12);
}

TEST(Earth, GeodeticEcefRoundTrip) {
  for (double lat_deg : {-89.999, -45.0, 0.0, 47.408, 89.999}) {
    for (double lon_deg : {-179.0, 0.0, 8.507, 179.9}) {
      const GeodeticPosition p{DegToRad(lat_deg), DegToRad(lon_deg), 560.0};
      const GeodeticPosition q = EcefToGeodetic(GeodeticToEcef(p));
      EXPECT_NEAR(q.latitude_rad, p.latitude_rad, 1e-12);
      EXPECT_NEAR(q.longitude_rad, p.longitude_rad, 1e-11);
      EXPECT_NEAR(q.height_m, p.height_m, 1e-6);
    }
  }
  const Eigen::Vector3d r = GeodeticToEcef({0.0, 0.0, 0.0});
  EXPECT_NEAR(r.x(), 6378137.0, 1e-6);
}

TEST(Earth, TransportRate) {
  // Driving north at 10 m/s at the equator turns the level frame about -east.
  const Eigen::Vector3d w = TransportRateNed(0.0, 0.0, 10.0, 0.0);
  EXPECT_NEAR(w.y(), -10.0 / MeridianRadiusM(0.0), 1e-18);
  EXPECT_NEAR(MeridianRadiusM(0.0), 6335439.327, 1e-3);
  EXPECT_NEAR(PrimeVerticalRadiusM(0.0), 6378137.0, 1e-6);
  EXPECT_EQ(TransportRateNed(0.5, 0.0, 0.0, 0.0).norm(), 0.0);
}

}  // namespace
}  // namespace azt
