// Rotations: z-y-x Euler angles, rotation matrices, quaternions and the
// exponential / logarithm maps of SO(3). Frames and angle conventions are
// those of models/conventions.h. Everything that a cost functor may need is
// templated on the scalar so that it also runs on ceres::Jet.
#ifndef AZT_MODELS_ROTATION_H_
#define AZT_MODELS_ROTATION_H_

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace azt {

template <typename T>
using Vector3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Matrix3 = Eigen::Matrix<T, 3, 3>;

// Aerospace z-y-x Euler angles of the forward-right-down body frame b in the
// north-east-down frame n (conventions.h). Radians.
struct EulerZyx {
  double roll_rad = 0.0;   // eta
  double pitch_rad = 0.0;  // chi
  double yaw_rad = 0.0;    // alpha, heading clockwise from north
};

// Skew-symmetric matrix: Skew(a) * b = a x b.
template <typename T>
Matrix3<T> Skew(const Vector3<T>& a) {
  Matrix3<T> s;
  s << T(0), -a(2), a(1), a(2), T(0), -a(0), -a(1), a(0), T(0);
  return s;
}

// Active rotations about the coordinate axes by the angle in radians.
// Jekeli's frame rotation R1(t) equals RotX(-t), likewise R2, R3.
template <typename T>
Matrix3<T> RotX(const T& angle_rad) {
  using std::cos;
  using std::sin;
  const T c = cos(angle_rad), s = sin(angle_rad);
  Matrix3<T> r;
  r << T(1), T(0), T(0), T(0), c, -s, T(0), s, c;
  return r;
}
template <typename T>
Matrix3<T> RotY(const T& angle_rad) {
  using std::cos;
  using std::sin;
  const T c = cos(angle_rad), s = sin(angle_rad);
  Matrix3<T> r;
  r << c, T(0), s, T(0), T(1), T(0), -s, T(0), c;
  return r;
}
template <typename T>
Matrix3<T> RotZ(const T& angle_rad) {
  using std::cos;
  using std::sin;
  const T c = cos(angle_rad), s = sin(angle_rad);
  Matrix3<T> r;
  r << c, -s, T(0), s, c, T(0), T(0), T(0), T(1);
  return r;
}

// C_n_b = R3(-yaw) R2(-pitch) R1(-roll) = Rz(yaw) Ry(pitch) Rx(roll)
// (paper eq. 2 with the seed's typo corrected; Jekeli 2001).
template <typename T>
Matrix3<T> EulerToRotation(const T& roll_rad, const T& pitch_rad,
                           const T& yaw_rad) {
  return RotZ(yaw_rad) * RotY(pitch_rad) * RotX(roll_rad);
}
inline Eigen::Matrix3d EulerToRotation(const EulerZyx& e) {
  return EulerToRotation(e.roll_rad, e.pitch_rad, e.yaw_rad);
}

// Inverse of EulerToRotation for a proper rotation C_n_b. Pitch is in
// [-pi/2, pi/2], roll and yaw in (-pi, pi]. At gimbal lock (|pitch| = pi/2)
// roll is set to 0 and the whole rotation about the vertical goes to yaw.
inline EulerZyx RotationToEuler(const Eigen::Matrix3d& C_n_b) {
  EulerZyx e;
  const double s_pitch = std::clamp(-C_n_b(2, 0), -1.0, 1.0);
  e.pitch_rad = std::asin(s_pitch);
  const double c_pitch_sq = C_n_b(2, 1) * C_n_b(2, 1) + C_n_b(2, 2) * C_n_b(2, 2);
  if (c_pitch_sq > 1e-24) {
    e.roll_rad = std::atan2(C_n_b(2, 1), C_n_b(2, 2));
    e.yaw_rad = std::atan2(C_n_b(1, 0), C_n_b(0, 0));
  } else {
    e.roll_rad = 0.0;
    e.yaw_rad = std::atan2(-C_n_b(0, 1), C_n_b(1, 1));
  }
  return e;
}

// Heading of the platform: azimuth of the horizontal projection of body x,
// clockwise from north, in (-pi, pi].
inline double HeadingRad(const Eigen::Matrix3d& C_n_b) {
  return std::atan2(C_n_b(1, 0), C_n_b(0, 0));
}

inline Eigen::Quaterniond EulerToQuaternion(const EulerZyx& e) {
  return Eigen::Quaterniond(
             Eigen::AngleAxisd(e.yaw_rad, Eigen::Vector3d::UnitZ())) *
         Eigen::Quaterniond(
             Eigen::AngleAxisd(e.pitch_rad, Eigen::Vector3d::UnitY())) *
         Eigen::Quaterniond(
             Eigen::AngleAxisd(e.roll_rad, Eigen::Vector3d::UnitX()));
}
inline EulerZyx QuaternionToEuler(const Eigen::Quaterniond& q_n_b) {
  return RotationToEuler(q_n_b.normalized().toRotationMatrix());
}

// Exponential map so(3) -> SO(3): rotation vector phi (rad) to the matrix
// exp([phi]x) (Rodrigues). Below |phi|^2 = 1e-10 the second-order Taylor
// series is used; its truncation error is O(|phi|^3) < 1e-15.
template <typename T>
Matrix3<T> ExpSO3(const Vector3<T>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta_sq = phi.squaredNorm();
  const Matrix3<T> K = Skew(phi);
  if (theta_sq < T(1e-10)) {
    return Matrix3<T>::Identity() + K + T(0.5) * K * K;
  }
  const T theta = sqrt(theta_sq);
  return Matrix3<T>::Identity() + (sin(theta) / theta) * K +
         ((T(1) - cos(theta)) / theta_sq) * K * K;
}

// Quaternion of a rotation vector, the exponential map onto unit
// quaternions. Small-angle branch as in ExpSO3.
template <typename T>
Eigen::Quaternion<T> ExpQuaternion(const Vector3<T>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta_sq = phi.squaredNorm();
  if (theta_sq < T(1e-10)) {
    const Vector3<T> v = T(0.5) * phi;
    return Eigen::Quaternion<T>(T(1) - theta_sq / T(8), v(0), v(1), v(2));
  }
  const T theta = sqrt(theta_sq);
  const T k = sin(T(0.5) * theta) / theta;
  return Eigen::Quaternion<T>(cos(T(0.5) * theta), k * phi(0), k * phi(1),
                              k * phi(2));
}

// Logarithm map of a unit quaternion: rotation vector in [0, pi] of angle.
// q and -q give the same result. Small-angle branch: phi = 2 v / w
// (1 - |v|^2 / (3 w^2)), exact to O(|v|^5).
template <typename T>
Vector3<T> LogQuaternion(const Eigen::Quaternion<T>& q_in) {
  using std::atan2;
  using std::sqrt;
  Eigen::Quaternion<T> q = q_in;
  if (q.w() < T(0)) q.coeffs() = -q.coeffs();
  const Vector3<T> v = q.vec();
  const T n_sq = v.squaredNorm();
  if (n_sq < T(1e-12)) {
    const T w = q.w();
    return (T(2) / w) * (T(1) - n_sq / (T(3) * w * w)) * v;
  }
  const T n = sqrt(n_sq);
  return (T(2) * atan2(n, q.w()) / n) * v;
}

// Quaternion of a rotation matrix (Shepperd's method: the branch with the
// largest diagonal term keeps the square root away from zero).
template <typename T>
Eigen::Quaternion<T> RotationToQuaternion(const Matrix3<T>& R) {
  using std::sqrt;
  const T tr = R(0, 0) + R(1, 1) + R(2, 2);
  T w, x, y, z;
  if (tr > R(0, 0) && tr > R(1, 1) && tr > R(2, 2)) {
    const T s = sqrt(tr + T(1)) * T(2);  // 4w
    w = T(0.25) * s;
    x = (R(2, 1) - R(1, 2)) / s;
    y = (R(0, 2) - R(2, 0)) / s;
    z = (R(1, 0) - R(0, 1)) / s;
  } else if (R(0, 0) > R(1, 1) && R(0, 0) > R(2, 2)) {
    const T s = sqrt(T(1) + R(0, 0) - R(1, 1) - R(2, 2)) * T(2);  // 4x
    w = (R(2, 1) - R(1, 2)) / s;
    x = T(0.25) * s;
    y = (R(0, 1) + R(1, 0)) / s;
    z = (R(0, 2) + R(2, 0)) / s;
  } else if (R(1, 1) > R(2, 2)) {
    const T s = sqrt(T(1) + R(1, 1) - R(0, 0) - R(2, 2)) * T(2);  // 4y
    w = (R(0, 2) - R(2, 0)) / s;
    x = (R(0, 1) + R(1, 0)) / s;
    y = T(0.25) * s;
    z = (R(1, 2) + R(2, 1)) / s;
  } else {
    const T s = sqrt(T(1) + R(2, 2) - R(0, 0) - R(1, 1)) * T(2);  // 4z
    w = (R(1, 0) - R(0, 1)) / s;
    x = (R(0, 2) + R(2, 0)) / s;
    y = (R(1, 2) + R(2, 1)) / s;
    z = T(0.25) * s;
  }
  return Eigen::Quaternion<T>(w, x, y, z);
}

// Logarithm map SO(3) -> so(3): the rotation vector (angle in [0, pi]).
template <typename T>
Vector3<T> LogSO3(const Matrix3<T>& R) {
  return LogQuaternion(RotationToQuaternion(R));
}

// Euler-angle rate matrix of Jekeli (2001, p. 112), paper eq. (1) with the
// (3,3) entry cos(eta) sec(chi):
//   d/dt (eta, chi, alpha) = E(eta, chi) * omega_nb_b.
// Singular at chi = +-pi/2.
template <typename T>
Matrix3<T> EulerRateMatrix(const T& roll_rad, const T& pitch_rad) {
  using std::cos;
  using std::sin;
  using std::tan;
  const T se = sin(roll_rad), ce = cos(roll_rad);
  const T tc = tan(pitch_rad), sec = T(1) / cos(pitch_rad);
  Matrix3<T> E;
  E << T(1), se * tc, ce * tc, T(0), ce, -se, T(0), se * sec, ce * sec;
  return E;
}

// Inverse of EulerRateMatrix: omega_nb_b = Einv(eta, chi) * d/dt(eta, chi,
// alpha). Defined everywhere.
template <typename T>
Matrix3<T> EulerRateMatrixInverse(const T& roll_rad, const T& pitch_rad) {
  using std::cos;
  using std::sin;
  const T se = sin(roll_rad), ce = cos(roll_rad);
  const T sc = sin(pitch_rad), cc = cos(pitch_rad);
  Matrix3<T> Einv;
  Einv << T(1), T(0), -sc, T(0), ce, se * cc, T(0), -se, ce * cc;
  return Einv;
}

// The navigation frame's rotation over one sample, Exp(-[omega_in_n]x dt)
// = ExpSO3(-omega_in_n * dt), remembered for a few (omega, dt): a log's
// time steps take only a few distinct values (the rounding of its time
// stamps), so most samples reuse a matrix instead of a sine and cosine.
// Of() returns exactly ExpSO3(Eigen::Vector3d(-omega_in_n * dt)) for the
// same bits of omega_in_n and dt.
class NavigationFrameSteps {
 public:
  const Eigen::Matrix3d& Of(const Eigen::Vector3d& omega_in_n, double dt) {
    std::uint64_t dt_bits;
    std::memcpy(&dt_bits, &dt, sizeof dt_bits);
    Entry& e = entries_[(dt_bits * 0x9E3779B97F4A7C15ull) >> 60];
    if (!e.used || std::memcmp(&e.dt, &dt, sizeof dt) != 0 ||
        std::memcmp(e.omega.data(), omega_in_n.data(), sizeof e.omega) != 0) {
      e.used = true;
      e.dt = dt;
      e.omega = omega_in_n;
      e.rotation = ExpSO3(Eigen::Vector3d(-omega_in_n * dt));
    }
    return e.rotation;
  }

 private:
  struct Entry {
    bool used = false;
    double dt = 0.0;
    Eigen::Vector3d omega = Eigen::Vector3d::Zero();
    Eigen::Matrix3d rotation;
  };
  std::array<Entry, 16> entries_;
};

}  // namespace azt

#endif  // AZT_MODELS_ROTATION_H_
