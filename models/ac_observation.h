// Autocollimation observation model of the GAP1 prism (docs/conventions.md).
//
// The GAP1 returns the beam when the total station's line of sight d is
// perpendicular to the prism's long edge e. In case axes (x fwd, y left,
// z up) the edge is
//   e_c = (sin(delta) cos(eps), cos(delta) cos(eps), sin(eps)),
// delta the IMU-to-GAP1 offset (docs/conventions.md: Hz + o = heading + delta when level)
// and eps the small tilt of the edge. In east-north-up the line of sight at
// azimuth A and zenith angle V is d = (sin V sin A, sin V cos A, cos V), and
// d . e_l = 0 gives
//   A = beta + arccos(-cot(V) e_U / |e_h|),
// beta the azimuth of the horizontal part e_h of e_l and e_U its up
// component; of the two roots, about 200 gon apart, this one is nearest
// heading + delta. Level and V = 100 gon it reduces to A = heading + delta.
//
// Everything is templated so that the batch adjustment can differentiate it
// with ceres::Jet.
#ifndef AZT_MODELS_AC_OBSERVATION_H_
#define AZT_MODELS_AC_OBSERVATION_H_

#include <cmath>

#include <Eigen/Core>

#include "models/rotation.h"

namespace azt {

// GAP1 edge direction in the case frame c.
template <typename T>
Vector3<T> Gap1EdgeCase(const T& delta_rad, const T& epsilon_rad) {
  using std::cos;
  using std::sin;
  return Vector3<T>(sin(delta_rad) * cos(epsilon_rad),
                    cos(delta_rad) * cos(epsilon_rad), sin(epsilon_rad));
}

// Azimuth (rad, clockwise from north, not wrapped) of the line of sight in
// autocollimation, for the platform attitude C_n_b (NED, forward-right-down
// body), the misalignment (delta, eps) and the zenith angle V of the line
// of sight. Returns false when no line of sight at this V can be
// perpendicular to the edge (|cot V e_U| > |e_h|: the edge is steeper than
// the sight line can follow), which for a near-level platform means a wrong
// zenith angle.
template <typename T>
bool AutocollimationAzimuth(const Matrix3<T>& C_n_b, const T& delta_rad,
                            const T& epsilon_rad, const T& zenith_rad,
                            T* azimuth_rad) {
  using std::acos;
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const Vector3<T> e_c = Gap1EdgeCase(delta_rad, epsilon_rad);
  // Case -> body: diag(1, -1, -1).
  const Vector3<T> e_b(e_c(0), -e_c(1), -e_c(2));
  const Vector3<T> e_n = C_n_b * e_b;  // north, east, down
  const T e_east = e_n(1), e_north = e_n(0), e_up = -e_n(2);
  const T e_h = sqrt(e_east * e_east + e_north * e_north);
  const T beta = atan2(e_east, e_north);
  const T arg = -(cos(zenith_rad) / sin(zenith_rad)) * e_up / e_h;
  if (!(arg >= T(-1) && arg <= T(1))) return false;
  *azimuth_rad = beta + acos(arg);
  return true;
}

}  // namespace azt

#endif  // AZT_MODELS_AC_OBSERVATION_H_
