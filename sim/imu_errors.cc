#include "sim/imu_errors.h"

#include <glog/logging.h>

#include <cmath>

#include "models/angle.h"
#include "models/imu_noise.h"

namespace azt {
namespace {

// Stream ids of seed_seq (never renumber: the bytes of every seed depend on
// them).
enum Stream : std::uint32_t {
  kWhite = 1,
  kInstability = 2,
  kVibration = 3,
  kAccelWhite = 4,
  kAccelVibration = 5,
  kBiasOffset = 6,
  kAccelBias = 7,
  kScale = 8,
  kMisalignment = 9,
};
// What the set word of a stream refers to.
constexpr std::uint32_t kInstrumentTag = 0;  // per seed, all sets
std::uint32_t SetTag(int set_index) {
  return static_cast<std::uint32_t>(set_index) + 1;
}

}  // namespace

NormalRng::NormalRng(std::uint64_t seed, std::uint32_t a, std::uint32_t b,
                     std::uint32_t c, std::uint32_t d) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed & 0xffffffffu),
                    static_cast<std::uint32_t>(seed >> 32),
                    a,
                    b,
                    c,
                    d};
  engine_.Seed(seq);
}

GaussMarkov::GaussMarkov(double sigma, double tau_s, double dt_s)
    : sigma_(sigma),
      phi_(std::exp(-dt_s / tau_s)),
      // sigma sqrt(1 - phi^2), with expm1 for accuracy when dt << tau.
      drive_(sigma * std::sqrt(-std::expm1(-2.0 * dt_s / tau_s))) {}

Biquad Biquad::ButterworthLowPass(double cutoff_hz, double rate_hz) {
  const double k = std::tan(kPi * cutoff_hz / rate_hz);
  const double norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
  Biquad q;
  q.b0 = k * k * norm;
  q.b1 = 2.0 * q.b0;
  q.b2 = q.b0;
  q.a1 = 2.0 * (k * k - 1.0) * norm;
  q.a2 = (1.0 - std::sqrt(2.0) * k + k * k) * norm;
  return q;
}

Biquad Biquad::ButterworthHighPass(double cutoff_hz, double rate_hz) {
  const double k = std::tan(kPi * cutoff_hz / rate_hz);
  const double norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
  Biquad q;
  q.b0 = norm;
  q.b1 = -2.0 * norm;
  q.b2 = norm;
  q.a1 = 2.0 * (k * k - 1.0) * norm;
  q.a2 = (1.0 - std::sqrt(2.0) * k + k * k) * norm;
  return q;
}

double GaussMarkovSigmaPerBi() {
  return kFlickerAllanFloorFactor / kGaussMarkovAllanPeakFactor;
}

ImuErrorGenerator::ImuErrorGenerator(const ScenarioImu& imu, double rate_hz,
                                     std::uint64_t seed, int set_index,
                                     bool new_switch_on_per_set)
    : on_(imu.errors) {
  CHECK_GT(rate_hz, 0.0);
  CHECK_GE(set_index, 0);
  const ImuErrorModel& m = imu.model;
  const double dt_s = 1.0 / rate_hz;
  const std::uint32_t noise_tag = SetTag(set_index);
  const std::uint32_t switch_on_tag =
      new_switch_on_per_set ? SetTag(set_index) : SetTag(0);

  white_sigma_rad_s_ =
      WhiteRateSigmaPerSampleRadPerS(m.arw_deg_per_h_per_sqrt_hz, rate_hz);
  accel_white_sigma_m_s2_ =
      MgToMPerS2(m.accel_noise_mg_per_sqrt_hz) * std::sqrt(rate_hz);
  const VibrationModel& vib = imu.vibration;
  vib_sigma_rad_s_ =
      WhiteRateSigmaPerSampleRadPerS(vib.gyro_deg_per_h_per_sqrt_hz, rate_hz);
  avib_sigma_m_s2_ = MgToMPerS2(vib.accel_mg_per_sqrt_hz) * std::sqrt(rate_hz);
  vib_high_pass_ = vib.band_low_hz > 0.0;
  vib_low_pass_ = vib.band_high_hz > 0.0 && vib.band_high_hz < 0.45 * rate_hz;

  const double bi_rad_s = DegPerHToRadPerS(m.bias_instability_deg_per_h);
  const double bound_rad_s = DegPerHToRadPerS(m.bias_offset_deg_per_h);
  for (std::uint32_t k = 0; k < 3; ++k) {
    Axis axis{NormalRng(seed, 0, noise_tag, k, kWhite),
              NormalRng(seed, 0, noise_tag, k, kInstability),
              NormalRng(seed, 0, noise_tag, k, kVibration),
              NormalRng(seed, 0, noise_tag, k, kAccelWhite),
              NormalRng(seed, 0, noise_tag, k, kAccelVibration),
              {},
              {},
              {},
              {},
              {}};
    if (bi_rad_s > 0.0) {
      if (m.bias_correlation_time_s > 0.0) {
        axis.bias_terms.emplace_back(GaussMarkovSigmaPerBi() * bi_rad_s,
                                     m.bias_correlation_time_s, dt_s);
      } else {
        const double d = std::log(10.0) / kFlickerComponentsPerDecade;
        const double sigma_i = bi_rad_s * std::sqrt(d / kPi);
        for (int i = 0; i < kFlickerComponents; ++i) {
          const double tau_s =
              kFlickerTauMinS * std::pow(10.0, i / kFlickerComponentsPerDecade);
          axis.bias_terms.emplace_back(sigma_i, tau_s, dt_s);
        }
      }
      for (GaussMarkov& g : axis.bias_terms) g.Start(axis.instability.Normal());
    }
    if (vib_high_pass_) {
      axis.vib_hp = Biquad::ButterworthHighPass(vib.band_low_hz, rate_hz);
      axis.avib_hp = axis.vib_hp;
    }
    if (vib_low_pass_) {
      axis.vib_lp = Biquad::ButterworthLowPass(vib.band_high_hz, rate_hz);
      axis.avib_lp = axis.vib_lp;
    }
    axes_.push_back(std::move(axis));

    // Switch-on draws (per set, or shared) and instrument draws (per seed).
    NormalRng offset_rng(seed, 0, switch_on_tag, k, kBiasOffset);
    drawn_.gyro_bias_offset_rad_s[k] =
        bound_rad_s * (2.0 * offset_rng.Uniform() - 1.0);  // eq. (4)
    NormalRng accel_bias_rng(seed, 0, switch_on_tag, k, kAccelBias);
    drawn_.accel_bias_m_s2[k] =
        MgToMPerS2(m.accel_bias_mg) * accel_bias_rng.Normal();
    NormalRng scale_rng(seed, 0, kInstrumentTag, k, kScale);
    drawn_.gyro_scale[k] = m.gyro_scale_ppm * 1e-6 * scale_rng.Normal();
    NormalRng mis_rng(seed, 0, kInstrumentTag, k, kMisalignment);
    for (int j = 0; j < 3; ++j) {
      const double w = mis_rng.Normal();
      if (j != static_cast<int>(k)) {
        drawn_.gyro_misalignment_rad(k, j) =
            imu.gyro_misalignment_mrad * 1e-3 * w;
      }
    }
  }
  if (!on_.bias_offset) drawn_.gyro_bias_offset_rad_s.setZero();
  if (!on_.accel_bias) drawn_.accel_bias_m_s2.setZero();
  if (!on_.scale) drawn_.gyro_scale.setZero();
  if (!on_.misalignment) drawn_.gyro_misalignment_rad.setZero();
  gyro_error_matrix_ = drawn_.gyro_misalignment_rad;
  gyro_error_matrix_.diagonal() += drawn_.gyro_scale;
}

void ImuErrorGenerator::Apply(const Eigen::Vector3d& omega_true_c_rad_s,
                              const Eigen::Vector3d& f_true_c_m_s2, bool moving,
                              Eigen::Vector3d* omega_c_rad_s,
                              Eigen::Vector3d* f_c_m_s2) {
  Eigen::Vector3d omega = omega_true_c_rad_s;
  if (on_.scale || on_.misalignment)
    omega += gyro_error_matrix_ * omega_true_c_rad_s;
  omega += drawn_.gyro_bias_offset_rad_s;
  Eigen::Vector3d f = f_true_c_m_s2 + drawn_.accel_bias_m_s2;
  for (int k = 0; k < 3; ++k) {
    Axis& a = axes_[static_cast<std::size_t>(k)];
    // Every stream advances every sample, whether or not its term is on or
    // gated, so the terms stay independent of each other's switches.
    const double w_white = a.white.Normal();
    if (on_.white) omega[k] += white_sigma_rad_s_ * w_white;
    if (!a.bias_terms.empty()) {
      double b = 0.0;
      for (GaussMarkov& g : a.bias_terms) {
        b += g.value();
        g.Step(a.instability.Normal());
      }
      if (on_.bias_instability) omega[k] += b;
    }
    if (vib_sigma_rad_s_ > 0.0) {
      double x = vib_sigma_rad_s_ * a.vibration.Normal();
      if (vib_high_pass_) x = a.vib_hp.Step(x);
      if (vib_low_pass_) x = a.vib_lp.Step(x);
      if (on_.vibration && moving) omega[k] += x;
    }
    const double w_accel = a.accel_white.Normal();
    if (on_.accel_noise) f[k] += accel_white_sigma_m_s2_ * w_accel;
    if (avib_sigma_m_s2_ > 0.0) {
      double x = avib_sigma_m_s2_ * a.accel_vibration.Normal();
      if (vib_high_pass_) x = a.avib_hp.Step(x);
      if (vib_low_pass_) x = a.avib_lp.Step(x);
      if (on_.vibration && moving) f[k] += x;
    }
  }
  *omega_c_rad_s = omega;
  *f_c_m_s2 = f;
}

}  // namespace azt
