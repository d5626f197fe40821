// Angle units and wrapping. Radians inside, gon/mgon/degrees at the edges
// (400 gon = 360 deg, 1 mgon = 1e-3 gon = 3.24 arcsec). See conventions.h.
#ifndef AZT_MODELS_ANGLE_H_
#define AZT_MODELS_ANGLE_H_

#include <cmath>
#include <vector>

namespace azt {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadPerDeg = kPi / 180.0;
constexpr double kRadPerGon = kPi / 200.0;
constexpr double kRadPerMgon = kRadPerGon * 1e-3;
constexpr double kSecondsPerHour = 3600.0;

constexpr double DegToRad(double deg) { return deg * kRadPerDeg; }
constexpr double RadToDeg(double rad) { return rad / kRadPerDeg; }
constexpr double GonToRad(double gon) { return gon * kRadPerGon; }
constexpr double RadToGon(double rad) { return rad / kRadPerGon; }
constexpr double MgonToRad(double mgon) { return mgon * kRadPerMgon; }
constexpr double RadToMgon(double rad) { return rad / kRadPerMgon; }
constexpr double GonToDeg(double gon) { return gon * 0.9; }
constexpr double DegToGon(double deg) { return deg / 0.9; }
constexpr double GonToMgon(double gon) { return gon * 1e3; }
constexpr double MgonToGon(double mgon) { return mgon * 1e-3; }

// Wraps to [0, period). NaN stays NaN.
inline double WrapToPositive(double x, double period) {
  double r = std::fmod(x, period);
  if (r < 0.0) r += period;
  if (r >= period) r -= period;  // -tiny + period rounds to period
  return r;
}

// Wraps to (-period/2, period/2]. NaN stays NaN.
inline double WrapToSymmetric(double x, double period) {
  double r = WrapToPositive(x, period);  // [0, period)
  if (r > 0.5 * period) r -= period;
  return r;
}

inline double WrapGon0To400(double gon) { return WrapToPositive(gon, 400.0); }
inline double WrapGonSymmetric(double gon) {
  return WrapToSymmetric(gon, 400.0);
}
inline double WrapRad0To2Pi(double rad) {
  return WrapToPositive(rad, 2.0 * kPi);
}
inline double WrapRadSymmetric(double rad) {
  return WrapToSymmetric(rad, 2.0 * kPi);
}

// Circular mean of angles (rad): the direction of the sum of their unit
// vectors, in (-pi, pi]; immune to the wrap at 0 / 2 pi.
inline double CircularMeanRad(const std::vector<double>& angles_rad) {
  double sum_sin = 0.0, sum_cos = 0.0;
  for (double a : angles_rad) {
    sum_sin += std::sin(a);
    sum_cos += std::cos(a);
  }
  return std::atan2(sum_sin, sum_cos);
}

// Smallest signed difference a - b in radians, in [-pi, pi]. Templated so
// that cost functors can use it on ceres::Jet (atan2 of sin and cos is
// smooth everywhere except the antipode).
template <typename T>
T AngleDifferenceRad(const T& a, const T& b) {
  using std::atan2;
  using std::cos;
  using std::sin;
  const T d = a - b;
  return atan2(sin(d), cos(d));
}

}  // namespace azt

#endif  // AZT_MODELS_ANGLE_H_
