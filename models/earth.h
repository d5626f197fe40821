// Earth model: WGS84 ellipsoid and normal gravity through GeographicLib,
// earth rotation and transport rate in the NED navigation frame n.
//
// Latitudes and longitudes in radians inside (degrees only at the edges),
// heights above the ellipsoid in metres, rates in rad/s.
#ifndef AZT_MODELS_EARTH_H_
#define AZT_MODELS_EARTH_H_

#include <Eigen/Core>

namespace azt {

// WGS84 / IERS earth rotation rate (rad/s), as fixed in docs/conventions.md.
constexpr double kEarthRateRadPerS = 7.292115e-5;

struct GeodeticPosition {
  double latitude_rad = 0.0;
  double longitude_rad = 0.0;
  double height_m = 0.0;  // above the WGS84 ellipsoid
};

// Earth rate in NED: omega_ie_n = w (cos phi, 0, -sin phi). The paper's eq.
// (2) writes +w sin phi, which belongs to an up-pointing third axis.
template <typename T>
Eigen::Matrix<T, 3, 1> EarthRateNed(const T& latitude_rad) {
  using std::cos;
  using std::sin;
  return Eigen::Matrix<T, 3, 1>(T(kEarthRateRadPerS) * cos(latitude_rad), T(0),
                                T(-kEarthRateRadPerS) * sin(latitude_rad));
}

// WGS84 geodetic <-> earth-centred earth-fixed (metres).
Eigen::Vector3d GeodeticToEcef(const GeodeticPosition& p);
GeodeticPosition EcefToGeodetic(const Eigen::Vector3d& r_e_m);

// The point at local east-north-up offset enu_m (metres) from origin, exact
// through ECEF: r = r_origin + C_e_l enu, C_e_l the columns east, north, up
// of the origin in ECEF (the construction of sim/trajectory.cc).
GeodeticPosition LocalEnuToGeodetic(const GeodeticPosition& origin,
                                    const Eigen::Vector3d& enu_m);

// Meridian radius of curvature M and prime-vertical radius N (metres).
double MeridianRadiusM(double latitude_rad);
double PrimeVerticalRadiusM(double latitude_rad);

// Normal gravity vector in NED (m/s^2); its north component (from the
// curvature of the normal plumb line above the ellipsoid) is kept.
Eigen::Vector3d NormalGravityNed(double latitude_rad, double height_m);

// Magnitude of WGS84 normal gravity (m/s^2) at a latitude and ellipsoidal
// height (GeographicLib::NormalGravity, valid from the surface to low orbit).
double NormalGravityMPerS2(double latitude_rad, double height_m);

// Transport rate omega_en_n of a platform moving at v_north, v_east over the
// ellipsoid (Jekeli 2001, eq. 4.76):
//   ( v_e / (N + h), -v_n / (M + h), -v_e tan(phi) / (N + h) ).
Eigen::Vector3d TransportRateNed(double latitude_rad, double height_m,
                                 double v_north_m_s, double v_east_m_s);

}  // namespace azt

#endif  // AZT_MODELS_EARTH_H_
