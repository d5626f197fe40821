// BatchResult out of the adjustments (adjustment.h): the joint estimates
// and their covariance report, the model tests, the per-ride transfers.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <utility>

#include "estimator/batch/adjustment.h"
#include "estimator/euler/euler_integration.h"
#include "estimator/stats/baarda.h"
#include "estimator/stats/chi_square.h"
#include "io/parallel.h"
#include "models/angle.h"
#include "models/conventions.h"

namespace azt {
namespace batch {
namespace detail {
namespace {

void ExtractCalibration(const Adjustment& adj, BatchResult* res) {
  res->delta_rad = WrapRad0To2Pi(adj.delta);
  res->delta_estimated = adj.params.IsVariable(&adj.delta);
  res->delta_sigma_rad = adj.SigmaOf(&adj.delta, 0);
  res->epsilon_rad = adj.epsilon;
  res->epsilon_estimated = adj.params.IsVariable(&adj.epsilon);
  res->epsilon_sigma_rad = adj.SigmaOf(&adj.epsilon, 0);
  res->scale_estimated = adj.params.IsVariable(adj.scale.data());
  for (int i = 0; i < 3; ++i) res->scale(i) = adj.scale[i];
  if (res->scale_estimated) {
    for (std::size_t k = 0; k < adj.scale_axes.size(); ++k) {
      const int axis = adj.scale_axes[k];
      res->scale_axis_estimated[axis] = true;
      res->scale_sigma(axis) =
          adj.SigmaOf(adj.scale.data(), static_cast<int>(k));
    }
  }
}

void ExtractStations(const CampaignData& c, const Adjustment& adj,
                     BatchResult* res) {
  for (const auto& st : c.stations) {
    StationEstimate e;
    e.name = st.name;
    e.known = st.known;
    for (const auto& s : c.sets)
      for (const auto& a : s.ac) e.readings += a.station == st.name;
    auto it = adj.station_values.find(st.name);
    if (it != adj.station_values.end()) {
      e.orientation_rad = WrapRad0To2Pi(it->second);
      e.estimated = adj.params.IsVariable(&it->second);
      e.sigma_rad = adj.SigmaOf(&it->second, 0);
    } else {
      e.orientation_rad = st.known ? st.orientation_rad : 0.0;
      e.sigma_rad = st.known ? st.sigma_rad : 0.0;
    }
    res->stations.push_back(e);
  }
}

void ExtractSets(const Adjustment& adj, BatchResult* res) {
  for (const auto& sbp : adj.sets) {
    SetEstimate se;
    se.name = sbp->data->name;
    for (int i = 0; i < 3; ++i) {
      se.bias_c_rad_s(i) = sbp->bias[i];
      se.bias_sigma_c_rad_s(i) = adj.SigmaOf(sbp->bias.data(), i);
    }
    for (std::size_t k = 0; k < sbp->bias_nodes.size(); ++k) {
      se.bias_drift_t_s.push_back(sbp->node_t_s[k]);
      se.bias_drift_c_rad_s.emplace_back(sbp->bias_nodes[k][0],
                                         sbp->bias_nodes[k][1],
                                         sbp->bias_nodes[k][2]);
    }
    for (int st : sbp->period_state) {
      se.static_attitudes.push_back(QuaternionToEuler(ToQuat(sbp->q[st])));
      se.static_heading_sigma_rad.push_back(
          adj.SigmaOf(sbp->q[st].data(), 2));
    }
    res->sets.push_back(se);
  }
}

// Covariance report: calibration, stations, biases (selected, non-attitude),
// one row per tangent component ("_x" .. for 3-vectors, the estimated case
// axes for the scale), in SI units.
void ExtractCovarianceReport(const Adjustment& adj, BatchResult* res) {
  const Eigen::MatrixXd& Q = adj.cov.selected_covariance();
  std::vector<int> idx;
  for (int b = 0; b < adj.params.size(); ++b) {
    const ParameterBlockInfo& blk = adj.params.info(b);
    const ParameterKind kind = adj.params.tag(b).kind;
    // (Attitudes and settle angles are reported per rest, not here.)
    if (!blk.selected || kind == ParameterKind::kAttitude ||
        kind == ParameterKind::kSettle || kind == ParameterKind::kSettleTau)
      continue;
    const int off = adj.cov.SelectedOffset(b);
    for (int k = 0; k < blk.tangent_size; ++k) {
      std::string name = blk.name;
      if (kind == ParameterKind::kGyroScale) {
        name += std::string("_") + "xyz"[adj.scale_axes[k]];
      } else if (blk.tangent_size == 3) {
        name += std::string("_") + "xyz"[k];
      }
      res->covariance.parameters.push_back(name);
      res->covariance.units.push_back(ParameterUnit(kind));
      idx.push_back(off + k);
    }
  }
  res->covariance.matrix.resize(idx.size(), idx.size());
  for (std::size_t i = 0; i < idx.size(); ++i)
    for (std::size_t j = 0; j < idx.size(); ++j)
      res->covariance.matrix(i, j) = Q(idx[i], idx[j]);
}

// The occupations (set, rest, station) all of whose readings are excluded.
void FindLostOccupations(const CampaignData& c, const Spec& joint,
                         BatchResult* res) {
  for (int si = 0; si < static_cast<int>(c.sets.size()); ++si) {
    const SetData& s = c.sets[si];
    std::map<std::pair<int, std::string>, std::pair<int, int>> occ;
    for (std::size_t k = 0; k < s.ac.size(); ++k) {
      auto& n = occ[{s.ac[k].period, s.ac[k].station}];
      ++n.first;
      n.second += joint.Used(si, static_cast<int>(k)) ? 0 : 1;
    }
    for (const auto& [key, n] : occ) {
      if (n.first > 0 && n.second == n.first) {
        res->lost_occupations.push_back(
            {s.name, key.second, key.first, n.first});
      }
    }
  }
}

// The readings of set si in use, one per occupation (static period), in
// time order: (period, station).
std::vector<std::pair<int, std::string>> OccupationsInUse(
    const SetData& s, int si, const Spec& joint) {
  std::vector<int> periods;
  std::vector<std::string> station_of;
  for (std::size_t k = 0; k < s.ac.size(); ++k) {
    if (!joint.Used(si, static_cast<int>(k))) continue;
    if (periods.empty() || periods.back() != s.ac[k].period) {
      if (std::find(periods.begin(), periods.end(), s.ac[k].period) ==
          periods.end()) {
        periods.push_back(s.ac[k].period);
        station_of.push_back(s.ac[k].station);
      }
    }
  }
  std::vector<std::size_t> order(periods.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return periods[a] < periods[b];
  });
  std::vector<std::pair<int, std::string>> out;
  for (std::size_t i : order) out.emplace_back(periods[i], station_of[i]);
  return out;
}

// The spec of the transfers' adjustment: the joint one (calibration
// estimated, weighted or fixed as there, the same readings set aside) with
// one orientation per occupation. The gauge: in every set its first
// occupation of a known station, at the datum (the set's heading is then
// tied to the datum as in the joint adjustment, not left to
// gyrocompassing, whose heading is weak against the horizontal bias);
// without any, the first occupation. A transfer o_end - o_start does not
// depend on the gauge to first order.
Spec PerOccupationSpec(const CampaignData& c, const Spec& joint) {
  Spec po = joint;
  po.per_occupation = true;
  po.gauges.clear();
  for (int si = 0; si < static_cast<int>(c.sets.size()); ++si) {
    const SetData& s = c.sets[si];
    for (std::size_t k = 0; k < s.ac.size(); ++k) {
      if (!joint.Used(si, static_cast<int>(k))) continue;
      const StationPrior* st = FindStation(c, s.ac[k].station);
      if (st != nullptr && st->known) {
        po.gauges.insert({si, s.ac[k].period});
        break;
      }
    }
  }
  return po;
}

// Row t of G: the transfer's occupations in the covariance's columns.
void AddTransferRow(const Adjustment& a1, int si, int pa, int pb, int t,
                    Eigen::MatrixXd* G) {
  auto column = [&](int period) {
    const int b = a1.params.IndexOf(&a1.occupation.at({si, period}));
    return b < 0 ? -1 : a1.cov.SelectedOffset(b);
  };
  const int ia = column(pa), ib = column(pb);
  if (ib >= 0) (*G)(t, ib) += 1.0;
  if (ia >= 0) (*G)(t, ia) -= 1.0;
}

}  // namespace

void ExtractJointResults(const CampaignData& c, const BatchOptions& opt,
                         const Adjustment& adj, BatchResult* res) {
  ExtractCalibration(adj, res);
  ExtractStations(c, adj, res);
  ExtractSets(adj, res);
  ExtractCovarianceReport(adj, res);
  res->ac = adj.diagnostics;
  res->num_residuals = adj.num_residuals;
  res->num_parameters = adj.num_parameters;
  GlobalTest& g = res->global_test;
  g.statistic = adj.omega;
  g.dof = adj.num_residuals - adj.num_parameters;
  g.alpha = opt.alpha_global;
  if (g.dof > 0) {
    res->variance_factor = adj.omega / g.dof;
    g.quantile = ChiSquareQuantile(1.0 - opt.alpha_global, g.dof);
    g.passed = g.statistic <= g.quantile;
  }
}

std::map<std::string, double> RunJointModelTests(const CampaignData& c,
                                                 const BatchOptions& opt,
                                                 const Spec& joint,
                                                 const Adjustment& adj,
                                                 BatchResult* res) {
  GroupTestInput in;
  in.rows = adj.imu_rows;
  for (const AcDiagnostic& d : adj.diagnostics) {
    ResidualRow rr;
    rr.kind = ResidualGroupKind::kAcStation;
    rr.set = d.set_index;
    rr.station = d.station;
    rr.v = d.residual_rad / d.sigma_rad;
    rr.redundancy = d.redundancy;
    in.rows.push_back(rr);
  }
  for (const auto& s : c.sets) in.set_names.push_back(s.name);
  in.set_parameters = adj.set_parameters;
  in.num_residuals = adj.num_residuals;
  in.num_parameters = adj.num_parameters;
  res->group_tests = RunGroupTests(in, opt.alpha_global);
  const std::map<std::string, double> per_group =
      AcGroupsToRescale(res->group_tests);
  if (!per_group.empty()) {
    const Eigen::MatrixXd Qr = CovarianceWithAcGroupsRescaled(adj, per_group);
    for (StationEstimate& e : res->stations) {
      auto it = adj.station_values.find(e.name);
      if (it == adj.station_values.end()) continue;
      const int b = adj.params.IndexOf(&it->second);
      if (b < 0) continue;
      const int off = adj.cov.SelectedOffset(b);
      if (off >= 0)
        e.sigma_rescaled_rad = std::sqrt(std::max(0.0, Qr(off, off)));
    }
  }
  FindLostOccupations(c, joint, res);
  return per_group;
}

PerRideSolve SolvePerRide(const CampaignData& c, const BatchOptions& opt,
                          const Spec& joint) {
  PerRideSolve out;
  out.spec = PerOccupationSpec(c, joint);
  SolveWithPolicy(c, opt, out.spec, &out.adjustment, &out.messages);
  return out;
}

void PerRideTransfers(const CampaignData& c, const BatchOptions& opt,
                      const Spec& joint,
                      const std::map<std::string, double>& per_group,
                      std::future<PerRideSolve>* early, BatchResult* res) {
  std::vector<std::vector<std::pair<int, std::string>>> occ(c.sets.size());
  int nt = 0;
  for (int si = 0; si < static_cast<int>(c.sets.size()); ++si) {
    occ[si] = OccupationsInUse(c.sets[si], si, joint);
    if (occ[si].size() >= 2) nt += static_cast<int>(occ[si].size()) - 1;
  }
  res->transfer_covariance.matrix = Eigen::MatrixXd::Zero(nt, nt);
  if (nt == 0) return;
  PerRideSolve solved;
  if (early != nullptr && early->valid())
    solved = early->get();  // rethrows what the solve threw
  if (!solved.adjustment ||
      !SameAdjustment(solved.spec, PerOccupationSpec(c, joint)))
    solved = SolvePerRide(c, opt, joint);
  const std::unique_ptr<Adjustment>& a1 = solved.adjustment;
  const std::vector<std::string>& msg = solved.messages;
  for (const std::string& m : msg) {
    const std::string line = "per-ride transfers: " + m;
    if (std::find(res->messages.begin(), res->messages.end(), line) ==
        res->messages.end())
      res->messages.push_back(line);
  }
  const Eigen::MatrixXd& Q1 = a1->cov.selected_covariance();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(nt, Q1.rows());
  int t = 0;
  for (int si = 0; si < static_cast<int>(c.sets.size()); ++si) {
    for (std::size_t k = 0; k + 1 < occ[si].size(); ++k, ++t) {
      const int pa = occ[si][k].first, pb = occ[si][k + 1].first;
      TransferResult te;
      te.set = c.sets[si].name;
      te.from = occ[si][k].second;
      te.to = occ[si][k + 1].second;
      te.from_period = pa;
      te.to_period = pb;
      te.orientation_offset_rad = WrapRadSymmetric(
          a1->occupation.at({si, pb}) - a1->occupation.at({si, pa}));
      AddTransferRow(*a1, si, pa, pb, t, &G);
      res->transfers.push_back(te);
      res->transfer_covariance.parameters.push_back(te.set + ":" + te.from +
                                                    "->" + te.to);
      res->transfer_covariance.units.push_back("rad");
    }
  }
  res->transfer_covariance.matrix = G * Q1 * G.transpose();
  for (int i = 0; i < nt; ++i)
    res->transfers[i].sigma_rad = std::sqrt(
        std::max(0.0, res->transfer_covariance.matrix(i, i)));
  if (!per_group.empty()) {
    const Eigen::MatrixXd Vr =
        G * CovarianceWithAcGroupsRescaled(*a1, per_group) * G.transpose();
    for (int i = 0; i < nt; ++i)
      res->transfers[i].sigma_rescaled_rad = std::sqrt(std::max(0.0, Vr(i, i)));
  }
}

void HeadingTracks(const CampaignData& c, std::future<PerRideSolve>* early,
                   BatchResult* res) {
  const std::size_t n = std::min(c.sets.size(), res->sets.size());
  auto track = [&c, res](std::size_t si) {
    SetEstimate& e = res->sets[si];
    HeadingTrackOf(c.sets[si], e, c.site.latitude_rad, &e.track_time_s,
                   &e.track_heading_rad);
  };
  std::size_t next = 0;
  while (next < n && early->valid() &&
         early->wait_for(std::chrono::seconds(0)) !=
             std::future_status::ready) {
    track(next++);
  }
  ForEachIndex(n - next, [&](std::size_t i) { track(next + i); });
}

}  // namespace detail

void HeadingTrackOf(const SetData& s, const SetEstimate& e, double latitude_rad,
                    std::vector<double>* time_s,
                    std::vector<double>* heading_rad) {
  time_s->clear();
  heading_rad->clear();
  if (s.static_periods.empty() || e.static_attitudes.empty()) return;
  const std::size_t step = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::lround(s.rate_hz / 10.0)));
  HeadingTrack t = IntegrateAttitude3d(
      s.samples, s.static_periods[0].begin, CaseToBody() * e.bias_c_rad_s,
      e.static_attitudes[0], latitude_rad, step);
  *time_s = std::move(t.time_s);
  *heading_rad = std::move(t.heading_rad);
}

}  // namespace batch
}  // namespace azt
