// IMU error generation (paper section 2.4.3), in the case frame c, SI units.
//
// Measured gyro and accelerometer output per sample k (rate f_s, dt = 1/f_s):
//   omega_c = (I + diag(s) + M) omega_true_c + b0 + b_BI(t_k) + n_w + g_k n_vib
//   f_c     = f_true_c + b_a + n_a + g_k n_avib
// with, per axis and independently seeded,
//   n_w    white rate noise, per-sample sigma = ARW * sqrt(f_s) (paper eq. 3
//          with BW = f_s; its Allan deviation at tau = 1 s equals ARW);
//   b_BI   bias instability:
//          - with a correlation time tau_c: first-order Gauss-Markov,
//            exact discrete update x_{k+1} = phi x_k + sigma_GM sqrt(1 -
//            phi^2) w_k, phi = exp(-dt / tau_c), started stationary
//            (x_0 ~ N(0, sigma_GM^2)). Mapping: its Allan deviation peaks at
//            0.6166 sigma_GM near tau = 1.89 tau_c (models/imu_noise.h);
//            we put that peak at the flicker floor 0.664 BI of IEEE 952:
//              sigma_GM = BI * 0.664 / 0.6166 (= 1.077 BI);
//          - without: flicker (1/f) noise as a sum of K = 19 stationary
//            Gauss-Markov processes with tau_i = 0.1 s 10^(i/3), i = 0..18
//            (three per decade, 0.1 s .. 1e5 s). A GM term of variance q and
//            time tau has the two-sided PSD 2 q tau / (1 + (2 pi f tau)^2);
//            summed over log-spaced tau (spacing d = ln 10^(1/3)) this
//            approximates q / (2 d f). IEEE 952 models bias instability as
//            S(f) = (BI^2 / (2 pi)) / f, whose Allan floor is
//            sqrt(2 ln 2 / pi) BI = 0.664 BI; hence q_i = BI^2 d / pi.
//            Valid as 1/f for 1/(2 pi 1e5 s) << f << 1/(2 pi 0.1 s);
//   b0     switch-on bias offset, uniform in [-D0, +D0] per set and axis
//          (paper eq. 4: alpha_0 = 2 D0 U(0,1) - D0);
//   s      gyro scale-factor errors, N(0, gyro_scale_ppm 1e-6) per axis;
//   M      gyro axis misalignment, off-diagonal, N(0, mrad 1e-3) each;
//          s and M belong to the instrument: drawn from the seed alone,
//          the same in all sets;
//   n_vib  vibration: white noise of the given amplitude spectral density
//          (same units and convention as ARW) through a 2nd-order
//          Butterworth high-pass at f_low and low-pass at f_high (bilinear
//          transform, pass-band gain 1), gated by g_k = 1 while the platform
//          moves, 0 at rest;
//   b_a    accelerometer bias N(0, accel_bias_mg) per set and axis;
//   n_a    accelerometer white noise, per-sample sigma = VRW * sqrt(f_s).
// Each term has its own random stream (std::mt19937_64 seeded through
// std::seed_seq from the seed, the set, the axis and the term) and its own
// switch, so that switching one term off leaves the others bit for bit
// unchanged. Normal deviates come from our own polar method on the
// generator's 64-bit output (std::normal_distribution is not portable), so
// the same seed gives the same bytes on every platform.
#ifndef AZT_SIM_IMU_ERRORS_H_
#define AZT_SIM_IMU_ERRORS_H_

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "sim/mt19937_64.h"
#include "sim/scenario.h"

namespace azt {

// Deterministic uniform and normal deviates from std::mt19937_64.
class NormalRng {
 public:
  // Seeded through std::seed_seq from all five words.
  NormalRng(std::uint64_t seed, std::uint32_t a, std::uint32_t b,
            std::uint32_t c, std::uint32_t d);
  // In (0, 1), 53 random bits, centred in their cell: never 0, never 1.
  double Uniform() {
    return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53;
  }
  // N(0, 1), Marsaglia polar method.
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * Uniform() - 1.0;
      v = 2.0 * Uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * m;
    has_spare_ = true;
    return u * m;
  }

 private:
  Mt19937_64 engine_;  // the numbers of std::mt19937_64
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// Discrete first-order Gauss-Markov process, exact for step dt.
class GaussMarkov {
 public:
  GaussMarkov() = default;
  GaussMarkov(double sigma, double tau_s, double dt_s);
  void Start(double w0) { x_ = sigma_ * w0; }  // stationary start
  double value() const { return x_; }
  void Step(double w) { x_ = phi_ * x_ + drive_ * w; }

 private:
  double sigma_ = 0.0, phi_ = 0.0, drive_ = 0.0, x_ = 0.0;
};

// Second-order IIR section (transposed direct form II).
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0, z1 = 0, z2 = 0;
  double Step(double x) {
    const double y = b0 * x + z1;
    z1 = b1 * x - a1 * y + z2;
    z2 = b2 * x - a2 * y;
    return y;
  }
  static Biquad ButterworthLowPass(double cutoff_hz, double rate_hz);
  static Biquad ButterworthHighPass(double cutoff_hz, double rate_hz);
};

// Values drawn for one set (truth.json), SI.
struct DrawnImuErrors {
  Eigen::Vector3d gyro_bias_offset_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero();  // dimensionless
  Eigen::Matrix3d gyro_misalignment_rad = Eigen::Matrix3d::Zero();  // off-diag
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();
};

// Flicker-noise components (see the header comment).
constexpr int kFlickerComponents = 19;
constexpr double kFlickerTauMinS = 0.1;
constexpr double kFlickerComponentsPerDecade = 3.0;
// sigma_GM = BI * kGaussMarkovSigmaPerBi (Allan peak at the 0.664 BI floor).
double GaussMarkovSigmaPerBi();

class ImuErrorGenerator {
 public:
  // set_index is 0-based; with new_switch_on_per_set false all sets share
  // the switch-on draws (bias offset, accelerometer bias) of set 0.
  ImuErrorGenerator(const ScenarioImu& imu, double rate_hz, std::uint64_t seed,
                    int set_index, bool new_switch_on_per_set);

  const DrawnImuErrors& drawn() const { return drawn_; }

  // Adds the errors of the next sample to the true output. `moving` gates
  // the vibration.
  void Apply(const Eigen::Vector3d& omega_true_c_rad_s,
             const Eigen::Vector3d& f_true_c_m_s2, bool moving,
             Eigen::Vector3d* omega_c_rad_s, Eigen::Vector3d* f_c_m_s2);

 private:
  struct Axis {
    NormalRng white, instability, vibration, accel_white, accel_vibration;
    std::vector<GaussMarkov> bias_terms;  // one (GM) or kFlickerComponents
    Biquad vib_hp, vib_lp, avib_hp, avib_lp;
  };

  ImuErrorSwitches on_;
  DrawnImuErrors drawn_;
  Eigen::Matrix3d gyro_error_matrix_ = Eigen::Matrix3d::Zero();  // diag(s)+M
  double white_sigma_rad_s_ = 0.0;
  double accel_white_sigma_m_s2_ = 0.0;
  double vib_sigma_rad_s_ = 0.0;
  double avib_sigma_m_s2_ = 0.0;
  bool vib_low_pass_ = false, vib_high_pass_ = false;
  std::vector<Axis> axes_;
};

}  // namespace azt

#endif  // AZT_SIM_IMU_ERRORS_H_
