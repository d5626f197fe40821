#include "estimator/noise/allan.h"

#include <glog/logging.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <sstream>
#include <thread>

#include "estimator/stats/chi_square.h"
#include "io/huge_pages.h"
#include "io/parallel.h"
#include "models/imu_noise.h"

namespace azt {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Above this edf the chi-square quantile is taken from Wilson-Hilferty
// (relative error < 5e-7 there, and the exact inversion would need
// O(sqrt(edf)) continued-fraction steps).
constexpr double kEdfWilsonHilferty = 2e4;

double Quantile(double p, double edf) {
  return edf > kEdfWilsonHilferty ? ChiSquareQuantileWilsonHilferty(p, edf)
                                  : ChiSquareQuantile(p, edf);
}

// sum_j (c_j - 2 b_j + a_j)^2, the hot loop of the Allan deviation. With
// GCC/Clang vector extensions: 2-wide vectors (SSE2, the x86-64 baseline),
// four independent accumulators to hide the add latency; ~3x faster than
// the scalar loop, which compilers do not vectorise (no reassociation of
// the floating-point sum without -ffast-math). Other compilers: scalar.
double SumSquaredRun(const double* a, const double* b, const double* c,
                     std::int64_t run) {
  double r = 0.0;
  std::int64_t j = 0;
#if defined(__GNUC__)
  typedef double V2 __attribute__((vector_size(16)));
  auto load = [](const double* p) {
    V2 v;
    std::memcpy(&v, p, sizeof(v));
    return v;
  };
  V2 s0 = {0.0, 0.0}, s1 = s0, s2 = s0, s3 = s0;
  for (; j + 8 <= run; j += 8) {
    const V2 d0 = load(c + j) - 2.0 * load(b + j) + load(a + j);
    const V2 d1 = load(c + j + 2) - 2.0 * load(b + j + 2) + load(a + j + 2);
    const V2 d2 = load(c + j + 4) - 2.0 * load(b + j + 4) + load(a + j + 4);
    const V2 d3 = load(c + j + 6) - 2.0 * load(b + j + 6) + load(a + j + 6);
    s0 += d0 * d0;
    s1 += d1 * d1;
    s2 += d2 * d2;
    s3 += d3 * d3;
  }
  const V2 s = (s0 + s1) + (s2 + s3);
  r = s[0] + s[1];
#endif
  for (; j < run; ++j) {
    const double d = c[j] - 2.0 * b[j] + a[j];
    r += d * d;
  }
  return r;
}

void AddFactor(std::int64_t m, std::int64_t m_max,
               std::vector<std::int64_t>* out) {
  if (m >= 1 && m <= m_max) out->push_back(m);
}

}  // namespace

std::string AllanOptions::Validate() const {
  std::ostringstream e;
  if (grid == AllanTauGrid::kDecade &&
      !(points_per_decade >= 1 && points_per_decade <= 1000)) {
    e << "points per decade must be in [1, 1000], got " << points_per_decade;
  } else if (grid == AllanTauGrid::kList && taus_s.empty()) {
    e << "a tau list needs at least one tau";
  } else if (!(confidence_level > 0.0 && confidence_level < 1.0)) {
    e << "confidence level must be in (0, 1), got " << confidence_level;
  } else if (!(arw_fit_tau_min_s > 0.0 &&
               arw_fit_tau_max_s > arw_fit_tau_min_s)) {
    e << "ARW fit range must satisfy 0 < min < max";
  } else if (!(min_edf_for_minimum >= 0.0)) {
    e << "min_edf_for_minimum must be >= 0";
  } else if (!(noise_fit_tau_min_s >= 0.0)) {
    e << "noise fit tau min must be >= 0";
  } else if (!(gauss_markov_correlation_time_s >= 0.0)) {
    e << "Gauss-Markov correlation time must be >= 0 (0 = searched)";
  }
  for (double t : taus_s) {
    if (!(std::isfinite(t) && t > 0.0)) {
      e << "tau values must be positive and finite, got " << t;
      break;
    }
  }
  return e.str();
}

std::vector<std::int64_t> AllanAveragingFactors(
    std::int64_t samples, double sample_interval_s, const AllanOptions& options,
    std::vector<double>* dropped_taus_s) {
  std::vector<std::int64_t> m_list;
  const std::int64_t m_max = samples / 2;
  if (m_max < 1) return m_list;
  switch (options.grid) {
    case AllanTauGrid::kOctave:
      for (std::int64_t m = 1; m <= m_max; m *= 2) m_list.push_back(m);
      break;
    case AllanTauGrid::kDecade:
      for (int i = 0;; ++i) {
        const double mf = std::pow(10.0, double(i) / options.points_per_decade);
        if (mf > double(m_max) + 0.5) break;
        AddFactor(std::llround(mf), m_max, &m_list);
      }
      break;
    case AllanTauGrid::kList:
      for (double tau : options.taus_s) {
        const std::int64_t m = std::llround(tau / sample_interval_s);
        if (m >= 1 && m <= m_max) {
          m_list.push_back(m);
        } else if (dropped_taus_s != nullptr) {
          dropped_taus_s->push_back(tau);
        }
      }
      break;
  }
  if (options.include_tau_1s && sample_interval_s <= 1.0) {
    const double m1 = 1.0 / sample_interval_s;
    AddFactor(static_cast<std::int64_t>(std::floor(m1)), m_max, &m_list);
    AddFactor(static_cast<std::int64_t>(std::ceil(m1)), m_max, &m_list);
  }
  std::sort(m_list.begin(), m_list.end());
  m_list.erase(std::unique(m_list.begin(), m_list.end()), m_list.end());
  return m_list;
}

double AllanEdf(std::int64_t samples, std::int64_t m, AllanEdfNoise noise) {
  const double N = double(samples) + 1.0;  // phase points
  const double md = double(m);
  double edf = 1.0;
  switch (noise) {
    case AllanEdfNoise::kWhiteFm:
      edf = (3.0 * (N - 1.0) / (2.0 * md) - 2.0 * (N - 2.0) / N) * 4.0 * md *
            md / (4.0 * md * md + 5.0);
      break;
    case AllanEdfNoise::kFlickerFm:
      edf = m == 1 ? 2.0 * (N - 2.0) * (N - 2.0) / (2.3 * N - 4.9)
                   : 5.0 * N * N / (4.0 * md * (N + 3.0 * md));
      break;
    case AllanEdfNoise::kRandomWalkFm:
      edf = (N - 2.0) / md *
            ((N - 1.0) * (N - 1.0) - 3.0 * md * (N - 1.0) + 4.0 * md * md) /
            ((N - 3.0) * (N - 3.0));
      break;
  }
  // The approximations are not meant for the last few m; an Allan variance
  // from at least one difference has at least one degree of freedom.
  return std::isfinite(edf) ? std::max(edf, 1.0) : 1.0;
}

double GaussMarkovAllanVarianceUnit(double tau_s, double correlation_time_s) {
  const double u = tau_s / correlation_time_s;
  double f_over_u2;
  if (u < 0.02) {
    // f(u) = 2u - 3 + 4e^-u - e^-2u = sum_{n>=3} (-1)^n (4 - 2^n) u^n / n!
    double term_sum = 0.0, u_pow = u, factorial = 2.0;  // u^(n-2), n!
    for (int n = 3; n <= 10; ++n) {
      factorial *= n;
      const double c = ((n % 2) ? -1.0 : 1.0) * (4.0 - std::ldexp(1.0, n));
      term_sum += c * u_pow / factorial;
      u_pow *= u;
    }
    f_over_u2 = term_sum;
  } else {
    f_over_u2 =
        (2.0 * u - 3.0 + 4.0 * std::exp(-u) - std::exp(-2.0 * u)) / (u * u);
  }
  return f_over_u2;
}

// ---------------------------------------------------------------------------

namespace {

// A chunk of sums, backed by huge pages where the kernel offers them (Linux
// transparent huge pages in "madvise" mode): its first touch then costs a
// page fault per 2 MiB instead of per 4 KiB, which was most of the
// accumulation's time (benchmarks/README.md).
// Work on the sums of this many samples or more is split over two threads
// (below it, a thread costs more than it saves).
constexpr std::int64_t kThreadedSamples = std::int64_t{1} << 18;

std::unique_ptr<double[]> NewChunk() {
  std::unique_ptr<double[]> chunk(new double[CumulativeSumSeries::kChunkSize]);
  AdviseHugePages(chunk.get(),
                  CumulativeSumSeries::kChunkSize * sizeof(double));
  return chunk;
}

}  // namespace

void CumulativeSumSeries::Push(double s) {
  if ((stored_ & (kChunkSize - 1)) == 0) {
    chunks_.push_back(NewChunk());
  }
  chunks_.back()[stored_ & (kChunkSize - 1)] = s;
  ++stored_;
}

namespace {

// One step of Neumaier's compensated sum: *sum + v, the rounding error of
// the addition collected in *compensation. Both branches are computed and
// one is selected (no branch to mispredict); Add and AddBlock share it, so
// that they give the same bits.
inline void NeumaierStep(double v, double* sum, double* compensation) {
  const double s = *sum;
  const double t = s + v;
  const double big_sum = (s - t) + v;
  const double big_v = (v - t) + s;
  *compensation += std::fabs(s) >= std::fabs(v) ? big_sum : big_v;
  *sum = t;
}

// NeumaierStep over a run of samples, out[j] = sum + compensation after
// sample j. A function of its own, without calls, so that the running sum
// and compensation stay in registers (inside AddBlock's loop, which calls
// NewChunk, the compiler kept them in memory: a store and a load in the
// loop-carried chain). The same operations as NeumaierStep, the same bits.
__attribute__((noinline)) void NeumaierRun(const double* __restrict in,
                                           std::int64_t n, double reference,
                                           double* __restrict out,
                                           double* sum, double* compensation) {
  double s = *sum, c = *compensation;
  for (std::int64_t j = 0; j < n; ++j) {
    const double v = in[j] - reference;
    const double t = s + v;
    const double big_sum = (s - t) + v;
    const double big_v = (v - t) + s;
    c += std::fabs(s) >= std::fabs(v) ? big_sum : big_v;
    s = t;
    out[j] = s + c;
  }
  *sum = s;
  *compensation = c;
}

}  // namespace

void CumulativeSumSeries::Add(double omega_rad_s) {
  if (stored_ == 0) {
    reference_rad_s_ = omega_rad_s;
    Push(0.0);
  }
  // Neumaier compensated running sum of omega - reference.
  NeumaierStep(omega_rad_s - reference_rad_s_, &sum_, &compensation_);
  Push(sum_ + compensation_);
  ++samples_;
}

void CumulativeSumSeries::AddBlock(const double* omega_rad_s,
                                   std::int64_t n) {
  if (n <= 0) return;
  if (stored_ == 0) {
    reference_rad_s_ = omega_rad_s[0];
    Push(0.0);
  }
  constexpr std::int64_t kMask = kChunkSize - 1;
  const double reference = reference_rad_s_;
  double sum = sum_, compensation = compensation_;
  for (std::int64_t i = 0; i < n;) {
    if ((stored_ & kMask) == 0) chunks_.push_back(NewChunk());
    double* out = chunks_.back().get() + (stored_ & kMask);
    const std::int64_t run = std::min(n - i, kChunkSize - (stored_ & kMask));
    NeumaierRun(omega_rad_s + i, run, reference, out, &sum, &compensation);
    stored_ += run;
    i += run;
  }
  sum_ = sum;
  compensation_ = compensation;
  samples_ += n;
}

void CumulativeSumSeries::StartWithReference(double omega_rad_s) {
  CHECK_EQ(stored_, 0);
  reference_rad_s_ = omega_rad_s;
  Push(0.0);
}

void CumulativeSumSeries::Append(CumulativeSumSeries* later) {
  CHECK(stored_ > 0 && later->reference_rad_s_ == reference_rad_s_);
  const double base = sum_ + compensation_;  // S_n as stored
  // S_{n+j} = base + S'_j for j >= 1, a run at a time (within one chunk of
  // each). A chunk of `later` that has been read becomes the next chunk
  // of this one: one chunk is allocated, not one per chunk of `later`
  // (fresh pages cost the kernel's zeroing).
  constexpr std::int64_t kMask = kChunkSize - 1;
  std::unique_ptr<double[]> spare;
  std::int64_t j = 1;
  while (j < later->stored_) {
    if ((stored_ & kMask) == 0) {
      chunks_.push_back(spare != nullptr ? std::move(spare) : NewChunk());
    }
    const std::int64_t run =
        std::min({later->stored_ - j, kChunkSize - (stored_ & kMask),
                  kChunkSize - (j & kMask)});
    double* out = &chunks_.back()[stored_ & kMask];
    const double* in = &later->chunks_[j >> kChunkBits][j & kMask];
    for (std::int64_t i = 0; i < run; ++i) out[i] = base + in[i];
    stored_ += run;
    j += run;
    if ((j & kMask) == 0) {
      spare = std::move(later->chunks_[(j - 1) >> kChunkBits]);
    }
  }
  NeumaierStep(later->sum_, &sum_, &compensation_);
  compensation_ += later->compensation_;
  samples_ += later->samples_;
  *later = CumulativeSumSeries();
}

double CumulativeSumSeries::SumSquaredSecondDifferences(
    std::int64_t m, std::int64_t k_begin, std::int64_t k_end) const {
  CHECK(m >= 1 && k_begin >= 0 && k_end + 2 * m <= stored_);
  constexpr std::int64_t kMask = kChunkSize - 1;
  double sum = 0.0;
  std::int64_t k = k_begin;
  while (k < k_end) {
    // Longest run in which S_k, S_{k+m}, S_{k+2m} each stay in one chunk.
    const std::int64_t k1 = k + m, k2 = k + 2 * m;
    const std::int64_t run =
        std::min({k_end - k, kChunkSize - (k & kMask),
                  kChunkSize - (k1 & kMask), kChunkSize - (k2 & kMask)});
    const double* a = &chunks_[k >> kChunkBits][k & kMask];
    const double* b = &chunks_[k1 >> kChunkBits][k1 & kMask];
    const double* c = &chunks_[k2 >> kChunkBits][k2 & kMask];
    sum += SumSquaredRun(a, b, c, run);
    k += run;
  }
  return sum;
}

std::vector<double> CumulativeSumSeries::SumSquaredSecondDifferencesAll(
    const std::vector<std::int64_t>& ms) const {
  return SumSquaredSecondDifferencesAll(ms, 0, ms.size());
}

std::vector<double> CumulativeSumSeries::SumSquaredSecondDifferencesAll(
    const std::vector<std::int64_t>& ms, std::size_t i_begin,
    std::size_t i_end) const {
  // 4096 terms per block: ~10 live regions of 32 KiB stay in L2.
  constexpr std::int64_t kBlock = 4096;
  std::vector<double> sums(ms.size(), 0.0);
  std::int64_t max_terms = 0;
  for (std::size_t i = i_begin; i < i_end; ++i) {
    const std::int64_t m = ms[i];
    CHECK(m >= 1 && 2 * m < stored_);
    max_terms = std::max(max_terms, stored_ - 2 * m);
  }
  for (std::int64_t k0 = 0; k0 < max_terms; k0 += kBlock) {
    for (std::size_t i = i_begin; i < i_end; ++i) {
      const std::int64_t terms = stored_ - 2 * ms[i];
      if (k0 >= terms) continue;
      sums[i] +=
          SumSquaredSecondDifferences(ms[i], k0, std::min(k0 + kBlock, terms));
    }
  }
  return sums;
}

std::size_t CumulativeSumSeries::MemoryBytes() const {
  return chunks_.size() * kChunkSize * sizeof(double) +
         chunks_.capacity() * sizeof(chunks_[0]);
}

// ---------------------------------------------------------------------------

namespace {

double ToDegPerH(double rad_s) { return RadPerSToDegPerH(rad_s); }

// ARW read at tau = 1 s.
void ReadArw(AllanAxisResult* r) {
  const auto& p = r->points;
  r->arw_tau_s = 1.0;
  if (p.empty()) {
    r->arw_deg_per_h_per_sqrt_hz = r->arw_ci_low = r->arw_ci_high = kNaN;
    return;
  }
  auto scale_from = [&](const AllanPoint& q) {
    const double s = std::sqrt(q.tau_s);  // -1/2 law to tau = 1 s
    r->arw_deg_per_h_per_sqrt_hz = q.adev_deg_per_h * s;
    r->arw_ci_low = q.ci_low_deg_per_h * s;
    r->arw_ci_high = q.ci_high_deg_per_h * s;
    r->arw_extrapolated = true;
    r->arw_bracket_tau_s[0] = r->arw_bracket_tau_s[1] = q.tau_s;
  };
  if (p.front().tau_s > 1.0) return scale_from(p.front());
  if (p.back().tau_s < 1.0) return scale_from(p.back());
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::fabs(p[i].tau_s - 1.0) < 1e-12) {
      r->arw_deg_per_h_per_sqrt_hz = p[i].adev_deg_per_h;
      r->arw_ci_low = p[i].ci_low_deg_per_h;
      r->arw_ci_high = p[i].ci_high_deg_per_h;
      r->arw_bracket_tau_s[0] = r->arw_bracket_tau_s[1] = p[i].tau_s;
      return;
    }
    if (i + 1 < p.size() && p[i].tau_s < 1.0 && p[i + 1].tau_s > 1.0) {
      const AllanPoint& a = p[i];
      const AllanPoint& b = p[i + 1];
      const double w =
          (0.0 - std::log(a.tau_s)) / (std::log(b.tau_s) - std::log(a.tau_s));
      auto lerp = [w](double ya, double yb) {
        return std::exp((1.0 - w) * std::log(ya) + w * std::log(yb));
      };
      r->arw_deg_per_h_per_sqrt_hz = lerp(a.adev_deg_per_h, b.adev_deg_per_h);
      r->arw_ci_low = lerp(a.ci_low_deg_per_h, b.ci_low_deg_per_h);
      r->arw_ci_high = lerp(a.ci_high_deg_per_h, b.ci_high_deg_per_h);
      r->arw_interpolated = true;
      r->arw_bracket_tau_s[0] = a.tau_s;
      r->arw_bracket_tau_s[1] = b.tau_s;
      return;
    }
  }
}

void FitArw(const AllanOptions& o, AllanAxisResult* r) {
  double sw = 0.0, swy = 0.0;
  r->arw_fit_points = 0;
  r->arw_fit_tau_min_s = kNaN;
  r->arw_fit_tau_max_s = kNaN;
  for (const AllanPoint& q : r->points) {
    if (q.tau_s < o.arw_fit_tau_min_s * (1 - 1e-9) ||
        q.tau_s > o.arw_fit_tau_max_s * (1 + 1e-9) || !(q.adev_deg_per_h > 0))
      continue;
    const double w = 2.0 * q.edf;  // 1 / var(ln sigma_hat)
    sw += w;
    swy += w * (std::log(q.adev_deg_per_h) + 0.5 * std::log(q.tau_s));
    if (r->arw_fit_points == 0) r->arw_fit_tau_min_s = q.tau_s;
    r->arw_fit_tau_max_s = q.tau_s;
    ++r->arw_fit_points;
  }
  if (r->arw_fit_points == 0) {
    r->arw_fit_deg_per_h_per_sqrt_hz = r->arw_fit_sigma = kNaN;
    return;
  }
  r->arw_fit_deg_per_h_per_sqrt_hz = std::exp(swy / sw);
  r->arw_fit_sigma = r->arw_fit_deg_per_h_per_sqrt_hz / std::sqrt(sw);
}

void ReadMinimum(const AllanOptions& o, AllanAxisResult* r) {
  const auto& p = r->points;
  int best = -1, last = -1;
  for (int pass = 0; pass < 2 && best < 0; ++pass) {
    for (int i = 0; i < int(p.size()); ++i) {
      if (pass == 0 && p[i].edf < o.min_edf_for_minimum) continue;
      if (best < 0 || p[i].adev_deg_per_h < p[best].adev_deg_per_h) best = i;
      last = i;
    }
  }
  if (best < 0) {
    r->bi_min_deg_per_h = r->bi_min_tau_s = r->adev_min_deg_per_h = kNaN;
    return;
  }
  r->adev_min_deg_per_h = p[best].adev_deg_per_h;
  r->adev_min_ci_low_deg_per_h = p[best].ci_low_deg_per_h;
  r->adev_min_ci_high_deg_per_h = p[best].ci_high_deg_per_h;
  r->bi_min_tau_s = p[best].tau_s;
  r->bi_min_deg_per_h = p[best].adev_deg_per_h / kFlickerAllanFloorFactor;
  r->bi_min_at_grid_end = (best == last);
}

// Noise-model fit, see allan.h. Works in (deg/h)^2 and seconds.
struct FitTerms {
  bool flicker, rrw, gm;
};

double BasisValue(int j, double tau_s, double corr_time_s) {
  switch (j) {
    case 0:
      return 1.0 / tau_s;
    case 1:
      return kFlickerAllanFloorFactor * kFlickerAllanFloorFactor;
    case 2:
      return tau_s / 3.0;
    default:
      return GaussMarkovAllanVarianceUnit(tau_s, corr_time_s);
  }
}

// One weighted fit of the given terms (column 0 = white always). Returns the
// cost sum edf/2 (ln avar - ln model)^2, or +inf when infeasible.
double FitSubset(const std::vector<double>& tau,
                 const std::vector<double>& avar,
                 const std::vector<double>& edf, const std::vector<int>& cols,
                 double corr_time_s, Eigen::Vector4d* coef) {
  const int n = int(tau.size()), p = int(cols.size());
  if (n < p) return std::numeric_limits<double>::infinity();
  std::vector<double> model(avar);
  Eigen::VectorXd c(p);
  for (int iter = 0; iter < 8; ++iter) {
    Eigen::MatrixXd A(n, p);
    Eigen::VectorXd y(n);
    for (int i = 0; i < n; ++i) {
      // var(avar_hat) = 2 model^2 / edf.
      const double sw = std::sqrt(edf[i] / 2.0) / model[i];
      for (int j = 0; j < p; ++j)
        A(i, j) = sw * BasisValue(cols[j], tau[i], corr_time_s);
      y(i) = sw * avar[i];
    }
    Eigen::VectorXd scale = A.colwise().norm().transpose();
    for (int j = 0; j < p; ++j) {
      if (!(scale(j) > 0)) return std::numeric_limits<double>::infinity();
      A.col(j) /= scale(j);
    }
    c = A.colPivHouseholderQr().solve(y).cwiseQuotient(scale);
    for (int j = 0; j < p; ++j) {
      if (!(c(j) > 0.0)) return std::numeric_limits<double>::infinity();
    }
    for (int i = 0; i < n; ++i) {
      double mv = 0.0;
      for (int j = 0; j < p; ++j)
        mv += c(j) * BasisValue(cols[j], tau[i], corr_time_s);
      model[i] = mv;
    }
  }
  double cost = 0.0;
  for (int i = 0; i < n; ++i) {
    const double d = std::log(avar[i] / model[i]);
    cost += 0.5 * edf[i] * d * d;
  }
  coef->setZero();
  for (int j = 0; j < p; ++j) (*coef)(cols[j]) = c(j);
  return cost;
}

// The points of the fit: tau >= noise_fit_tau_min_s with a positive
// deviation, or every positive one when fewer than two remain.
void SelectFitPoints(const AllanOptions& o, const AllanAxisResult& r,
                     std::vector<double>* tau, std::vector<double>* avar,
                     std::vector<double>* edf) {
  for (int pass = 0; pass < 2 && tau->size() < 2; ++pass) {
    tau->clear();
    avar->clear();
    edf->clear();
    for (const AllanPoint& q : r.points) {
      if (pass == 0 && q.tau_s < o.noise_fit_tau_min_s * (1 - 1e-9)) continue;
      if (!(q.adev_deg_per_h > 0.0)) continue;
      tau->push_back(q.tau_s);
      avar->push_back(q.adev_deg_per_h * q.adev_deg_per_h);
      edf->push_back(q.edf);
    }
  }
}

// Candidate term sets (columns: 0 white, 1 flicker, 2 rate random walk,
// 3 Gauss-Markov): white always; the others as the options allow, flicker
// or Gauss-Markov, not both.
std::vector<std::vector<int>> CandidateTermSets(const AllanOptions& o) {
  std::vector<std::vector<int>> subsets;
  for (int mask = 0; mask < 8; ++mask) {
    if ((mask & 2) && !o.fit_rate_random_walk) continue;
    if ((mask & 4) && !o.fit_gauss_markov) continue;
    if ((mask & 1) && (mask & 4)) continue;  // flicker or Gauss-Markov
    std::vector<int> cols = {0};
    if (mask & 1) cols.push_back(1);
    if (mask & 2) cols.push_back(2);
    if (mask & 4) cols.push_back(3);
    subsets.push_back(cols);
  }
  return subsets;
}

// The Gauss-Markov correlation times tried: the given one, else a grid
// of 20 a decade over the fitted span ({0} without Gauss-Markov).
std::vector<double> CandidateCorrelationTimes(const AllanOptions& o,
                                              const std::vector<double>& tau) {
  std::vector<double> corr_times = {0.0};
  if (!o.fit_gauss_markov) return corr_times;
  corr_times.clear();
  if (o.gauss_markov_correlation_time_s > 0.0) {
    corr_times.push_back(o.gauss_markov_correlation_time_s);
  } else {
    // A Gauss-Markov process with T below ten times the shortest tau is
    // white noise inside the fitted span, so not identifiable.
    for (double t = 10.0 * tau.front(); t <= tau.back() * 1.0001;
         t *= std::pow(10.0, 0.05)) {
      corr_times.push_back(t);
    }
  }
  return corr_times;
}

// The bias-instability peak of the fitted curve and the minimum of the
// whole curve over the data span, into f.
void AddCurveShape(const std::vector<double>& tau, const Eigen::Vector4d& coef,
                   double corr_time_s, AllanNoiseFit* f) {
  auto model = [&](double t, bool bias_only) {
    double v = 0.0;
    for (int j = bias_only ? 1 : 0; j < 4; ++j) {
      if (bias_only && j == 2) continue;
      if (coef(j) > 0.0) v += coef(j) * BasisValue(j, t, corr_time_s);
    }
    return v;
  };
  const double step = std::pow(10.0, 1.0 / 200.0);
  double lo = tau.front(), hi = tau.back();
  if (corr_time_s > 0.0) {
    lo = std::min(lo, 0.01 * corr_time_s);
    hi = std::max(hi, 100.0 * corr_time_s);
  }
  double peak = 0.0, peak_tau = 0.0;
  for (double t = lo; t <= hi * 1.0001; t *= step) {
    const double v = model(t, true);
    if (v > peak * (1 + 1e-12)) {
      peak = v;
      peak_tau = t;
    }
  }
  f->bias_instability_deg_per_h = std::sqrt(peak) / kFlickerAllanFloorFactor;
  if (corr_time_s == 0.0 && coef(1) > 0.0) {
    // Flicker plateau: tau where white and flicker terms are equal.
    peak_tau = coef(0) / BasisValue(1, 1.0, 0.0) / coef(1);
  }
  f->bias_instability_tau_s = peak_tau;
  double mn = std::numeric_limits<double>::infinity(), mn_tau = 0.0;
  for (double t = tau.front(); t <= tau.back() * 1.0001; t *= step) {
    const double v = model(t, false);
    if (v < mn) {
      mn = v;
      mn_tau = t;
    }
  }
  f->model_min_adev_deg_per_h = std::sqrt(mn);
  f->model_min_tau_s = mn_tau;
}

void FitNoiseModel(const AllanOptions& o, AllanAxisResult* r) {
  AllanNoiseFit& f = r->fit;
  std::vector<double> tau, avar, edf;
  SelectFitPoints(o, *r, &tau, &avar, &edf);
  if (tau.size() < 2) return;
  f.tau_min_s = tau.front();
  f.tau_max_s = tau.back();
  f.points = int(tau.size());

  const std::vector<std::vector<int>> subsets = CandidateTermSets(o);
  const std::vector<double> corr_times = CandidateCorrelationTimes(o, tau);
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::Vector4d best_coef = Eigen::Vector4d::Zero();
  double best_t = 0.0;
  std::vector<int> best_cols;
  for (double t : corr_times) {
    for (const auto& cols : subsets) {
      const bool has_gm = std::find(cols.begin(), cols.end(), 3) != cols.end();
      Eigen::Vector4d coef;
      // Akaike-like penalty of 2 per parameter (T counts as one), so that a
      // term enters only when it explains the curve.
      const double cost = FitSubset(tau, avar, edf, cols, t, &coef) +
                          2.0 * (cols.size() + (has_gm ? 1 : 0));
      if (cost < best_cost) {
        best_cost = cost;
        best_coef = coef;
        best_t = has_gm ? t : 0.0;
        best_cols = cols;
      }
    }
  }
  if (!std::isfinite(best_cost)) return;
  f.valid = true;
  f.arw_deg_per_h_per_sqrt_hz = std::sqrt(best_coef(0));
  f.flicker_bi_deg_per_h = std::sqrt(best_coef(1));
  f.rrw_deg_per_h_per_sqrt_h = std::sqrt(best_coef(2)) * 60.0;  // sqrt(3600 s)
  f.gauss_markov_sigma_deg_per_h = std::sqrt(best_coef(3));
  f.gauss_markov_correlation_time_s = best_t;
  f.terms = "white";
  for (int j : best_cols) {
    if (j == 1) f.terms += "+flicker";
    if (j == 2) f.terms += "+rate_random_walk";
    if (j == 3) f.terms += "+gauss_markov";
  }
  f.weighted_rms_log = std::sqrt(
      2.0 * (best_cost - 2.0 * (best_cols.size() + (best_t > 0.0 ? 1 : 0))) /
      tau.size());
  // Peak of the bias part; minimum of the whole curve over the data span.
  AddCurveShape(tau, best_coef, best_t, &f);
}

}  // namespace

// ---------------------------------------------------------------------------

AllanAccumulator::AllanAccumulator(int axes)
    : series_(axes), pending_(static_cast<std::size_t>(axes) * kPending) {
  CHECK(axes >= 1);
}

void AllanAccumulator::Add(const Eigen::Vector3d& omega_rad_s) {
  CHECK_EQ(series_.size(), 3u);
  Add(omega_rad_s.data());
}

void AllanAccumulator::Add(const double* omega_rad_s) {
  const std::size_t axes = series_.size();
  for (std::size_t a = 0; a < axes; ++a) {
    pending_[a * kPending + pending_count_] = omega_rad_s[a];
  }
  if (++pending_count_ == kPending) Flush();
}

void AllanAccumulator::Flush() const {
  for (std::size_t a = 0; a < series_.size(); ++a) {
    series_[a].AddBlock(&pending_[a * kPending], pending_count_);
  }
  pending_count_ = 0;
}

void AllanAccumulator::StartAfter(const AllanAccumulator& earlier) {
  CHECK(samples() == 0 && earlier.axes() == axes() && earlier.samples() > 0);
  earlier.Flush();
  for (std::size_t a = 0; a < series_.size(); ++a) {
    series_[a].StartWithReference(earlier.series_[a].reference_rad_s());
  }
}

void AllanAccumulator::Append(AllanAccumulator* later) {
  CHECK_EQ(later->axes(), axes());
  Flush();
  later->Flush();
  if (later->samples() == 0) return;
  // The axes are independent: on two threads where the parts are large
  // (each axis's sums the same as on one).
  const int threads = later->samples() >= kThreadedSamples ? 2 : 1;
  ForEachIndex(
      series_.size(),
      [&](std::size_t a) { series_[a].Append(&later->series_[a]); }, threads);
}

std::int64_t AllanAccumulator::samples() const {
  return series_[0].samples() + pending_count_;
}

std::size_t AllanAccumulator::MemoryBytes() const {
  std::size_t b = pending_.capacity() * sizeof(double);
  for (const auto& s : series_) b += s.MemoryBytes();
  return b;
}

std::vector<std::vector<double>> AllanAccumulator::AxisSums(
    const std::vector<std::int64_t>& ms) const {
  std::vector<std::vector<double>> sums(series_.size());
  const std::int64_t n = samples();
  if (n < kThreadedSamples || ms.size() < 2 ||
      std::thread::hardware_concurrency() < 2) {
    for (std::size_t a = 0; a < series_.size(); ++a) {
      sums[a] = series_[a].SumSquaredSecondDifferencesAll(ms);
    }
    return sums;
  }
  // Two threads, each over a contiguous part of the taus for every axis
  // (neighbouring taus share regions of S), split where the terms, the
  // work, are halved. Each tau's sum is the one of a single pass.
  std::int64_t total = 0;
  for (std::int64_t m : ms) total += n + 1 - 2 * m;
  std::size_t split = 0;
  for (std::int64_t done = 0; split + 1 < ms.size() && 2 * done < total;
       ++split) {
    done += n + 1 - 2 * ms[split];
  }
  split = std::max<std::size_t>(split, 1);
  std::vector<std::vector<double>> upper(series_.size());
  std::exception_ptr error;  // e.g. bad_alloc, rethrown here
  std::thread second([&]() {
    try {
      for (std::size_t a = 0; a < series_.size(); ++a) {
        upper[a] = series_[a].SumSquaredSecondDifferencesAll(ms, split,
                                                             ms.size());
      }
    } catch (...) {
      error = std::current_exception();
    }
  });
  try {
    for (std::size_t a = 0; a < series_.size(); ++a) {
      sums[a] = series_[a].SumSquaredSecondDifferencesAll(ms, 0, split);
    }
  } catch (...) {
    second.join();
    throw;
  }
  second.join();
  if (error) std::rethrow_exception(error);
  for (std::size_t a = 0; a < series_.size(); ++a) {
    for (std::size_t i = split; i < ms.size(); ++i) sums[a][i] = upper[a][i];
  }
  return sums;
}

AllanResult AllanAccumulator::Compute(double sample_interval_s,
                                      const AllanOptions& o) const {
  const std::string err = o.Validate();
  CHECK(err.empty()) << err;
  Flush();
  CHECK(sample_interval_s > 0.0 && std::isfinite(sample_interval_s));
  AllanResult result;
  result.sample_interval_s = sample_interval_s;
  result.samples = samples();
  const std::vector<std::int64_t> ms = AllanAveragingFactors(
      result.samples, sample_interval_s, o, &result.dropped_taus_s);
  const double p_low = 0.5 * (1.0 - o.confidence_level);
  const double p_high = 0.5 * (1.0 + o.confidence_level);
  const std::vector<std::vector<double>> axis_sums = AxisSums(ms);
  for (std::size_t a = 0; a < series_.size(); ++a) {
    const CumulativeSumSeries& s = series_[a];
    const std::vector<double>& sums = axis_sums[a];
    AllanAxisResult axis;
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const std::int64_t m = ms[i];
      AllanPoint q;
      q.m = m;
      q.tau_s = double(m) * sample_interval_s;
      q.terms = s.samples() + 1 - 2 * m;
      const double avar_rad2_s2 =
          sums[i] / (2.0 * double(m) * double(m) * double(q.terms));
      q.adev_deg_per_h = ToDegPerH(std::sqrt(avar_rad2_s2));
      q.edf = std::min(AllanEdf(s.samples(), m, o.edf_noise), double(q.terms));
      q.ci_low_deg_per_h =
          q.adev_deg_per_h * std::sqrt(q.edf / Quantile(p_high, q.edf));
      q.ci_high_deg_per_h =
          q.adev_deg_per_h * std::sqrt(q.edf / Quantile(p_low, q.edf));
      axis.points.push_back(q);
    }
    ReadArw(&axis);
    FitArw(o, &axis);
    ReadMinimum(o, &axis);
    FitNoiseModel(o, &axis);
    result.axes.push_back(std::move(axis));
  }
  return result;
}

AllanAxisResult ComputeAllan(const std::vector<double>& omega_rad_s,
                             double sample_interval_s,
                             const AllanOptions& options) {
  AllanAccumulator acc(1);
  for (double w : omega_rad_s) acc.Add(&w);
  return acc.Compute(sample_interval_s, options).axes[0];
}

}  // namespace azt
