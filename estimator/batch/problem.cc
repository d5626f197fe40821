#include "estimator/batch/problem.h"

#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <glog/logging.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "estimator/batch/factors/ac_factor.h"
#include "estimator/batch/factors/calibration_prior_factor.h"
#include "estimator/batch/factors/bias_drift_factor.h"
#include "estimator/batch/covariance.h"
#include "estimator/batch/factors/gyro_factor.h"
#include "estimator/batch/platform_track.h"
#include "estimator/batch/preintegration.h"
#include "estimator/batch/factors/prior_factor.h"
#include "estimator/batch/factors/so3_manifold.h"
#include "estimator/batch/factors/static_accel_factor.h"
#include "estimator/stats/baarda.h"
#include "estimator/motion_detection.h"
#include "estimator/rest_check.h"
#include "io/errors.h"
#include "models/ac_observation.h"
#include "models/angle.h"
#include "models/conventions.h"
#include "models/earth.h"
#include "models/imu_noise.h"

namespace azt {
namespace batch {

Eigen::MatrixXd CovarianceReport::Correlation() const {
  const Eigen::VectorXd d = matrix.diagonal().cwiseMax(0.0).cwiseSqrt();
  Eigen::MatrixXd c = matrix;
  for (int i = 0; i < c.rows(); ++i)
    for (int j = 0; j < c.cols(); ++j)
      c(i, j) = (d(i) > 0 && d(j) > 0) ? matrix(i, j) / (d(i) * d(j)) : 0.0;
  return c;
}

namespace {

using Quat = std::array<double, 4>;  // x y z w

Quat ToArray(const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond n = q.normalized();
  return {n.x(), n.y(), n.z(), n.w()};
}
Eigen::Quaterniond ToQuat(const Quat& a) {
  return Eigen::Quaterniond(a[3], a[0], a[1], a[2]);
}

// What one adjustment solves for (joint campaign, or one set alone).
struct Spec {
  std::vector<int> sets;
  bool per_occupation =
      false;  // one orientation per static period with readings
  bool estimate_delta = false, estimate_epsilon = false;
  double delta0_rad = 0.0, epsilon0_rad = 0.0;
  double delta_prior_sigma_rad = 0.0, epsilon_prior_sigma_rad = 0.0;
  bool estimate_scale = false;
  Eigen::Vector3d scale0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale_prior_sigma = Eigen::Vector3d::Zero();  // 0: no prior
  std::array<bool, 3> scale_fixed = {false, false, false};  // per case axis
  const CalibrationPrior* prior = nullptr;  // calibration file, or none
  std::set<std::pair<int, int>> excluded;  // (set, ac index)
};

struct SetBlocks {
  int set_index = -1;
  const SetData* data = nullptr;
  std::vector<Quat> q;            // states
  std::vector<int> period_state;  // static period -> state
  // AC reading -> state: its rest's, or a knot at its epoch (knot chain).
  std::vector<int> ac_state;
  std::array<double, 3> bias{};
  std::deque<PreintegratedRotation> pre;
  std::vector<std::pair<int, int>> pre_states;  // from, to
  std::vector<Eigen::Vector3d> pre_omega_in_n;  // per pre: mean omega_in_n
  // Gauss-Markov drift: bias of each segment, its mid time, and the
  // segment of each pre interval (empty: the constant bias `bias`).
  std::deque<std::array<double, 3>> bias_nodes;
  std::vector<double> node_t_s;
  std::vector<int> pre_node;
  double* BiasOf(std::size_t k) {
    return pre_node.empty() ? bias.data() : bias_nodes[pre_node[k]].data();
  }
};

struct AcRef {
  int set = -1, index = -1;
  ceres::ResidualBlockId id = nullptr;
  double* orientation = nullptr;
  std::string station;
};

struct Adjustment {
  std::vector<std::unique_ptr<SetBlocks>> sets;
  double delta = 0.0, epsilon = 0.0;
  std::array<double, 3> scale{};
  std::vector<int> scale_axes;  // estimated case axes, in tangent order
  std::unique_ptr<ceres::Manifold> scale_manifold;  // when some are fixed
  std::map<std::string, double> station_values;      // joint
  std::map<std::pair<int, int>, double> occupation;  // (set, period)
  std::vector<AcRef> ac;
  std::vector<std::string> messages;
  // Results.
  NormalMatrixCovariance cov;
  std::vector<ParameterBlockInfo> blocks;
  std::map<const double*, int> block_index;
  double omega = 0.0;
  int num_residuals = 0, num_parameters = 0;
  std::vector<AcDiagnostic> diagnostics;
  // Per diagnostic: the whitened Jacobian row (selected index, value) and
  // the whitened residual, for removing the reading (RemoveReadingLinear).
  std::vector<std::vector<std::pair<int, double>>> ac_rows;
  std::vector<double> ac_v;
  // The non-AC residual rows (gyro, levelling, priors) with their set, and
  // the tangent parameters of each set, for the group tests
  // (model_tests.h).
  std::vector<ResidualRow> imu_rows;
  std::vector<int> set_parameters;
};

// Sigmas beyond which an estimate carries no information: an angle known to
// worse than 0.5 rad (32 gon), a scale factor to worse than 1 %, a bias to
// worse than 1e-3 rad/s (206 deg/h, beyond any FOG's switch-on range).
constexpr double kMeaningfulAngleSigmaRad = 0.5;
constexpr double kMeaningfulScaleSigma = 0.01;
constexpr double kMeaningfulBiasSigmaRadPerS = 1e-3;

// Thrown by Solve when the normal matrix is rank-deficient.
struct RankDeficiency {
  int block;  // index into Adjustment::blocks, -1 when unknown
  std::string what;
};

[[noreturn]] void Refuse(const CampaignData& c, const std::string& what) {
  throw InputError(c.name.empty() ? "campaign" : c.name, 0, what);
}

EulerZyx LevelFromAccel(const Eigen::Vector3d& f_c) {
  const Eigen::Vector3d f_b = CaseToBody() * f_c;
  EulerZyx e;
  e.roll_rad = std::atan2(-f_b.y(), -f_b.z());
  e.pitch_rad = std::atan2(f_b.x(), std::hypot(f_b.y(), f_b.z()));
  return e;
}

Eigen::Vector3d MeanAccel(const SetData& s, const StaticPeriod& p) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (std::size_t i = p.begin; i < p.end; ++i) m += s.samples[i].f_ib_c_m_s2;
  return m / static_cast<double>(p.end - p.begin);
}
Eigen::Vector3d MeanRate(const SetData& s, const StaticPeriod& p) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (std::size_t i = p.begin; i < p.end; ++i)
    m += s.samples[i].omega_ib_c_rad_s;
  return m / static_cast<double>(p.end - p.begin);
}

// Gyrocompassing of a static period (initial value only): with C_lev the
// levelling rotation, C_lev omega_b = Rz(-heading) omega_ie_n, so
// heading = atan2(-y, x) of the levelled horizontal rate.
double GyrocompassHeading(const SetData& s, const StaticPeriod& p) {
  const EulerZyx lev = LevelFromAccel(MeanAccel(s, p));
  const Eigen::Vector3d w_b = CaseToBody() * MeanRate(s, p);
  const Eigen::Vector3d w_l =
      EulerToRotation(lev.roll_rad, lev.pitch_rad, 0.0) * w_b;
  return std::atan2(-w_l.y(), w_l.x());
}

void ValidateSet(const CampaignData& c, const SetData& s) {
  const std::string file = s.name.empty() ? "set" : s.name;
  if (!(s.rate_hz > 0.0)) throw InputError(file, 0, "IMU rate must be > 0 Hz");
  if (s.static_periods.empty())
    throw InputError(file, 0,
                     "the batch adjustment needs at least one static period");
  std::size_t prev_end = 0;
  for (std::size_t p = 0; p < s.static_periods.size(); ++p) {
    const StaticPeriod& sp = s.static_periods[p];
    if (!(sp.begin + 2 <= sp.end && sp.end <= s.samples.size() &&
          sp.begin >= prev_end)) {
      std::ostringstream m;
      m << "static period " << p + 1 << " [" << sp.t0_s << ", " << sp.t1_s
        << "] s: expected >= 2 samples, in time order and inside the log";
      throw InputError(file, 0, m.str());
    }
    prev_end = sp.end;
  }
  for (std::size_t k = 0; k < s.ac.size(); ++k) {
    const AcObservation& a = s.ac[k];
    if (a.period < 0 || a.period >= static_cast<int>(s.static_periods.size())) {
      throw InputError(
          a.source_file.empty() ? file : a.source_file, a.source_line,
          "AC reading not tied to a static period of set " + s.name);
    }
    bool listed = false;
    for (const auto& st : c.stations) listed |= st.name == a.station;
    if (!listed) {
      throw InputError(
          a.source_file.empty() ? file : a.source_file, a.source_line,
          "station '" + a.station + "' is not listed under stations");
    }
  }
}

const StationPrior* FindStation(const CampaignData& c,
                                const std::string& name) {
  for (const auto& s : c.stations)
    if (s.name == name) return &s;
  return nullptr;
}

// Splits [a, z) into intervals of about n samples; a remainder shorter than
// n/2 joins the previous interval.
std::vector<std::size_t> Boundaries(std::size_t a, std::size_t z,
                                    std::size_t n) {
  std::vector<std::size_t> b{a};
  if (z <= a) return b;
  n = std::max<std::size_t>(n, 1);
  std::size_t k = a;
  while (z - k > n) {
    k += n;
    b.push_back(k);
  }
  if (b.size() > 1 && z - b.back() < (n + 1) / 2) b.pop_back();
  b.push_back(z);
  return b;
}

// The knot chain (docs/rests.md): a reading whose epoch lies outside its
// rest, in the ride next to it (a rest edge that still turned and was
// moved into the ride, estimator/rest_check.h), is tied to the attitude
// at its own epoch: a knot at the sample nearest to it, carried from the
// rest's attitude by the gyro pre-integration over the moved span. The
// readings of the ride [a, z) between rests p and p + 1, as (sample,
// reading index) with the sample strictly inside (a, z).
std::vector<std::pair<std::size_t, int>> ReadingsInRide(const SetData& s,
                                                        int p, std::size_t a,
                                                        std::size_t z) {
  std::vector<std::pair<std::size_t, int>> out;
  const StaticPeriod& before = s.static_periods[p];
  const StaticPeriod& after = s.static_periods[p + 1];
  for (std::size_t k = 0; k < s.ac.size(); ++k) {
    const AcObservation& r = s.ac[k];
    const bool late = r.period == p && r.time_s > before.t1_s;
    const bool early = r.period == p + 1 && r.time_s < after.t0_s;
    if (!late && !early) continue;
    // First sample at or after the epoch, or the one before it if nearer.
    auto it = std::lower_bound(
        s.samples.begin() + static_cast<std::ptrdiff_t>(a),
        s.samples.begin() + static_cast<std::ptrdiff_t>(z), r.time_s,
        [](const ImuSample& x, double t) { return x.time_s < t; });
    std::size_t i = static_cast<std::size_t>(it - s.samples.begin());
    if (i > a && (i == z || r.time_s - s.samples[i - 1].time_s <
                                s.samples[i].time_s - r.time_s))
      --i;
    if (i > a && i < z) out.emplace_back(i, static_cast<int>(k));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Knot boundaries of the ride [a, z): the grid of Boundaries, split also
// at every cut (a knot at each reading's epoch).
std::vector<std::size_t> RideBoundaries(
    std::size_t a, std::size_t z, std::size_t n,
    const std::vector<std::pair<std::size_t, int>>& cuts) {
  std::vector<std::size_t> out{a};
  std::size_t from = a;
  auto append = [&](std::size_t to) {
    if (to <= from) return;
    const auto b = Boundaries(from, to, n);
    out.insert(out.end(), b.begin() + 1, b.end());
    from = to;
  };
  for (const auto& c : cuts) append(c.first);
  append(z);
  return out;
}

double OrientationValue(Adjustment& adj, const Spec& spec, int set, int period,
                        const std::string& station, double** ptr) {
  if (spec.per_occupation) {
    *ptr = &adj.occupation.at({set, period});
  } else {
    *ptr = &adj.station_values.at(station);
  }
  return **ptr;
}

// Builds, initialises and solves one adjustment.
void Solve(const CampaignData& c, const BatchOptions& opt, const Spec& spec,
           Adjustment* adj_out) {
  Adjustment& adj = *adj_out;
  const bool drift = UsesBiasDrift(c, opt);
  const double drift_segment_s = drift ? BiasDriftSegmentS(c.imu, opt) : 0.0;
  const double arw =
      ArwDegPerHPerSqrtHzToRadPerSqrtS(c.imu.arw_deg_per_h_per_sqrt_hz);
  if (!(arw > 0.0)) Refuse(c, "imu.arw_deg_per_h_per_sqrt_hz must be > 0");
  if (!(c.ac_sigma_rad > 0.0)) Refuse(c, "tps.ac_sigma_mgon must be > 0");
  const double accel_noise =
      MgToMPerS2(c.imu.accel_noise_mg_per_sqrt_hz > 0
                     ? c.imu.accel_noise_mg_per_sqrt_hz
                     : opt.default_accel_noise_mg_per_sqrt_hz);
  const double accel_bias =
      MgToMPerS2(c.imu.accel_bias_mg > 0 ? c.imu.accel_bias_mg
                                         : opt.default_accel_bias_mg);

  adj.delta = spec.delta0_rad;
  adj.epsilon = spec.epsilon0_rad;
  for (int i = 0; i < 3; ++i) adj.scale[i] = spec.scale0(i);

  // Which static periods have readings (after exclusions).
  auto used = [&](int set, int k) { return !spec.excluded.count({set, k}); };

  // Station / occupation parameters and their initial values.
  std::map<std::string, bool> station_init;
  if (!spec.per_occupation) {
    for (int si : spec.sets) {
      const SetData& s = c.sets[si];
      for (std::size_t k = 0; k < s.ac.size(); ++k) {
        if (!used(si, static_cast<int>(k))) continue;
        const StationPrior* st = FindStation(c, s.ac[k].station);
        if (!adj.station_values.count(st->name)) {
          adj.station_values[st->name] = st->known ? st->orientation_rad : 0.0;
          station_init[st->name] = st->known;
        }
      }
    }
  }

  // delta initial value when estimated: gyrocompass heading of the first
  // static period with a reading at a known station.
  if (spec.estimate_delta && !(spec.prior && spec.prior->delta_rad)) {
    bool found = false;
    for (int si : spec.sets) {
      const SetData& s = c.sets[si];
      for (std::size_t k = 0; k < s.ac.size() && !found; ++k) {
        const StationPrior* st = FindStation(c, s.ac[k].station);
        if (!used(si, static_cast<int>(k)) || !st->known) continue;
        const double h =
            GyrocompassHeading(s, s.static_periods[s.ac[k].period]);
        adj.delta = WrapRadSymmetric(s.ac[k].hz_rad + st->orientation_rad - h);
        found = true;
      }
      if (found) break;
    }
  }

  ceres::Problem::Options popt;
  popt.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(popt);
  static So3LeftManifold so3;
  std::vector<ceres::ResidualBlockId> residual_ids;
  adj.ac.clear();

  for (int si : spec.sets) {
    const SetData& s = c.sets[si];
    auto sb = std::make_unique<SetBlocks>();
    sb->set_index = si;
    sb->data = &s;
    const std::size_t n_knot = std::max<std::size_t>(
        1,
        static_cast<std::size_t>(std::lround(opt.knot_spacing_s * s.rate_hz)));
    const std::size_t n_chunk = std::max<std::size_t>(
        1,
        static_cast<std::size_t>(std::lround(opt.static_chunk_s * s.rate_hz)));
    const int P = static_cast<int>(s.static_periods.size());
    // Positions of the rests and the navigation-frame rate (platform_track.h).
    const PlatformTrack track(
        s, opt.use_positions ? StaticPeriodPositions(c, s)
                             : std::vector<GeodeticPosition>(P, c.site));
    auto add_pre = [&](std::size_t a, std::size_t z,
                       const Eigen::Vector3d& b, const Eigen::Vector3d& sc) {
      sb->pre.push_back(Preintegrate(s.samples, a, z, s.rate_hz, b, sc));
      const double t0 = s.samples[a].time_s;
      sb->pre_omega_in_n.push_back(
          track.MeanOmegaInNed(t0, t0 + sb->pre.back().dt_s));
    };

    // Initial bias from the first static period.
    const StaticPeriod& p0 = s.static_periods[0];
    EulerZyx e0 = LevelFromAccel(MeanAccel(s, p0));
    // Initial heading: a reading at a station whose orientation is known or
    // already initialised, else gyrocompassing.
    e0.yaw_rad = GyrocompassHeading(s, p0);
    for (std::size_t k = 0; k < s.ac.size(); ++k) {
      const AcObservation& a = s.ac[k];
      if (a.period != 0 || !used(si, static_cast<int>(k))) continue;
      if (!spec.per_occupation && station_init[a.station]) {
        e0.yaw_rad = a.hz_rad + adj.station_values[a.station] - adj.delta;
        break;
      }
      if (spec.per_occupation) {
        const StationPrior* st = FindStation(c, a.station);
        if (st->known) e0.yaw_rad = a.hz_rad + st->orientation_rad - adj.delta;
        break;
      }
    }
    Eigen::Matrix3d C = EulerToRotation(e0);
    const Eigen::Vector3d b0 =
        MeanRate(s, p0) -
        CaseToBody() * C.transpose() *
            EarthRateNed(track.StaticPosition(0).latitude_rad);
    for (int i = 0; i < 3; ++i) sb->bias[i] = b0(i);
    const Eigen::Vector3d scale0(adj.scale[0], adj.scale[1], adj.scale[2]);

    // States and pre-integrated intervals, dead-reckoning the initial values.
    sb->period_state.assign(P, -1);
    std::map<int, int> knot_of_reading;  // reading -> knot (knot chain)
    std::vector<std::size_t> state_count_guess;
    std::size_t total_states = P;
    for (int p = 0; p + 1 < P; ++p) {
      total_states += Boundaries(s.static_periods[p].end - 1,
                                 s.static_periods[p + 1].begin, n_knot)
                          .size();
    }
    total_states += s.ac.size();  // knots at readings' epochs (knot chain)
    sb->q.reserve(total_states);  // addresses must stay put
    auto propagate = [&](std::size_t a, std::size_t z,
                         const Eigen::Vector3d& omega_in_n) {
      for (std::size_t i = a; i < z; ++i) {
        const double dt = SampleDtS(s.samples, i, s.rate_hz);
        const Eigen::Vector3d w_c =
            (s.samples[i].omega_ib_c_rad_s - b0)
                .cwiseQuotient(Eigen::Vector3d::Ones() + scale0);
        C = ExpSO3(Eigen::Vector3d(-omega_in_n * dt)) * C *
            ExpSO3(Eigen::Vector3d(CaseToBody() * w_c * dt));
      }
    };
    for (int p = 0; p < P; ++p) {
      const StaticPeriod& sp = s.static_periods[p];
      if (p > 0) {
        // Re-level with this period's accelerometers, keep the heading.
        EulerZyx e = LevelFromAccel(MeanAccel(s, sp));
        e.yaw_rad = HeadingRad(C);
        C = EulerToRotation(e);
      }
      sb->period_state[p] = static_cast<int>(sb->q.size());
      sb->q.push_back(ToArray(RotationToQuaternion(Matrix3<double>(C))));
      // Static chunks over samples [begin, end - 1).
      const auto cb = Boundaries(sp.begin, sp.end - 1, n_chunk);
      for (std::size_t k = 0; k + 1 < cb.size(); ++k) {
        add_pre(cb[k], cb[k + 1], b0, scale0);
        sb->pre_states.emplace_back(sb->period_state[p], sb->period_state[p]);
      }
      if (p + 1 == P) break;
      // Motion to the next static period: samples [end - 1, next.begin),
      // with a knot at the epoch of each reading in it (knot chain).
      const auto in_ride = ReadingsInRide(s, p, sp.end - 1,
                                          s.static_periods[p + 1].begin);
      const auto kb = RideBoundaries(
          sp.end - 1, s.static_periods[p + 1].begin, n_knot, in_ride);
      int prev = sb->period_state[p];
      for (std::size_t k = 0; k + 1 < kb.size(); ++k) {
        add_pre(kb[k], kb[k + 1], b0, scale0);
        propagate(kb[k], kb[k + 1], sb->pre_omega_in_n.back());
        int next;
        if (k + 2 == kb.size()) {
          next = -1;  // the next static state, created in the next round
        } else {
          next = static_cast<int>(sb->q.size());
          sb->q.push_back(ToArray(RotationToQuaternion(Matrix3<double>(C))));
          for (const auto& [sample, reading] : in_ride)
            if (sample == kb[k + 1]) knot_of_reading[reading] = next;
        }
        sb->pre_states.emplace_back(prev, next);
        prev = next;
      }
    }
    // Resolve "next static state" links.
    {
      int p = 0;
      for (auto& ps : sb->pre_states) {
        if (ps.second == -1) {
          while (p < P && sb->period_state[p] <= ps.first) ++p;
          ps.second = sb->period_state[p];
        }
      }
    }
    sb->ac_state.assign(s.ac.size(), -1);
    for (std::size_t k = 0; k < s.ac.size(); ++k) {
      const auto knot = knot_of_reading.find(static_cast<int>(k));
      sb->ac_state[k] = knot != knot_of_reading.end()
                            ? knot->second
                            : sb->period_state[s.ac[k].period];
    }
    // Gauss-Markov bias segments (bias_drift_factor.h): consecutive pre
    // intervals of one static period or one ride, up to drift_segment_s
    // long; each starts at b0.
    if (drift) {
      double seg_t0 = 0.0, seg_t1 = 0.0;
      int prev_kind = std::numeric_limits<int>::min();
      for (std::size_t k = 0; k < sb->pre.size(); ++k) {
        const auto [from, to] = sb->pre_states[k];
        const int kind = from == to ? from : -1;  // static state, or a ride
        const double t0 = s.samples[sb->pre[k].begin].time_s;
        const double t1 = t0 + sb->pre[k].dt_s;
        if (sb->bias_nodes.empty() || kind != prev_kind ||
            t1 - seg_t0 > drift_segment_s * (1.0 + 1e-9)) {
          if (!sb->bias_nodes.empty())
            sb->node_t_s.push_back(0.5 * (seg_t0 + seg_t1));
          sb->bias_nodes.push_back(sb->bias);
          seg_t0 = t0;
        }
        seg_t1 = t1;
        prev_kind = kind;
        sb->pre_node.push_back(static_cast<int>(sb->bias_nodes.size()) - 1);
      }
      if (!sb->bias_nodes.empty())
        sb->node_t_s.push_back(0.5 * (seg_t0 + seg_t1));
    }
    adj.sets.push_back(std::move(sb));
  }

  // Occupation parameters (per set alone) and station initial values from
  // the initial attitudes.
  for (auto& sbp : adj.sets) {
    SetBlocks& sb = *sbp;
    const SetData& s = *sb.data;
    for (std::size_t k = 0; k < s.ac.size(); ++k) {
      if (!used(sb.set_index, static_cast<int>(k))) continue;
      const AcObservation& a = s.ac[k];
      double azimuth = 0.0;
      const Eigen::Matrix3d Cq =
          ToQuat(sb.q[sb.ac_state[k]]).toRotationMatrix();
      if (!AutocollimationAzimuth(Cq, adj.delta, adj.epsilon, a.v_rad,
                                  &azimuth)) {
        throw InputError(
            a.source_file.empty() ? s.name : a.source_file, a.source_line,
            "zenith angle of the AC reading cannot meet the prism edge");
      }
      const double o = WrapRadSymmetric(azimuth - a.hz_rad);
      if (spec.per_occupation) {
        if (!adj.occupation.count({sb.set_index, a.period})) {
          const StationPrior* st = FindStation(c, a.station);
          const bool first = adj.occupation.empty();
          adj.occupation[{sb.set_index, a.period}] =
              (first && st->known) ? st->orientation_rad : o;
        }
      } else if (!station_init[a.station]) {
        adj.station_values[a.station] = o;
        station_init[a.station] = true;
      }
    }
  }

  // Parameter blocks.
  adj.blocks.clear();
  adj.block_index.clear();
  auto add_block = [&](double* v, int size, const std::string& name,
                       bool selected, bool constant,
                       ceres::Manifold* manifold, int group = -1) {
    problem.AddParameterBlock(v, size, manifold);
    if (constant) {
      problem.SetParameterBlockConstant(v);
      return;
    }
    adj.block_index[v] = static_cast<int>(adj.blocks.size());
    adj.blocks.push_back({v, manifold ? manifold->TangentSize() : size, name,
                          selected, group});
  };
  add_block(&adj.delta, 1, "delta", true, !spec.estimate_delta, nullptr);
  add_block(&adj.epsilon, 1, "epsilon", true, !spec.estimate_epsilon, nullptr);
  // Scale: a subset manifold holds the fixed case axes (azt calibrate).
  adj.scale_axes.clear();
  std::vector<int> scale_fixed_axes;
  for (int i = 0; i < 3; ++i) {
    if (spec.scale_fixed[i]) {
      scale_fixed_axes.push_back(i);
    } else {
      adj.scale_axes.push_back(i);
    }
  }
  const bool scale_variable = spec.estimate_scale && !adj.scale_axes.empty();
  if (scale_variable && !scale_fixed_axes.empty()) {
    adj.scale_manifold =
        std::make_unique<ceres::SubsetManifold>(3, scale_fixed_axes);
  }
  if (!scale_variable) adj.scale_axes.clear();
  add_block(adj.scale.data(), 3, "gyro_scale", true, !scale_variable,
            adj.scale_manifold.get());
  if (spec.per_occupation) {
    bool first = true;
    for (auto& [key, value] : adj.occupation) {
      const SetData& s = c.sets[key.first];
      std::string station;
      for (const auto& a : s.ac)
        if (a.period == key.second) station = a.station;
      add_block(&value, 1,
                "o_" + station + "@" + std::to_string(key.second + 1), true,
                first, nullptr);
      first = false;
    }
  } else {
    for (auto& [name, value] : adj.station_values) {
      const StationPrior* st = FindStation(c, name);
      add_block(&value, 1, "o_" + name, true,
                st->known && !(st->sigma_rad > 0.0), nullptr);
      if (st->known && st->sigma_rad > 0.0) {
        residual_ids.push_back(problem.AddResidualBlock(
            PriorFactor<1>::Create(
                Eigen::Matrix<double, 1, 1>(st->orientation_rad),
                Eigen::Matrix<double, 1, 1>(st->sigma_rad)),
            nullptr, &value));
      }
    }
  }
  for (auto& sbp : adj.sets) {
    SetBlocks& sb = *sbp;
    const std::string sn = sb.data->name;
    add_block(sb.bias.data(), 3, "bias_" + sn, true, false, nullptr,
              sb.set_index);
    for (std::size_t k = 0; k < sb.bias_nodes.size(); ++k) {
      add_block(sb.bias_nodes[k].data(), 3,
                "bias_drift_" + sn + "#" + std::to_string(k), false, false,
                nullptr, sb.set_index);
    }
    std::vector<bool> is_static(sb.q.size(), false);
    for (int st : sb.period_state) is_static[st] = true;
    for (int st : sb.ac_state) is_static[st] = true;  // knots with readings
    for (std::size_t k = 0; k < sb.q.size(); ++k) {
      add_block(sb.q[k].data(), 4, "attitude_" + sn + "#" + std::to_string(k),
                is_static[k], false, &so3, sb.set_index);
    }
  }

  // Residual blocks.
  if (spec.estimate_delta && spec.delta_prior_sigma_rad > 0.0) {
    residual_ids.push_back(problem.AddResidualBlock(
        PriorFactor<1>::Create(
            Eigen::Matrix<double, 1, 1>(spec.delta0_rad),
            Eigen::Matrix<double, 1, 1>(spec.delta_prior_sigma_rad)),
        nullptr, &adj.delta));
  }
  if (spec.estimate_epsilon && spec.epsilon_prior_sigma_rad > 0.0) {
    residual_ids.push_back(problem.AddResidualBlock(
        PriorFactor<1>::Create(
            Eigen::Matrix<double, 1, 1>(spec.epsilon0_rad),
            Eigen::Matrix<double, 1, 1>(spec.epsilon_prior_sigma_rad)),
        nullptr, &adj.epsilon));
  }
  if (spec.prior != nullptr && spec.prior->size() > 0) {
    const CalibrationPrior& p = *spec.prior;
    std::vector<int> index;
    std::vector<double> x0;
    if (p.delta_rad) index.push_back(0), x0.push_back(*p.delta_rad);
    if (p.epsilon_rad) index.push_back(1), x0.push_back(*p.epsilon_rad);
    for (int i = 0; i < 3; ++i)
      if (p.scale[i]) index.push_back(2 + i), x0.push_back(*p.scale[i]);
    residual_ids.push_back(problem.AddResidualBlock(
        new CalibrationPriorFactor(
            index, Eigen::Map<const Eigen::VectorXd>(x0.data(), x0.size()),
            p.covariance),
        nullptr, &adj.delta, &adj.epsilon, adj.scale.data()));
  }
  if (scale_variable && (spec.scale_prior_sigma.array() > 0.0).all()) {
    residual_ids.push_back(problem.AddResidualBlock(
        PriorFactor<3>::Create(spec.scale0, spec.scale_prior_sigma), nullptr,
        adj.scale.data()));
  }
  const double bias_prior_sigma =
      c.imu.bias_offset_deg_per_h > 0.0
          ? DegPerHToRadPerS(c.imu.bias_offset_deg_per_h) / std::sqrt(3.0)
          : 0.0;
  for (auto& sbp : adj.sets) {
    SetBlocks& sb = *sbp;
    const SetData& s = *sb.data;
    if (bias_prior_sigma > 0.0) {
      residual_ids.push_back(problem.AddResidualBlock(
          PriorFactor<3>::Create(Eigen::Vector3d::Zero(),
                                 Eigen::Vector3d::Constant(bias_prior_sigma)),
          nullptr, sb.bias.data()));
    }
    if (!sb.bias_nodes.empty()) {
      const double sigma_gm =
          GaussMarkovSigmaPerBiasInstability() *
          DegPerHToRadPerS(c.imu.bias_instability_deg_per_h);
      residual_ids.push_back(problem.AddResidualBlock(
          GaussMarkovStartFactor::Create(sigma_gm), nullptr,
          sb.bias_nodes[0].data(), sb.bias.data()));
      for (std::size_t k = 0; k + 1 < sb.bias_nodes.size(); ++k) {
        residual_ids.push_back(problem.AddResidualBlock(
            GaussMarkovBiasFactor::Create(DiscreteGaussMarkov(
                sigma_gm, c.imu.bias_correlation_time_s,
                sb.node_t_s[k + 1] - sb.node_t_s[k])),
            nullptr, sb.bias_nodes[k].data(), sb.bias_nodes[k + 1].data(),
            sb.bias.data()));
      }
    }
    for (std::size_t k = 0; k < sb.pre.size(); ++k) {
      const PreintegratedRotation* pre = &sb.pre[k];
      const double sigma = arw * std::sqrt(pre->dt_s);
      const auto [from, to] = sb.pre_states[k];
      const Eigen::Vector3d& omega_in_n = sb.pre_omega_in_n[k];
      if (from == to) {
        residual_ids.push_back(problem.AddResidualBlock(
            GyroStaticFactor::Create(pre, omega_in_n, sigma), nullptr,
            sb.q[from].data(), sb.BiasOf(k), adj.scale.data()));
      } else {
        residual_ids.push_back(problem.AddResidualBlock(
            GyroBetweenFactor::Create(pre, omega_in_n, sigma), nullptr,
            sb.q[from].data(), sb.q[to].data(), sb.BiasOf(k),
            adj.scale.data()));
      }
    }
    for (std::size_t p = 0; p < s.static_periods.size(); ++p) {
      const StaticPeriod& sp = s.static_periods[p];
      const Eigen::Vector3d f = MeanAccel(s, sp);
      const double T = static_cast<double>(sp.end - sp.begin) / s.rate_hz;
      const double sigma_tilt =
          std::sqrt(accel_noise * accel_noise / T + accel_bias * accel_bias) /
          f.norm();
      residual_ids.push_back(
          problem.AddResidualBlock(StaticAccelFactor::Create(f, sigma_tilt),
                                   nullptr, sb.q[sb.period_state[p]].data()));
    }
    for (std::size_t k = 0; k < s.ac.size(); ++k) {
      if (!used(sb.set_index, static_cast<int>(k))) continue;
      const AcObservation& a = s.ac[k];
      double* o = nullptr;
      OrientationValue(adj, spec, sb.set_index, a.period, a.station, &o);
      ceres::LossFunction* loss =
          opt.huber_ac_k > 0.0 ? new ceres::HuberLoss(opt.huber_ac_k) : nullptr;
      AcRef ref;
      ref.set = sb.set_index;
      ref.index = static_cast<int>(k);
      ref.orientation = o;
      ref.station = a.station;
      ref.id = problem.AddResidualBlock(
          AcFactor::Create(a.hz_rad, a.v_rad, c.ac_sigma_rad), loss,
          sb.q[sb.ac_state[k]].data(), &adj.delta, &adj.epsilon, o);
      residual_ids.push_back(ref.id);
      adj.ac.push_back(ref);
    }
  }

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = opt.max_iterations;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.num_threads = opt.num_threads;
  so.logging_type = ceres::SILENT;
  for (int round = 0; round < 4; ++round) {
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    if (!summary.IsSolutionUsable()) {
      Refuse(c, "the batch adjustment did not converge: " + summary.message);
    }
    // Re-integrate where bias / scale moved beyond the linear range.
    bool again = false;
    const Eigen::Vector3d sc(adj.scale[0], adj.scale[1], adj.scale[2]);
    for (auto& sbp : adj.sets) {
      for (std::size_t k = 0; k < sbp->pre.size(); ++k) {
        const double* bk = sbp->BiasOf(k);
        const Eigen::Vector3d b(bk[0], bk[1], bk[2]);
        PreintegratedRotation& pre = sbp->pre[k];
        if (pre.Correction(b, sc).norm() > opt.reintegrate_threshold_rad) {
          pre = Preintegrate(sbp->data->samples, pre.begin, pre.end,
                             sbp->data->rate_hz, b, sc);
          again = true;
        }
      }
    }
    if (!again) break;
  }

  // Covariance and diagnostics.
  std::string error;
  int deficient = -1;
  if (!adj.cov.Compute(&problem, adj.blocks, residual_ids, opt.rank_tolerance,
                       &error, &deficient)) {
    throw RankDeficiency{deficient, error};
  }
  // Determinability: Jacobi scaling hides a column that is independent but
  // tiny (eps at level poses: dA/d eps ~ tilt ~ 1e-9). A sigma beyond any
  // physical meaning marks such a parameter as undetermined too.
  {
    const Eigen::MatrixXd& Qs = adj.cov.selected_covariance();
    for (std::size_t b = 0; b < adj.blocks.size(); ++b) {
      const ParameterBlockInfo& blk = adj.blocks[b];
      const int off = adj.cov.SelectedOffset(static_cast<int>(b));
      if (off < 0 || blk.name.rfind("attitude_", 0) == 0) continue;
      double bound = kMeaningfulAngleSigmaRad;
      if (blk.name == "gyro_scale") bound = kMeaningfulScaleSigma;
      if (blk.name.rfind("bias_", 0) == 0) bound = kMeaningfulBiasSigmaRadPerS;
      for (int k = 0; k < blk.tangent_size; ++k) {
        const double sigma = std::sqrt(std::max(0.0, Qs(off + k, off + k)));
        if (!(sigma < bound)) {
          std::ostringstream m;
          m << "the data cannot determine " << blk.name
            << " (a-posteriori sigma " << sigma << " exceeds " << bound << ")";
          throw RankDeficiency{static_cast<int>(b), m.str()};
        }
      }
    }
  }
  adj.num_residuals = 0;
  adj.omega = 0.0;
  for (double r : adj.cov.residuals()) adj.omega += r * r;
  adj.num_residuals = static_cast<int>(adj.cov.residuals().size());
  adj.num_parameters = 0;
  for (const auto& b : adj.blocks) adj.num_parameters += b.tangent_size;

  // Rows of the AC residuals: residual_ids order, each block's size.
  std::map<ceres::ResidualBlockId, int> row_of;
  {
    int row = 0;
    for (auto id : residual_ids) {
      row_of[id] = row;
      row += problem.GetCostFunctionForResidualBlock(id)->num_residuals();
    }
  }
  // The other rows, tagged with their set, for the group tests.
  {
    std::set<ceres::ResidualBlockId> ac_ids;
    for (const AcRef& ref : adj.ac) ac_ids.insert(ref.id);
    adj.imu_rows.clear();
    adj.set_parameters.assign(c.sets.size(), 0);
    for (const auto& b : adj.blocks) {
      if (b.group >= 0 && b.group < static_cast<int>(c.sets.size()))
        adj.set_parameters[b.group] += b.tangent_size;
    }
    std::vector<double*> pbs;
    for (auto id : residual_ids) {
      if (ac_ids.count(id)) continue;
      problem.GetParameterBlocksForResidualBlock(id, &pbs);
      int set = -1;
      for (double* pb : pbs) {
        auto it = adj.block_index.find(pb);
        if (it != adj.block_index.end() && adj.blocks[it->second].group >= 0)
          set = adj.blocks[it->second].group;
      }
      const int row = row_of.at(id);
      const int nr = problem.GetCostFunctionForResidualBlock(id)->num_residuals();
      for (int k = 0; k < nr; ++k) {
        ResidualRow rr;
        rr.kind = ResidualGroupKind::kImuSet;
        rr.set = set;
        rr.v = adj.cov.residuals()[row + k];
        adj.imu_rows.push_back(rr);
      }
    }
  }
  const double delta0 =
      BaardaNonCentrality(opt.alpha0_snooping, opt.beta_snooping);
  const Eigen::MatrixXd& Q = adj.cov.selected_covariance();
  const auto& J = adj.cov.jacobian();
  adj.diagnostics.clear();
  adj.ac_rows.clear();
  adj.ac_v.clear();
  for (const AcRef& ref : adj.ac) {
    const int row = row_of.at(ref.id);
    std::vector<std::pair<int, double>> a;  // selected index, value
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(J, row);
         it; ++it) {
      const int blk = adj.cov.ColumnBlock(static_cast<int>(it.col()));
      const int off = adj.cov.SelectedOffset(blk);
      CHECK_GE(off, 0) << "AC residual touches a non-selected block";
      a.emplace_back(
          off + adj.cov.ColumnOffsetInBlock(static_cast<int>(it.col())),
          it.value());
    }
    double q = 0.0;
    for (const auto& [i, ai] : a)
      for (const auto& [j, aj] : a) q += ai * Q(i, j) * aj;
    AcDiagnostic d;
    d.set = c.sets[ref.set].name;
    d.set_index = ref.set;
    d.observation = ref.index;
    d.station = ref.station;
    {
      const AcObservation& obs = c.sets[ref.set].ac[ref.index];
      d.time_s = obs.time_s;
      d.source_file = obs.source_file;
      d.source_line = obs.source_line;
    }
    d.sigma_rad = c.ac_sigma_rad;
    const double v = adj.cov.residuals()[row];
    d.residual_rad = v * c.ac_sigma_rad;
    d.redundancy = std::max(0.0, 1.0 - q);
    if (d.redundancy > 1e-9) {
      d.w = v / std::sqrt(d.redundancy);
      d.mdb_rad = delta0 * c.ac_sigma_rad / std::sqrt(d.redundancy);
    } else {
      d.w = 0.0;
      d.mdb_rad = std::numeric_limits<double>::infinity();
    }
    adj.diagnostics.push_back(d);
    adj.ac_rows.push_back(std::move(a));
    adj.ac_v.push_back(v);
  }
}

// Data snooping's "remove and re-adjust" for one AC reading k, as the exact
// update of the linearised adjustment (Sherman-Morrison; Koch 1999, 3.2):
// with a the reading's whitened Jacobian row (it touches only selected
// parameters: a static attitude, delta, epsilon, an orientation), v its
// whitened residual, Q the covariance and q = Q a, r = 1 - a^T q (the
// redundancy number), removing the row from the normal equations moves the
// optimum by
//   dx = q v / r,
// and gives Q' = Q + q q^T / r, Omega' = Omega - v^2 / r, for every other
// reading j (s_j = a_j^T q) v_j' = v_j + s_j v / r and r_j' = r_j - s_j^2/r.
// This is a re-adjustment, not an approximation of the test, as long as the
// model is linear over dx: the AC condition's curvature is of the order of
// the tilt (~1e-2), so for |dx| <= kMaxLinearStepRad the error is below
// 1e-2 * (1e-4)^2 = 1e-10 rad. Beyond that (a blunder of more than ~0.1
// gon) or for a reading the rest hardly controls (r < kMinLinearRedundancy)
// it returns false and the caller re-solves the whole adjustment. Cost
// O(m^2) against a full re-adjustment, which would make every false alarm
// of a large campaign (1 - (1 - alpha0)^n grows with the n readings) cost
// one more solve of all samples.
constexpr double kMaxLinearStepRad = 1e-4;
constexpr double kMinLinearRedundancy = 0.1;

bool RemoveReadingLinear(const CampaignData& c, const BatchOptions& opt,
                         std::size_t k, Adjustment* adj) {
  const Eigen::MatrixXd& Q = adj->cov.selected_covariance();
  const int m = static_cast<int>(Q.rows());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m);
  for (const auto& [i, ai] : adj->ac_rows[k]) q += Q.col(i) * ai;
  double aq = 0.0;
  for (const auto& [i, ai] : adj->ac_rows[k]) aq += ai * q(i);
  const double r = 1.0 - aq;
  if (!(r > kMinLinearRedundancy)) return false;
  const double v = adj->ac_v[k];
  const Eigen::VectorXd dx = q * (v / r);
  if (!(dx.cwiseAbs().maxCoeff() <= kMaxLinearStepRad)) return false;

  // Parameters (attitudes on their manifold).
  So3LeftManifold so3;
  for (std::size_t b = 0; b < adj->blocks.size(); ++b) {
    const ParameterBlockInfo& blk = adj->blocks[b];
    const int off = adj->cov.SelectedOffset(static_cast<int>(b));
    if (off < 0) continue;
    if (blk.name.rfind("attitude_", 0) == 0) {
      double plus[4];
      so3.Plus(blk.values, dx.data() + off, plus);
      std::copy(plus, plus + 4, blk.values);
    } else {
      for (int j = 0; j < blk.tangent_size; ++j) blk.values[j] += dx(off + j);
    }
  }
  // The other readings' residuals, redundancies, w and MDB.
  const double delta0 =
      BaardaNonCentrality(opt.alpha0_snooping, opt.beta_snooping);
  for (std::size_t j = 0; j < adj->diagnostics.size(); ++j) {
    if (j == k) continue;
    double sj = 0.0;
    for (const auto& [i, aj] : adj->ac_rows[j]) sj += aj * q(i);
    AcDiagnostic& d = adj->diagnostics[j];
    adj->ac_v[j] += sj * v / r;
    d.residual_rad = adj->ac_v[j] * c.ac_sigma_rad;
    d.redundancy = std::max(0.0, d.redundancy - sj * sj / r);
    if (d.redundancy > 1e-9) {
      d.w = adj->ac_v[j] / std::sqrt(d.redundancy);
      d.mdb_rad = delta0 * c.ac_sigma_rad / std::sqrt(d.redundancy);
    } else {
      d.w = 0.0;
      d.mdb_rad = std::numeric_limits<double>::infinity();
    }
  }
  adj->omega -= v * v / r;
  adj->num_residuals -= 1;
  adj->cov.RemoveObservation(q, r);
  adj->diagnostics.erase(adj->diagnostics.begin() + k);
  adj->ac_rows.erase(adj->ac_rows.begin() + k);
  adj->ac_v.erase(adj->ac_v.begin() + k);
  adj->ac.erase(adj->ac.begin() + k);
  return true;
}

// The covariance of the selected parameters with the AC readings of some
// stations rescaled (model_tests.h, per-group rescaling):
// Q + sum_k (s_g^2 - 1) q_k q_k^T, q_k = Q a_k, over the readings k of
// the stations g in `variance_factor_by_station`.
Eigen::MatrixXd CovarianceWithAcGroupsRescaled(
    const Adjustment& adj,
    const std::map<std::string, double>& variance_factor_by_station) {
  const Eigen::MatrixXd& Q = adj.cov.selected_covariance();
  Eigen::MatrixXd out = Q;
  for (std::size_t k = 0; k < adj.diagnostics.size(); ++k) {
    const auto it = variance_factor_by_station.find(adj.diagnostics[k].station);
    if (it == variance_factor_by_station.end()) continue;
    Eigen::VectorXd q = Eigen::VectorXd::Zero(Q.rows());
    for (const auto& [i, ai] : adj.ac_rows[k]) q += Q.col(i) * ai;
    out += (it->second - 1.0) * q * q.transpose();
  }
  return out;
}

// An internal parameter block named in the user's terms: which set, which
// rest (time span, IMU file, the readings in it) or ride, which station,
// with the likely cause of its being undetermined (estimator errors must
// never name only 'attitude_set02#0').
std::string DescribeBlock(const CampaignData& c, const Adjustment& adj,
                          const std::string& name) {
  auto span = [](const SetData& s, const StaticPeriod& p) {
    std::ostringstream m;
    m << "t = " << p.t0_s << " .. " << p.t1_s << " s (" << s.imu_file << ")";
    return m.str();
  };
  auto readings = [](const SetData& s, int period) {
    std::map<std::string, int> count;
    std::string first;
    for (const AcObservation& a : s.ac) {
      if (a.period != period) continue;
      ++count[a.station];
      if (first.empty())
        first = a.source_file + ":" + std::to_string(a.source_line);
    }
    if (count.empty()) return std::string("no readings");
    std::string r;
    for (const auto& [st, n] : count)
      r += (r.empty() ? "" : ", ") + std::to_string(n) + " reading(s) of " + st;
    return r + " from " + first;
  };
  const std::size_t hash = name.find('#');
  if (name.rfind("attitude_", 0) == 0 && hash != std::string::npos) {
    const std::string set = name.substr(9, hash - 9);
    const int state = std::atoi(name.c_str() + hash + 1);
    for (const auto& sbp : adj.sets) {
      const SetData& s = *sbp->data;
      if (s.name != set) continue;
      if (s.ac.empty()) {
        // Nothing ties the set's heading to a station: every attitude of
        // the set floats with it.
        return "the heading of set " + set + " (" + s.imu_file +
               "): the set has no TPS readings left. Likely cause: all its "
               "readings excluded (campaign exclude: by station or reading) "
               "or its TPS file empty; exclude the whole set ({set: " + set +
               ", reason: ...}) or give its readings";
      }
      const int P = static_cast<int>(sbp->period_state.size());
      for (int p = 0; p < P; ++p) {
        if (sbp->period_state[p] == state) {
          return "the attitude of set " + set + " in rest " +
                 std::to_string(p + 1) + ", " +
                 span(s, s.static_periods[p]) + ", " + readings(s, p) +
                 ". Likely cause: readings in this rest that contradict each "
                 "other or the rest's own gyro and accelerometer data (face-II "
                 "readings not reduced, readings of two stations, angles in "
                 "degrees, a gyro in the wrong unit or with a flipped axis) "
                 "or a rest too short to level; check these readings and the "
                 "rest's static interval";
        }
        if (p + 1 < P && sbp->period_state[p] < state &&
            state < sbp->period_state[p + 1]) {
          return "the attitude of set " + set + " during the ride from rest " +
                 std::to_string(p + 1) + " (" + span(s, s.static_periods[p]) +
                 ") to rest " + std::to_string(p + 2) + " (" +
                 span(s, s.static_periods[p + 1]) +
                 "). Likely cause: a gap or broken samples in the IMU log "
                 "during the ride, or static intervals that cut the ride; "
                 "check the log and static_intervals";
        }
      }
      return "an attitude of set " + set;
    }
  }
  if (name.rfind("bias_drift_", 0) == 0 || name.rfind("bias_", 0) == 0) {
    const std::string set = name.substr(name.rfind("bias_drift_", 0) == 0
                                            ? 11
                                            : 5);
    return "the gyro bias of set " + set.substr(0, set.find('#')) +
           ". Likely cause: rests too short or too few to separate the bias "
           "from the earth rate; give longer rests, or processing.bias_drift: "
           "constant";
  }
  if (name.rfind("o_", 0) == 0) {
    const std::string station = name.substr(2, name.find('@') - 2);
    std::string sets;
    for (const SetData& s : c.sets)
      for (const AcObservation& a : s.ac)
        if (a.station == station) {
          if (sets.find(s.name) == std::string::npos)
            sets += (sets.empty() ? "" : ", ") + s.name;
        }
    return "the orientation of station " + station + " (read in " +
           (sets.empty() ? std::string("no set") : "sets " + sets) +
           "). Likely cause: no transfer connects it to a known station; give "
           "its orientation_gon, or readings of it in a set that also reads "
           "a known station";
  }
  if (name == "delta") {
    return "the IMU-to-GAP1 offset delta. Likely cause: no known station is "
           "read; give a known station's orientation_gon, or "
           "imu_to_gap1_offset_gon as a number";
  }
  return "'" + name + "'";
}

// Solve with the observability policy: eps and scale are fixed with a
// message where the data cannot determine them; anything else is refused.
void SolveWithPolicy(const CampaignData& c, const BatchOptions& opt, Spec spec,
                     std::unique_ptr<Adjustment>* out,
                     std::vector<std::string>* messages) {
  for (int attempt = 0; attempt < 4; ++attempt) {
    auto adj = std::make_unique<Adjustment>();
    try {
      Solve(c, opt, spec, adj.get());
      *out = std::move(adj);
      return;
    } catch (const RankDeficiency& e) {
      const std::string name = e.block >= 0 ? adj->blocks[e.block].name
                                            : std::string("the adjustment");
      // delta undetermined while eps is free: with all readings at one
      // attitude dA/d(eps) is a fixed multiple of dA/d(delta), the two are
      // confounded; eps is the one the poses fail to see.
      if ((name == "epsilon" || name == "delta") && spec.estimate_epsilon) {
        spec.estimate_epsilon = false;
        messages->push_back(
            "epsilon (IMU-to-GAP1 tilt) is not observable from these data "
            "(level poses); "
            "fixed at " +
            std::to_string(RadToMgon(spec.epsilon0_rad)) + " mgon");
        continue;
      }
      if (name == "gyro_scale" && spec.estimate_scale) {
        spec.estimate_scale = false;
        messages->push_back(
            "gyro scale factors are not observable from these data (no large "
            "rotations "
            "against known directions); fixed at their prior values");
        continue;
      }
      // The user's terms first; the numbers behind it without the
      // internal parameter name.
      std::string detail = e.what;
      for (std::size_t at = detail.find(name);
           !name.empty() && at != std::string::npos;
           at = detail.find(name, at + 2))
        detail.replace(at, name.size(), "it");
      Refuse(c, "the batch adjustment cannot determine " +
                    DescribeBlock(c, *adj, name) + " (" + detail + ")");
    }
  }
  Refuse(c, "the batch adjustment could not settle its observability");
}

}  // namespace

bool ParseBiasDrift(const std::string& text, BiasDrift* out) {
  if (text == "auto") {
    *out = BiasDrift::kAuto;
  } else if (text == "constant") {
    *out = BiasDrift::kConstant;
  } else if (text == "gauss_markov") {
    *out = BiasDrift::kGaussMarkov;
  } else {
    return false;
  }
  return true;
}

const char* BiasDriftName(BiasDrift b) {
  switch (b) {
    case BiasDrift::kAuto:
      return "auto";
    case BiasDrift::kConstant:
      return "constant";
    case BiasDrift::kGaussMarkov:
      return "gauss_markov";
  }
  return "?";
}

bool UsesBiasDrift(const CampaignData& c, const BatchOptions& opt) {
  const bool has_model = c.imu.bias_instability_deg_per_h > 0.0 &&
                         c.imu.bias_correlation_time_s > 0.0;
  switch (opt.bias_drift) {
    case BiasDrift::kAuto:
      return has_model;
    case BiasDrift::kConstant:
      return false;
    case BiasDrift::kGaussMarkov:
      if (!has_model) {
        Refuse(c,
               "bias_drift: gauss_markov needs imu.bias_instability_deg_per_h "
               "> 0 and imu.bias_correlation_time_s > 0");
      }
      return true;
  }
  return false;
}

double BiasDriftSegmentS(const ImuErrorModel& imu, const BatchOptions& opt) {
  if (opt.bias_drift_spacing_s > 0.0) return opt.bias_drift_spacing_s;
  const double tau_s = imu.bias_correlation_time_s;
  const double sigma_gm = GaussMarkovSigmaPerBiasInstability() *
                          DegPerHToRadPerS(imu.bias_instability_deg_per_h);
  const double arw =
      ArwDegPerHPerSqrtHzToRadPerSqrtS(imu.arw_deg_per_h_per_sqrt_hz);
  double spacing = tau_s / 30.0;
  if (sigma_gm > 0.0 && arw > 0.0)
    spacing = std::min(spacing, arw * std::sqrt(0.06 * tau_s) / sigma_gm);
  return std::clamp(spacing, 1.0, 10.0);
}

namespace {

// The joint adjustment and the per-ride transfers on the campaign's rests
// as they are (RunBatch applies the knot chain first).
BatchResult RunBatchOnRests(const CampaignData& c, const BatchOptions& opt) {
  const auto t_start = std::chrono::steady_clock::now();
  BatchResult res;
  if (c.sets.empty()) Refuse(c, "the campaign has no sets");
  if (!(opt.knot_spacing_s >= 0.1 - 1e-12) ||
      !(opt.static_chunk_s >= 0.1 - 1e-12)) {
    Refuse(c,
           "knot spacing and static chunks must be >= 0.1 s (ARW weighting, "
           "docs/conventions.md)");
  }
  for (const auto& s : c.sets) ValidateSet(c, s);
  if (UsesBiasDrift(c, opt)) {
    std::ostringstream m;
    m << "gyro bias: Gauss-Markov drift (tau_c " << c.imu.bias_correlation_time_s
      << " s, BI " << c.imu.bias_instability_deg_per_h
      << " deg/h) on bias segments of " << BiasDriftSegmentS(c.imu, opt)
      << " s";
    res.messages.push_back(m.str());
  }

  Spec joint;
  for (int i = 0; i < static_cast<int>(c.sets.size()); ++i)
    joint.sets.push_back(i);
  joint.estimate_delta =
      !c.delta_rad.has_value() || opt.delta_prior_sigma_rad > 0.0;
  joint.delta0_rad = c.delta_rad.value_or(0.0);
  joint.delta_prior_sigma_rad = c.delta_rad ? opt.delta_prior_sigma_rad : 0.0;
  joint.estimate_epsilon =
      !c.epsilon_rad.has_value() || opt.epsilon_prior_sigma_rad > 0.0;
  joint.epsilon0_rad = c.epsilon_rad.value_or(0.0);
  joint.epsilon_prior_sigma_rad =
      c.epsilon_rad ? opt.epsilon_prior_sigma_rad : 0.0;
  switch (opt.scale_mode) {
    case ScaleMode::kAuto:
      joint.estimate_scale = c.imu.gyro_scale_ppm > 0.0;
      joint.scale_prior_sigma =
          Eigen::Vector3d::Constant(c.imu.gyro_scale_ppm * 1e-6);
      if (!joint.estimate_scale &&
          !(opt.calibration_prior &&
            (opt.calibration_prior->scale[0] || opt.calibration_prior->scale[1] ||
             opt.calibration_prior->scale[2])))
        res.messages.push_back(
            "gyro scale factors fixed at 0: the IMU model gives no prior");
      break;
    case ScaleMode::kFixed:
      joint.estimate_scale = false;
      break;
    case ScaleMode::kFree:
      joint.estimate_scale = true;
      break;
  }

  joint.scale_fixed = opt.scale_axis_fixed;
  // A calibration file: its parameters are estimated with its joint prior.
  if (opt.calibration_prior) {
    const CalibrationPrior& p = *opt.calibration_prior;
    if (p.covariance.rows() != p.size() || p.covariance.cols() != p.size()) {
      Refuse(c, "calibration prior: covariance size does not match");
    }
    joint.prior = &p;
    if (p.delta_rad) {
      joint.estimate_delta = true;
      joint.delta0_rad = *p.delta_rad;
      joint.delta_prior_sigma_rad = 0.0;
    }
    if (p.epsilon_rad) {
      joint.estimate_epsilon = true;
      joint.epsilon0_rad = *p.epsilon_rad;
      joint.epsilon_prior_sigma_rad = 0.0;
    }
    bool any_scale = false;
    for (int i = 0; i < 3; ++i) any_scale |= p.scale[i].has_value();
    if (any_scale) {
      joint.estimate_scale = true;
      joint.scale_prior_sigma.setZero();
      for (int i = 0; i < 3; ++i) {
        joint.scale0(i) = p.scale[i].value_or(0.0);
        joint.scale_fixed[i] = !p.scale[i].has_value();
      }
    }
  }

  // Structural observability.
  bool any_known_read = false;
  for (const auto& st : c.stations) {
    int n = 0;
    for (const auto& s : c.sets)
      for (const auto& a : s.ac) n += a.station == st.name;
    if (n == 0) {
      res.messages.push_back("station " + st.name +
                             " has no readings: not estimated");
    }
    any_known_read |= st.known && n > 0;
  }
  const bool delta_from_file =
      opt.calibration_prior && opt.calibration_prior->delta_rad;
  if (!c.delta_rad.has_value() && !any_known_read && !delta_from_file) {
    Refuse(c,
           "imu_to_gap1_offset_gon is 'estimate' but no station with a known "
           "orientation has readings: delta and the station orientations share "
           "one "
           "unobservable rotation (o_j + c, delta + c); give delta or a known "
           "station");
  }

  // Occupations whose readings contradict each other (model_tests.h).
  res.inconsistent_occupations = FindInconsistentOccupations(c);
  for (const InconsistentOccupation& io : res.inconsistent_occupations)
    for (int k : io.excluded) joint.excluded.insert({io.set_index, k});

  // Joint adjustment with iterative data snooping.
  for (const auto& s : c.sets) res.ac_readings += static_cast<int>(s.ac.size());
  std::unique_ptr<Adjustment> adj;
  const double k_crit = NormalQuantile(1.0 - 0.5 * opt.alpha0_snooping);
  bool solve = true;
  for (int round = 1;; ++round) {
    if (solve) {
      adj.reset();  // one adjustment in memory at a time (peak memory)
      SolveWithPolicy(c, opt, joint, &adj, &res.messages);
    }
    if (!opt.data_snooping) break;
    std::size_t worst = adj->diagnostics.size();
    for (std::size_t k = 0; k < adj->diagnostics.size(); ++k) {
      const AcDiagnostic& d = adj->diagnostics[k];
      if (d.redundancy > 1e-6 &&
          (worst == adj->diagnostics.size() ||
           std::abs(d.w) > std::abs(adj->diagnostics[worst].w)))
        worst = k;
    }
    if (worst == adj->diagnostics.size() ||
        std::abs(adj->diagnostics[worst].w) <= k_crit)
      break;
    const AcDiagnostic& d = adj->diagnostics[worst];
    // The stop rule (model_tests.h): removal stops and the set is declared
    // inconsistent instead of snooping on through a systematic error.
    {
      std::vector<std::pair<std::string, std::string>> removed;
      for (const Outlier& o : res.outliers) removed.emplace_back(o.set, o.station);
      const int period = c.sets[d.set_index].ac[d.observation].period;
      res.snooping_stop =
          CheckSnoopingStop(removed, d.set, d.station, period, d.w,
                            res.ac_readings, !res.outliers.empty());
      if (!res.snooping_stop.stopped &&
          static_cast<int>(res.outliers.size()) >= opt.max_outliers) {
        res.snooping_stop.stopped = true;
        res.snooping_stop.rule = "limit";
        res.snooping_stop.set = d.set;
        res.snooping_stop.station = d.station;
        res.snooping_stop.period = period;
        res.snooping_stop.w = d.w;
        res.snooping_stop.removed = static_cast<int>(res.outliers.size());
        res.snooping_stop.message =
            "data snooping reached its limit of " +
            std::to_string(opt.max_outliers) +
            " removed readings with |w| still above the critical value";
      }
      if (res.snooping_stop.stopped) break;
    }
    Outlier o;
    o.set = d.set;
    o.set_index = d.set_index;
    o.observation = d.observation;
    o.period = c.sets[d.set_index].ac[d.observation].period;
    o.station = d.station;
    o.time_s = d.time_s;
    o.source_file = d.source_file;
    o.source_line = d.source_line;
    o.w = d.w;
    o.residual_rad = d.residual_rad;
    o.iteration = round;
    res.outliers.push_back(o);
    joint.excluded.insert({d.set_index, d.observation});
    solve = opt.snooping_full_resolve ||
            !RemoveReadingLinear(c, opt, worst, adj.get());
  }

  // Joint results.
  const Eigen::MatrixXd& Q = adj->cov.selected_covariance();
  auto sigma_of = [&](const double* v, int k) {
    auto it = adj->block_index.find(v);
    if (it == adj->block_index.end()) return 0.0;
    const int off = adj->cov.SelectedOffset(it->second);
    return off < 0 ? 0.0 : std::sqrt(std::max(0.0, Q(off + k, off + k)));
  };
  res.delta_rad = WrapRad0To2Pi(adj->delta);
  res.delta_estimated = adj->block_index.count(&adj->delta) > 0;
  res.delta_sigma_rad = sigma_of(&adj->delta, 0);
  res.epsilon_rad = adj->epsilon;
  res.epsilon_estimated = adj->block_index.count(&adj->epsilon) > 0;
  res.epsilon_sigma_rad = sigma_of(&adj->epsilon, 0);
  res.scale_estimated = adj->block_index.count(adj->scale.data()) > 0;
  for (int i = 0; i < 3; ++i) res.scale(i) = adj->scale[i];
  if (res.scale_estimated) {
    for (std::size_t k = 0; k < adj->scale_axes.size(); ++k) {
      const int axis = adj->scale_axes[k];
      res.scale_axis_estimated[axis] = true;
      res.scale_sigma(axis) = sigma_of(adj->scale.data(), static_cast<int>(k));
    }
  }
  for (const auto& st : c.stations) {
    StationEstimate e;
    e.name = st.name;
    e.known = st.known;
    for (const auto& s : c.sets)
      for (const auto& a : s.ac) e.readings += a.station == st.name;
    auto it = adj->station_values.find(st.name);
    if (it != adj->station_values.end()) {
      e.orientation_rad = WrapRad0To2Pi(it->second);
      e.estimated = adj->block_index.count(&it->second) > 0;
      e.sigma_rad = sigma_of(&it->second, 0);
    } else {
      e.orientation_rad = st.known ? st.orientation_rad : 0.0;
      e.sigma_rad = st.known ? st.sigma_rad : 0.0;
    }
    res.stations.push_back(e);
  }
  for (const auto& sbp : adj->sets) {
    SetEstimate se;
    se.name = sbp->data->name;
    for (int i = 0; i < 3; ++i) {
      se.bias_c_rad_s(i) = sbp->bias[i];
      se.bias_sigma_c_rad_s(i) = sigma_of(sbp->bias.data(), i);
    }
    for (std::size_t k = 0; k < sbp->bias_nodes.size(); ++k) {
      se.bias_drift_t_s.push_back(sbp->node_t_s[k]);
      se.bias_drift_c_rad_s.emplace_back(sbp->bias_nodes[k][0],
                                         sbp->bias_nodes[k][1],
                                         sbp->bias_nodes[k][2]);
    }
    for (int st : sbp->period_state) {
      se.static_attitudes.push_back(QuaternionToEuler(ToQuat(sbp->q[st])));
      se.static_heading_sigma_rad.push_back(sigma_of(sbp->q[st].data(), 2));
    }
    res.sets.push_back(se);
  }
  // Covariance report: calibration, stations, biases (selected, non-attitude).
  {
    std::vector<int> idx;
    for (std::size_t b = 0; b < adj->blocks.size(); ++b) {
      const auto& blk = adj->blocks[b];
      if (!blk.selected || blk.name.rfind("attitude_", 0) == 0) continue;
      const int off = adj->cov.SelectedOffset(static_cast<int>(b));
      for (int k = 0; k < blk.tangent_size; ++k) {
        std::string name = blk.name;
        std::string unit = "rad";
        if (blk.name == "gyro_scale") {
          name += std::string("_") + "xyz"[adj->scale_axes[k]];
        } else if (blk.tangent_size == 3) {
          name += std::string("_") + "xyz"[k];
        }
        if (blk.name.rfind("bias_", 0) == 0) unit = "rad/s";
        if (blk.name == "gyro_scale") unit = "1";
        res.covariance.parameters.push_back(name);
        res.covariance.units.push_back(unit);
        idx.push_back(off + k);
      }
    }
    res.covariance.matrix.resize(idx.size(), idx.size());
    for (std::size_t i = 0; i < idx.size(); ++i)
      for (std::size_t j = 0; j < idx.size(); ++j)
        res.covariance.matrix(i, j) = Q(idx[i], idx[j]);
  }
  res.ac = adj->diagnostics;
  res.num_residuals = adj->num_residuals;
  res.num_parameters = adj->num_parameters;
  res.global_test.statistic = adj->omega;
  res.global_test.dof = adj->num_residuals - adj->num_parameters;
  res.global_test.alpha = opt.alpha_global;
  if (res.global_test.dof > 0) {
    res.variance_factor = adj->omega / res.global_test.dof;
    res.global_test.quantile =
        ChiSquareQuantile(1.0 - opt.alpha_global, res.global_test.dof);
    res.global_test.passed =
        res.global_test.statistic <= res.global_test.quantile;
  }

  // Model tests (model_tests.h): groups, lost occupations.
  res.w_critical = k_crit;
  std::map<std::string, double> per_group;  // AC groups rescaled alone
  {
    GroupTestInput in;
    in.rows = adj->imu_rows;
    for (const AcDiagnostic& d : adj->diagnostics) {
      ResidualRow rr;
      rr.kind = ResidualGroupKind::kAcStation;
      rr.set = d.set_index;
      rr.station = d.station;
      rr.v = d.residual_rad / d.sigma_rad;
      rr.redundancy = d.redundancy;
      in.rows.push_back(rr);
    }
    for (const auto& s : c.sets) in.set_names.push_back(s.name);
    in.set_parameters = adj->set_parameters;
    in.num_residuals = adj->num_residuals;
    in.num_parameters = adj->num_parameters;
    res.group_tests = RunGroupTests(in, opt.alpha_global);
    per_group = AcGroupsToRescale(res.group_tests);
    if (!per_group.empty()) {
      const Eigen::MatrixXd Qr =
          CovarianceWithAcGroupsRescaled(*adj, per_group);
      for (StationEstimate& e : res.stations) {
        auto it = adj->station_values.find(e.name);
        if (it == adj->station_values.end()) continue;
        auto bi = adj->block_index.find(&it->second);
        if (bi == adj->block_index.end()) continue;
        const int off = adj->cov.SelectedOffset(bi->second);
        if (off >= 0) e.sigma_rescaled_rad = std::sqrt(std::max(0.0, Qr(off, off)));
      }
    }
    for (int si = 0; si < static_cast<int>(c.sets.size()); ++si) {
      const SetData& s = c.sets[si];
      std::map<std::pair<int, std::string>, std::pair<int, int>> occ;
      for (std::size_t k = 0; k < s.ac.size(); ++k) {
        auto& n = occ[{s.ac[k].period, s.ac[k].station}];
        ++n.first;
        n.second += joint.excluded.count({si, static_cast<int>(k)}) ? 1 : 0;
      }
      for (const auto& [key, n] : occ) {
        if (n.first > 0 && n.second == n.first) {
          res.lost_occupations.push_back(
              {s.name, key.second, key.first, n.first});
        }
      }
    }
  }

  // Per-ride transfers: each set alone, one orientation per static period
  // with readings, its first as datum; calibration at the joint values.
  if (opt.per_ride_transfers) {
    std::vector<std::pair<std::string, double>> tvar;  // name, for covariance
    std::vector<Eigen::MatrixXd> tblocks;
    for (int si = 0; si < static_cast<int>(c.sets.size()); ++si) {
      const SetData& s = c.sets[si];
      std::vector<int> periods;
      std::vector<std::string> station_of;
      for (std::size_t k = 0; k < s.ac.size(); ++k) {
        if (joint.excluded.count({si, static_cast<int>(k)})) continue;
        if (periods.empty() || periods.back() != s.ac[k].period) {
          if (std::find(periods.begin(), periods.end(), s.ac[k].period) ==
              periods.end()) {
            periods.push_back(s.ac[k].period);
            station_of.push_back(s.ac[k].station);
          }
        }
      }
      if (periods.size() < 2) continue;
      // Transfers run in time order of the periods.
      std::vector<std::size_t> order(periods.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return periods[a] < periods[b];
      });
      Spec one;
      one.sets = {si};
      one.per_occupation = true;
      one.delta0_rad = adj->delta;
      one.epsilon0_rad = adj->epsilon;
      one.estimate_scale = res.scale_estimated;
      one.scale0 = res.scale;
      one.scale_prior_sigma = res.scale_sigma.cwiseMax(1e-12);
      for (int i = 0; i < 3; ++i)
        one.scale_fixed[i] = !res.scale_axis_estimated[i];
      one.excluded = joint.excluded;
      std::unique_ptr<Adjustment> a1;
      std::vector<std::string> msg;
      SolveWithPolicy(c, opt, one, &a1, &msg);
      const Eigen::MatrixXd& Q1 = a1->cov.selected_covariance();
      auto var_index = [&](int period) {
        double* v = &a1->occupation.at({si, period});
        auto it = a1->block_index.find(v);
        return it == a1->block_index.end() ? -1
                                           : a1->cov.SelectedOffset(it->second);
      };
      const std::size_t nt = order.size() - 1;
      Eigen::MatrixXd G = Eigen::MatrixXd::Zero(nt, Q1.rows());
      for (std::size_t t = 0; t < nt; ++t) {
        const int pa = periods[order[t]], pb = periods[order[t + 1]];
        TransferEstimate te;
        te.set = s.name;
        te.from = station_of[order[t]];
        te.to = station_of[order[t + 1]];
        te.from_period = pa;
        te.to_period = pb;
        te.orientation_offset_rad = WrapRadSymmetric(
            a1->occupation.at({si, pb}) - a1->occupation.at({si, pa}));
        const int ia = var_index(pa), ib = var_index(pb);
        if (ib >= 0) G(t, ib) += 1.0;
        if (ia >= 0) G(t, ia) -= 1.0;
        const Eigen::MatrixXd V = G.row(t) * Q1 * G.row(t).transpose();
        te.sigma_rad = std::sqrt(std::max(0.0, V(0, 0)));
        res.transfers.push_back(te);
        res.transfer_covariance.parameters.push_back(s.name + ":" + te.from +
                                                     "->" + te.to);
        res.transfer_covariance.units.push_back("rad");
      }
      tblocks.push_back(G * Q1 * G.transpose());
      if (!per_group.empty()) {
        const Eigen::MatrixXd Vr =
            G * CovarianceWithAcGroupsRescaled(*a1, per_group) * G.transpose();
        for (std::size_t t = 0; t < nt; ++t)
          res.transfers[res.transfers.size() - nt + t].sigma_rescaled_rad =
              std::sqrt(std::max(0.0, Vr(t, t)));
      }
    }
    const int nt = static_cast<int>(res.transfers.size());
    res.transfer_covariance.matrix = Eigen::MatrixXd::Zero(nt, nt);
    int o = 0;
    for (const auto& b : tblocks) {
      res.transfer_covariance.matrix.block(o, o, b.rows(), b.cols()) = b;
      o += static_cast<int>(b.rows());
    }
  }
  res.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start)
          .count();
  return res;
}

}  // namespace

BatchResult RunBatch(const CampaignData& c, const BatchOptions& opt) {
  if (!opt.knot_chain) return RunBatchOnRests(c, opt);
  // The knot chain (docs/rests.md): the rest check's chunk test on the
  // rests' edges. Its statistic is that of the static gyro residuals
  // (rate - bias - earth rate, chunk against the rest of the rest: bias
  // and earth rate cancel), so it does not depend on the solve and the
  // adjustment is solved once, on the shortened rests.
  CampaignData knotted = c;
  RestCheckOptions edge;
  edge.alpha = opt.knot_chain_alpha;
  edge.chunk_s = opt.static_chunk_s;
  const std::vector<KnotMove> moves = MoveTurningEdges(
      &knotted, MotionOptionsForImu(MotionDetectionOptions(), c.imu), edge);
  BatchResult res = RunBatchOnRests(moves.empty() ? c : knotted, opt);
  for (const KnotMove& k : moves) {
    std::ostringstream m;
    m << "knot chain: set " << k.set << ", rest " << k.period + 1 << ": "
      << k.duration_s << " s at its " << (k.at_start ? "start" : "end")
      << " (t = " << k.t0_s << " .. " << k.t1_s
      << " s) still turned and was moved into the ride";
    res.messages.push_back(m.str());
  }
  res.knots = moves;
  return res;
}

}  // namespace batch
}  // namespace azt
