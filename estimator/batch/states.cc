// A set's states (adjustment.h): one attitude per rest, knots on the
// ride grid with a knot at the epoch of each reading in a ride (the knot
// chain), the pre-integrated intervals between them, their initial values
// by dead reckoning, and the Gauss-Markov bias segments.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "estimator/batch/adjustment.h"
#include "estimator/batch/platform_track.h"
#include "estimator/batch/settle.h"
#include "io/errors.h"
#include "models/conventions.h"
#include "models/earth.h"

namespace azt {
namespace batch {
namespace detail {

[[noreturn]] void Refuse(const CampaignData& c, const std::string& what) {
  throw InputError(c.name.empty() ? "campaign" : c.name, 0, what);
}

const StationPrior* FindStation(const CampaignData& c,
                                const std::string& name) {
  for (const auto& s : c.stations)
    if (s.name == name) return &s;
  return nullptr;
}

namespace {

EulerZyx LevelFromAccel(const Eigen::Vector3d& f_c) {
  const Eigen::Vector3d f_b = CaseToBody() * f_c;
  EulerZyx e;
  e.roll_rad = std::atan2(-f_b.y(), -f_b.z());
  e.pitch_rad = std::atan2(f_b.x(), std::hypot(f_b.y(), f_b.z()));
  return e;
}

Eigen::Vector3d MeanRate(const SetData& s, const StaticPeriod& p) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (std::size_t i = p.begin; i < p.end; ++i)
    m += s.samples[i].omega_ib_c_rad_s;
  return m / static_cast<double>(p.end - p.begin);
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

// Builds one set's states: the knot grids, the track of positions and the
// attitude dead-reckoned from the first rest.
class SetStateBuilder {
 public:
  SetStateBuilder(const CampaignData& c, const BatchOptions& opt,
                  const Spec& spec, const Adjustment& adj, int set)
      : c_(c),
        spec_(spec),
        adj_(adj),
        s_(c.sets[set]),
        sb_(std::make_unique<SetBlocks>()),
        n_knot_(SamplesOf(opt.knot_spacing_s)),
        n_chunk_(SamplesOf(opt.static_chunk_s)),
        P_(static_cast<int>(s_.static_periods.size())),
        track_(s_, opt.use_positions
                       ? StaticPeriodPositions(c, s_)
                       : std::vector<GeodeticPosition>(P_, c.site)) {
    sb_->set_index = set;
    sb_->data = &s_;
  }

  std::unique_ptr<SetBlocks> Build(bool drift, double drift_segment_s) {
    InitialAttitudeAndBias();
    StatesAndIntervals();
    ResolveNextStaticLinks();
    ReadingStates();
    BuildSettleBlocks(sb_.get());
    if (drift) BiasSegments(drift_segment_s);
    return std::move(sb_);
  }

 private:
  std::size_t SamplesOf(double seconds) const {
    return std::max<std::size_t>(
        1, static_cast<std::size_t>(std::lround(seconds * s_.rate_hz)));
  }

  void AddPre(std::size_t a, std::size_t z) {
    sb_->pre.push_back(Preintegrate(s_.samples, a, z, s_.rate_hz, b0_,
                                    scale0_));
    const double t0 = s_.samples[a].time_s;
    sb_->pre_omega_in_n.push_back(
        track_.MeanOmegaInNed(t0, t0 + sb_->pre.back().dt_s));
  }

  // Levelling of the first rest; heading from a reading at a station whose
  // orientation is known or already initialised, else gyrocompassing; the
  // bias as the first rest's mean rate less the earth rate.
  void InitialAttitudeAndBias() {
    const int si = sb_->set_index;
    const StaticPeriod& p0 = s_.static_periods[0];
    EulerZyx e0 = LevelFromAccel(MeanAccel(s_, p0));
    e0.yaw_rad = GyrocompassHeading(s_, p0);
    for (std::size_t k = 0; k < s_.ac.size(); ++k) {
      const AcObservation& a = s_.ac[k];
      if (a.period != 0 || !spec_.Used(si, static_cast<int>(k))) continue;
      if (!spec_.per_occupation && adj_.station_init.at(a.station)) {
        e0.yaw_rad =
            a.hz_rad + adj_.station_values.at(a.station) - adj_.delta;
        break;
      }
      if (spec_.per_occupation) {
        const StationPrior* st = FindStation(c_, a.station);
        if (st->known) e0.yaw_rad = a.hz_rad + st->orientation_rad - adj_.delta;
        break;
      }
    }
    C_ = EulerToRotation(e0);
    b0_ = MeanRate(s_, p0) -
          CaseToBody() * C_.transpose() *
              EarthRateNed(track_.StaticPosition(0).latitude_rad);
    for (int i = 0; i < 3; ++i) sb_->bias[i] = b0_(i);
    scale0_ = Eigen::Vector3d(adj_.scale[0], adj_.scale[1], adj_.scale[2]);
  }

  void Propagate(std::size_t a, std::size_t z,
                 const Eigen::Vector3d& omega_in_n) {
    NavigationFrameSteps frame_steps;
    for (std::size_t i = a; i < z; ++i) {
      const double dt = SampleDtS(s_.samples, i, s_.rate_hz);
      const Eigen::Vector3d w_c =
          (s_.samples[i].omega_ib_c_rad_s - b0_)
              .cwiseQuotient(Eigen::Vector3d::Ones() + scale0_);
      C_ = frame_steps.Of(omega_in_n, dt) * C_ *
           ExpSO3(Eigen::Vector3d(CaseToBody() * w_c * dt));
    }
  }

  int PushState() {
    sb_->q.push_back(ToArray(RotationToQuaternion(Matrix3<double>(C_))));
    return static_cast<int>(sb_->q.size()) - 1;
  }

  // States and pre-integrated intervals, dead-reckoning the initial values:
  // per rest one state and its static chunks, per ride the knots.
  void StatesAndIntervals() {
    sb_->period_state.assign(P_, -1);
    std::size_t total_states = P_;
    for (int p = 0; p + 1 < P_; ++p) {
      total_states += Boundaries(s_.static_periods[p].end - 1,
                                 s_.static_periods[p + 1].begin, n_knot_)
                          .size();
    }
    total_states += s_.ac.size();  // knots at readings' epochs (knot chain)
    sb_->q.reserve(total_states);  // addresses must stay put
    for (int p = 0; p < P_; ++p) {
      const StaticPeriod& sp = s_.static_periods[p];
      if (p > 0) {
        // Re-level with this period's accelerometers, keep the heading.
        EulerZyx e = LevelFromAccel(MeanAccel(s_, sp));
        e.yaw_rad = HeadingRad(C_);
        C_ = EulerToRotation(e);
        // A modelled settle: C_ is the attitude at its start, t0; the
        // rest's state is C_n_b(t0) Exp(-theta_b) (settle.h).
        if (sp.settle_modelled) C_ = C_ * ExpSO3(Eigen::Vector3d(-sp.settle_theta_b_rad));
      }
      sb_->period_state[p] = PushState();
      // Static chunks over samples [begin, end - 1).
      const auto cb = Boundaries(sp.begin, sp.end - 1, n_chunk_);
      for (std::size_t k = 0; k + 1 < cb.size(); ++k) {
        AddPre(cb[k], cb[k + 1]);
        sb_->pre_states.emplace_back(sb_->period_state[p],
                                     sb_->period_state[p]);
      }
      if (p + 1 < P_) Ride(p);
    }
  }

  // Motion from rest p to the next one: samples [end - 1, next.begin),
  // with a knot at the epoch of each reading in it (knot chain).
  void Ride(int p) {
    const std::size_t a = s_.static_periods[p].end - 1;
    const std::size_t z = s_.static_periods[p + 1].begin;
    const auto in_ride = ReadingsInRide(s_, p, a, z);
    const auto kb = RideBoundaries(a, z, n_knot_, in_ride);
    int prev = sb_->period_state[p];
    for (std::size_t k = 0; k + 1 < kb.size(); ++k) {
      AddPre(kb[k], kb[k + 1]);
      Propagate(kb[k], kb[k + 1], sb_->pre_omega_in_n.back());
      int next = -1;  // the next static state, created in the next round
      if (k + 2 < kb.size()) {
        next = PushState();
        for (const auto& [sample, reading] : in_ride)
          if (sample == kb[k + 1]) knot_of_reading_[reading] = next;
      }
      sb_->pre_states.emplace_back(prev, next);
      prev = next;
    }
  }

  // Resolve "next static state" links.
  void ResolveNextStaticLinks() {
    int p = 0;
    for (auto& ps : sb_->pre_states) {
      if (ps.second == -1) {
        while (p < P_ && sb_->period_state[p] <= ps.first) ++p;
        ps.second = sb_->period_state[p];
      }
    }
  }

  // Each reading's state: a knot at its epoch, else its rest's.
  void ReadingStates() {
    sb_->ac_state.assign(s_.ac.size(), -1);
    for (std::size_t k = 0; k < s_.ac.size(); ++k) {
      const auto knot = knot_of_reading_.find(static_cast<int>(k));
      sb_->ac_state[k] = knot != knot_of_reading_.end()
                             ? knot->second
                             : sb_->period_state[s_.ac[k].period];
    }
  }

  // Gauss-Markov bias segments (bias_drift_factor.h): consecutive pre
  // intervals of one static period or one ride, up to drift_segment_s
  // long; each starts at b0.
  void BiasSegments(double drift_segment_s) {
    SetBlocks& sb = *sb_;
    double seg_t0 = 0.0, seg_t1 = 0.0;
    int prev_kind = std::numeric_limits<int>::min();
    for (std::size_t k = 0; k < sb.pre.size(); ++k) {
      const auto [from, to] = sb.pre_states[k];
      const int kind = from == to ? from : -1;  // static state, or a ride
      const double t0 = s_.samples[sb.pre[k].begin].time_s;
      const double t1 = t0 + sb.pre[k].dt_s;
      if (sb.bias_nodes.empty() || kind != prev_kind ||
          t1 - seg_t0 > drift_segment_s * (1.0 + 1e-9)) {
        if (!sb.bias_nodes.empty())
          sb.node_t_s.push_back(0.5 * (seg_t0 + seg_t1));
        sb.bias_nodes.push_back(sb.bias);
        seg_t0 = t0;
      }
      seg_t1 = t1;
      prev_kind = kind;
      sb.pre_node.push_back(static_cast<int>(sb.bias_nodes.size()) - 1);
    }
    if (!sb.bias_nodes.empty()) sb.node_t_s.push_back(0.5 * (seg_t0 + seg_t1));
  }

  const CampaignData& c_;
  const Spec& spec_;
  const Adjustment& adj_;
  const SetData& s_;
  std::unique_ptr<SetBlocks> sb_;
  const std::size_t n_knot_, n_chunk_;
  const int P_;
  // Positions of the rests and the navigation-frame rate (platform_track.h).
  const PlatformTrack track_;
  Eigen::Matrix3d C_;                    // dead-reckoned C_n_b
  Eigen::Vector3d b0_, scale0_;          // initial bias, scale
  std::map<int, int> knot_of_reading_;   // reading -> knot (knot chain)
};

}  // namespace

Eigen::Vector3d MeanAccel(const SetData& s, const StaticPeriod& p) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (std::size_t i = p.begin; i < p.end; ++i) m += s.samples[i].f_ib_c_m_s2;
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

std::unique_ptr<SetBlocks> BuildSetStates(const CampaignData& c,
                                          const BatchOptions& opt,
                                          const Spec& spec,
                                          const Adjustment& adj, int set) {
  const bool drift = UsesBiasDrift(c, opt);
  const double drift_segment_s = drift ? BiasDriftSegmentS(c.imu, opt) : 0.0;
  return SetStateBuilder(c, opt, spec, adj, set).Build(drift, drift_segment_s);
}

}  // namespace detail
}  // namespace batch
}  // namespace azt
