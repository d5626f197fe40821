// Data snooping on the joint adjustment (adjustment.h): the w-test loop
// under the stop rule, the exact removal of a reading from the linearised
// adjustment, and the covariance with AC groups rescaled.
#include <algorithm>
#include <cmath>
#include <limits>

#include "estimator/batch/adjustment.h"
#include "estimator/batch/factors/so3_manifold.h"
#include "estimator/stats/baarda.h"
#include "estimator/stats/chi_square.h"

namespace azt {
namespace batch {
namespace detail {
namespace {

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

bool RemoveReadingLinear(const CampaignData& /*c*/, const BatchOptions& opt,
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
  for (int b = 0; b < adj->params.size(); ++b) {
    const ParameterBlockInfo& blk = adj->params.info(b);
    const int off = adj->cov.SelectedOffset(b);
    if (off < 0) continue;
    if (adj->params.tag(b).kind == ParameterKind::kAttitude) {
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
    d.redundancy = std::max(0.0, d.redundancy - sj * sj / r);
    SetWTest(adj->ac_v[j], delta0, d.sigma_rad, &d);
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

// The reading with the largest |w| among those with redundancy, or
// diagnostics.size() when there is none.
std::size_t WorstReading(const Adjustment& adj) {
  std::size_t worst = adj.diagnostics.size();
  for (std::size_t k = 0; k < adj.diagnostics.size(); ++k) {
    const AcDiagnostic& d = adj.diagnostics[k];
    if (d.redundancy > 1e-6 &&
        (worst == adj.diagnostics.size() ||
         std::abs(d.w) > std::abs(adj.diagnostics[worst].w)))
      worst = k;
  }
  return worst;
}

// The stop rule (model_tests.h): removal stops and the set is declared
// inconsistent instead of snooping on through a systematic error; also at
// the limit of opt.max_outliers. True when snooping stops before d.
bool SnoopingStops(const CampaignData& c, const BatchOptions& opt,
                   const AcDiagnostic& d, BatchResult* res) {
  std::vector<std::pair<std::string, std::string>> removed;
  for (const Outlier& o : res->outliers)
    removed.emplace_back(o.set, o.station);
  const int period = c.sets[d.set_index].ac[d.observation].period;
  SnoopingStop& stop = res->snooping_stop;
  stop = CheckSnoopingStop(removed, d.set, d.station, period, d.w,
                           res->ac_readings, !res->outliers.empty());
  if (!stop.stopped &&
      static_cast<int>(res->outliers.size()) >= opt.max_outliers) {
    stop.stopped = true;
    stop.rule = "limit";
    stop.set = d.set;
    stop.station = d.station;
    stop.period = period;
    stop.w = d.w;
    stop.removed = static_cast<int>(res->outliers.size());
    stop.message = "data snooping reached its limit of " +
                   std::to_string(opt.max_outliers) +
                   " removed readings with |w| still above the critical value";
  }
  return stop.stopped;
}

Outlier OutlierOf(const CampaignData& c, const AcDiagnostic& d, int round) {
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
  return o;
}

}  // namespace

std::unique_ptr<Adjustment> SolveWithSnooping(const CampaignData& c,
                                              const BatchOptions& opt,
                                              double k_crit, Spec* joint,
                                              BatchResult* res) {
  std::unique_ptr<Adjustment> adj;
  bool solve = true;
  for (int round = 1;; ++round) {
    if (solve) {
      adj.reset();  // one adjustment in memory at a time (peak memory)
      SolveWithPolicy(c, opt, *joint, &adj, &res->messages);
    }
    if (!opt.data_snooping) break;
    const std::size_t worst = WorstReading(*adj);
    if (worst == adj->diagnostics.size() ||
        std::abs(adj->diagnostics[worst].w) <= k_crit)
      break;
    const AcDiagnostic& d = adj->diagnostics[worst];
    if (SnoopingStops(c, opt, d, res)) break;
    res->outliers.push_back(OutlierOf(c, d, round));
    joint->excluded.insert({d.set_index, d.observation});
    solve = opt.snooping_full_resolve ||
            !RemoveReadingLinear(c, opt, worst, adj.get());
  }
  return adj;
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

}  // namespace detail
}  // namespace batch
}  // namespace azt
