#include "estimator/preprocess.h"

#include <cmath>
#include <cstdio>

#include <glog/logging.h>

#include "models/angle.h"

namespace azt {
namespace {

// Coefficients of a 2nd-order Butterworth low-pass by the bilinear
// transform: H(s) = 1 / (s^2 + sqrt(2) s + 1) at s = (1/K)(1 - z^-1)/(1 +
// z^-1), K = tan(pi fc / fs) (pre-warped corner).
struct Biquad {
  double b0, b1, b2, a1, a2;
};

Biquad Butterworth2(double corner_hz, double rate_hz) {
  const double k = std::tan(kPi * corner_hz / rate_hz);
  const double k2 = k * k;
  const double norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k2);
  Biquad q;
  q.b0 = k2 * norm;
  q.b1 = 2.0 * q.b0;
  q.b2 = q.b0;
  q.a1 = 2.0 * (k2 - 1.0) * norm;
  q.a2 = (1.0 - std::sqrt(2.0) * k + k2) * norm;
  return q;
}

// Direct form II transposed, started in the steady state of x[0].
void FilterInPlace(const Biquad& q, std::vector<double>* x) {
  if (x->empty()) return;
  const double x0 = (*x)[0];
  // Steady state for constant input x0 (DC gain 1): y = x0,
  // z1 = b1 x0 - a1 y + z2, z2 = b2 x0 - a2 y.
  double z2 = (q.b2 - q.a2) * x0;
  double z1 = (q.b1 - q.a1) * x0 + z2;
  for (double& v : *x) {
    const double in = v;
    const double out = q.b0 * in + z1;
    z1 = q.b1 * in - q.a1 * out + z2;
    z2 = q.b2 * in - q.a2 * out;
    v = out;
  }
}

}  // namespace

std::vector<double> ZeroPhaseButterworth2(const std::vector<double>& x,
                                          double corner_hz, double rate_hz) {
  CHECK(corner_hz > 0.0 && corner_hz < 0.5 * rate_hz)
      << "corner " << corner_hz << " Hz outside (0, rate/2)";
  const Biquad q = Butterworth2(corner_hz, rate_hz);
  std::vector<double> y = x;
  FilterInPlace(q, &y);
  std::vector<double> r(y.rbegin(), y.rend());
  FilterInPlace(q, &r);
  return std::vector<double>(r.rbegin(), r.rend());
}

PreprocessReport Preprocess(const PreprocessOptions& options, double rate_hz,
                            std::vector<ImuSample>* samples) {
  PreprocessReport report;
  std::vector<ImuSample>& s = *samples;
  const std::size_t n = s.size();
  if (n == 0) return report;

  if (options.max_rate_step_rad_s > 0.0) {
    std::vector<bool> bad(n, false);
    Eigen::Vector3d ref = s[0].omega_ib_c_rad_s;
    for (std::size_t k = 1; k < n; ++k) {
      const Eigen::Vector3d d = s[k].omega_ib_c_rad_s - ref;
      if (d.cwiseAbs().maxCoeff() > options.max_rate_step_rad_s ||
          !s[k].omega_ib_c_rad_s.allFinite()) {
        bad[k] = true;
        ++report.outliers;
      } else {
        ref = s[k].omega_ib_c_rad_s;
      }
    }
    // Interpolate over each run of flagged samples.
    std::size_t k = 1;
    while (k < n) {
      if (!bad[k]) {
        ++k;
        continue;
      }
      const std::size_t first = k;
      while (k < n && bad[k]) ++k;
      const std::size_t left = first - 1;  // good (sample 0 is never flagged)
      if (k >= n) {
        for (std::size_t j = first; j < n; ++j) {
          s[j].omega_ib_c_rad_s = s[left].omega_ib_c_rad_s;
          s[j].f_ib_c_m_s2 = s[left].f_ib_c_m_s2;
        }
        break;
      }
      const std::size_t right = k;
      const double span = s[right].time_s - s[left].time_s;
      for (std::size_t j = first; j < right; ++j) {
        const double w =
            span > 0.0 ? (s[j].time_s - s[left].time_s) / span : 0.5;
        s[j].omega_ib_c_rad_s = (1.0 - w) * s[left].omega_ib_c_rad_s +
                                w * s[right].omega_ib_c_rad_s;
        s[j].f_ib_c_m_s2 =
            (1.0 - w) * s[left].f_ib_c_m_s2 + w * s[right].f_ib_c_m_s2;
      }
    }
  }

  if (options.lowpass_corner_hz > 0.0) {
    CHECK(rate_hz > 0.0);
    std::vector<double> channel(n);
    for (int axis = 0; axis < 6; ++axis) {
      for (std::size_t k = 0; k < n; ++k) {
        channel[k] = axis < 3 ? s[k].omega_ib_c_rad_s(axis)
                              : s[k].f_ib_c_m_s2(axis - 3);
      }
      channel = ZeroPhaseButterworth2(channel, options.lowpass_corner_hz,
                                      rate_hz);
      for (std::size_t k = 0; k < n; ++k) {
        if (axis < 3) {
          s[k].omega_ib_c_rad_s(axis) = channel[k];
        } else {
          s[k].f_ib_c_m_s2(axis - 3) = channel[k];
        }
      }
    }
    char buf[128];
    std::snprintf(buf, sizeof(buf),
                  "zero-phase Butterworth 2nd order (forward-backward), "
                  "corner %.3g Hz",
                  options.lowpass_corner_hz);
    report.filter = buf;
  }
  return report;
}

}  // namespace azt
