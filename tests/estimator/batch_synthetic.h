// Synthetic shaft sets for the batch-estimator tests: a known attitude
// history C_n_b(t) (static at TOP, a ride that turns and tilts, static at
// BOTTOM, optionally back to TOP), gyro samples that are the exact body
// increments of that history including earth rotation, accelerometers from
// the tilt, AC readings from models/ac_observation.h at the true attitude.
// Errors (bias, scale, white noise, AC noise) are added on request.
#ifndef AZT_TESTS_ESTIMATOR_BATCH_SYNTHETIC_H_
#define AZT_TESTS_ESTIMATOR_BATCH_SYNTHETIC_H_

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "estimator/set_data.h"
#include "models/ac_observation.h"
#include "models/angle.h"
#include "models/conventions.h"
#include "models/earth.h"
#include "models/imu_noise.h"
#include "models/rotation.h"

namespace azt {
namespace test {

struct SyntheticConfig {
  double rate_hz = 100.0;
  double latitude_deg = 47.408;
  double static_s = 70.0;
  double ride_s = 30.0;
  bool back_to_top = false;  // top-bottom-top
  EulerZyx top{DegToRad(0.3), DegToRad(-0.2), GonToRad(37.0)};
  EulerZyx bottom{DegToRad(-0.25), DegToRad(0.15), GonToRad(237.5)};
  double ride_roll_bump_rad = DegToRad(3.0);  // tilt during the ride
  Eigen::Vector3d bias_c_deg_per_h{1.2, -0.7, 0.9};
  Eigen::Vector3d scale{0.0, 0.0, 0.0};
  double arw_deg_per_h_per_sqrt_hz = 0.55;
  double accel_noise_mg_per_sqrt_hz = 0.12;
  double bias_offset_deg_per_h = 2.0;  // campaign's switch-on bound (prior)
  double ac_sigma_mgon = 0.5;
  int readings_per_period = 4;
  double delta_gon = 100.4321;
  double epsilon_mgon = 0.0;
  double o_top_gon = 12.34567;
  double o_bottom_gon = 321.98765;
  bool gyro_noise = true;
  bool accel_noise = true;
  bool ac_noise = true;
  // A first-order settle in yaw after ride k (k = 0: into BOTTOM, 1: into
  // TOP2): from the ride's end t_k on, yaw += A_k (1 - exp(-(t - t_k) /
  // tau_k)), the rate jumping to A_k / tau_k (signed degrees; 0: none).
  double settle_deg[2] = {0.0, 0.0};
  double settle_tau_s[2] = {2.0, 2.0};
  unsigned seed = 1;
};

// The yaw the settle after ride k has added by time t (rad).
inline double SyntheticSettleRad(const SyntheticConfig& c, int k,
                                 double t_end_s, double t) {
  if (c.settle_deg[k] == 0.0 || t <= t_end_s) return 0.0;
  return DegToRad(c.settle_deg[k]) *
         (1.0 - std::exp(-(t - t_end_s) / c.settle_tau_s[k]));
}

// Attitude of the synthetic trajectory at time t.
inline Eigen::Matrix3d SyntheticAttitude(const SyntheticConfig& c, double t) {
  auto blend = [](const EulerZyx& a, const EulerZyx& b, double u, double bump) {
    const double w = 0.5 * (1.0 - std::cos(kPi * u));
    return EulerToRotation(
        a.roll_rad + w * (b.roll_rad - a.roll_rad) + bump * std::sin(kPi * u),
        a.pitch_rad + w * (b.pitch_rad - a.pitch_rad),
        a.yaw_rad + w * (b.yaw_rad - a.yaw_rad));
  };
  const double s = c.static_s, r = c.ride_s;
  if (t <= s) return EulerToRotation(c.top);
  if (t < s + r)
    return blend(c.top, c.bottom, (t - s) / r, c.ride_roll_bump_rad);
  // Yaw about the vertical of the navigation frame: a rotation about a
  // fixed body axis while roll and pitch stay.
  EulerZyx bottom = c.bottom;
  bottom.yaw_rad += SyntheticSettleRad(c, 0, s + r, std::min(t, 2 * s + r));
  if (!c.back_to_top || t <= 2 * s + r) return EulerToRotation(bottom);
  if (t < 2 * s + 2 * r) {
    EulerZyx top2 = c.top;
    top2.yaw_rad += 2.0 * kPi;  // keep turning the same way
    return blend(bottom, top2, (t - 2 * s - r) / r, -c.ride_roll_bump_rad);
  }
  EulerZyx top2 = c.top;
  top2.yaw_rad += SyntheticSettleRad(c, 1, 2 * s + 2 * r, t);
  return EulerToRotation(top2);
}

inline double SyntheticDurationS(const SyntheticConfig& c) {
  return c.back_to_top ? 3 * c.static_s + 2 * c.ride_s
                       : 2 * c.static_s + c.ride_s;
}

inline SetData MakeSyntheticSet(const SyntheticConfig& c,
                                const std::string& name) {
  std::mt19937_64 rng(c.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  SetData set;
  set.name = name;
  set.rate_hz = c.rate_hz;
  const double dt = 1.0 / c.rate_hz;
  const double lat = DegToRad(c.latitude_deg);
  const Eigen::Vector3d w_ie_n = EarthRateNed(lat);
  const Eigen::Matrix3d E = ExpSO3(Eigen::Vector3d(w_ie_n * dt));
  const double g = 9.80665;
  const std::size_t n = static_cast<std::size_t>(
                            std::llround(SyntheticDurationS(c) * c.rate_hz)) +
                        1;
  const double sigma_gyro =
      WhiteRateSigmaPerSampleRadPerS(c.arw_deg_per_h_per_sqrt_hz, c.rate_hz);
  const double sigma_accel =
      MgToMPerS2(c.accel_noise_mg_per_sqrt_hz) * std::sqrt(c.rate_hz);
  const Eigen::Vector3d bias_c = c.bias_c_deg_per_h * DegPerHToRadPerS(1.0);
  Eigen::Matrix3d C_next = SyntheticAttitude(c, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = i * dt;
    const Eigen::Matrix3d C = C_next;
    C_next = SyntheticAttitude(c, (i + 1) * dt);
    // Exact body increment: dR_b = C(t)^T Exp(w_ie dt) C(t + dt).
    const Eigen::Vector3d w_b =
        LogSO3(Matrix3<double>(C.transpose() * E * C_next)) / dt;
    const Eigen::Vector3d w_c = CaseToBody() * w_b;
    ImuSample s;
    s.time_s = t;
    s.omega_ib_c_rad_s =
        (Eigen::Vector3d::Ones() + c.scale).cwiseProduct(w_c) + bias_c;
    if (c.gyro_noise) {
      for (int k = 0; k < 3; ++k)
        s.omega_ib_c_rad_s(k) += sigma_gyro * n01(rng);
    }
    s.f_ib_c_m_s2 = CaseToBody() * C.transpose() * Eigen::Vector3d(0, 0, -g);
    if (c.accel_noise) {
      for (int k = 0; k < 3; ++k) s.f_ib_c_m_s2(k) += sigma_accel * n01(rng);
    }
    s.status = kKvhStatusValid;
    set.samples.push_back(s);
  }
  // Static periods (a small margin keeps them inside the rest).
  std::vector<std::pair<double, double>> rest = {
      {0.0, c.static_s}, {c.static_s + c.ride_s, 2 * c.static_s + c.ride_s}};
  if (c.back_to_top)
    rest.push_back({2 * c.static_s + 2 * c.ride_s, SyntheticDurationS(c)});
  for (const auto& [t0, t1] : rest) {
    StaticPeriod p;
    p.t0_s = t0;
    p.t1_s = t1;
    p.begin = static_cast<std::size_t>(std::ceil(t0 * c.rate_hz - 1e-9));
    p.end = std::min<std::size_t>(
        n, static_cast<std::size_t>(std::floor(t1 * c.rate_hz + 1e-9)) + 1);
    set.static_periods.push_back(p);
  }
  // AC readings.
  const double delta = GonToRad(c.delta_gon), eps = MgonToRad(c.epsilon_mgon);
  for (std::size_t p = 0; p < set.static_periods.size(); ++p) {
    const bool top = p != 1;
    const std::string station = top ? (p == 0 ? "TOP" : "TOP2") : "BOTTOM";
    const double o = GonToRad(top ? c.o_top_gon : c.o_bottom_gon);
    const auto& sp = set.static_periods[p];
    for (int k = 0; k < c.readings_per_period; ++k) {
      AcObservation a;
      a.station = station;
      a.time_s =
          sp.t0_s + (k + 1) * (sp.t1_s - sp.t0_s) / (c.readings_per_period + 1);
      a.v_rad = GonToRad(100.0 + 0.3 * (k % 2 ? 1 : -1));
      double azimuth = 0.0;
      AutocollimationAzimuth(SyntheticAttitude(c, a.time_s), delta, eps,
                             a.v_rad, &azimuth);
      double hz = azimuth - o;
      if (c.ac_noise) hz += MgonToRad(c.ac_sigma_mgon) * n01(rng);
      a.hz_rad = WrapRad0To2Pi(hz);
      a.period = static_cast<int>(p);
      a.source_file = name + "_tps.txt";
      a.source_line = static_cast<int>(set.ac.size()) + 1;
      set.ac.push_back(a);
    }
  }
  return set;
}

inline CampaignData MakeSyntheticCampaign(const SyntheticConfig& c,
                                          int num_sets = 1) {
  CampaignData cd;
  cd.name = "synthetic.yaml";
  cd.site.latitude_rad = DegToRad(c.latitude_deg);
  cd.site.height_m = 500.0;
  cd.imu.arw_deg_per_h_per_sqrt_hz = c.arw_deg_per_h_per_sqrt_hz;
  cd.imu.bias_instability_deg_per_h = 0.025;
  cd.imu.bias_offset_deg_per_h = c.bias_offset_deg_per_h;
  cd.imu.accel_noise_mg_per_sqrt_hz = c.accel_noise_mg_per_sqrt_hz;
  cd.imu.accel_bias_mg = 0.05;
  cd.ac_sigma_rad = MgonToRad(c.ac_sigma_mgon);
  cd.delta_rad = GonToRad(c.delta_gon);
  cd.epsilon_rad = MgonToRad(c.epsilon_mgon);
  cd.stations.push_back({"TOP", true, GonToRad(c.o_top_gon), 0.0});
  cd.stations.push_back({"BOTTOM", false, 0.0, 0.0});
  if (c.back_to_top) cd.stations.push_back({"TOP2", false, 0.0, 0.0});
  for (int k = 0; k < num_sets; ++k) {
    SyntheticConfig ck = c;
    ck.seed = c.seed * 1000 + k;
    cd.sets.push_back(MakeSyntheticSet(ck, "set" + std::to_string(k + 1)));
  }
  return cd;
}

}  // namespace test
}  // namespace azt

#endif  // AZT_TESTS_ESTIMATOR_BATCH_SYNTHETIC_H_
