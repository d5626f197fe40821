#include "estimator/pipeline.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <queue>
#include <stdexcept>

#include "estimator/combination_tests.h"
#include "io/errors.h"
#include "io/text_format.h"
#include "models/angle.h"

namespace azt {
namespace {

// The largest tilt of the platform over the set's static periods, from the
// mean specific force (level: f along +z of the case).
double MaxTiltRad(const SetResult& r) {
  double tilt_rad = 0.0;
  for (const StaticPeriodReport& p : r.static_periods) {
    const Eigen::Vector3d& f = p.mean_f_ib_c_m_s2;
    tilt_rad = std::max(tilt_rad, std::atan2(f.head<2>().norm(), f.z()));
  }
  return tilt_rad;
}

// The model test of the 1-D integration (z gyro only, level platform): it
// holds where the 3-D integration of the same samples gives the same
// transfers. Both use the same gyro data, so their difference is the model
// error of the 1-D integration (tilts, tilt changes and horizontal earth
// rate on a tilted platform: the paper's 1-D loss on the tilted turning
// table), not noise. Beyond 3 sigma of the transfer the 1-D result is
// rejected; beyond 1 sigma it is a warning.
void TestEuler1dAgainst3d(const CampaignData& data, const SetData& set,
                          const TransferOptions& options_1d, SetResult* r) {
  TransferOptions options_3d = options_1d;
  options_3d.method = Method::kEuler3d;
  SetResult r3;
  try {
    r3 = ProcessSet(data, set, options_3d);
  } catch (const InputError&) {
    return;  // the 3-D alignment needs what 1-D does not; nothing to compare
  }
  if (!r3.ok || r3.transfers.size() != r->transfers.size()) return;
  const double tilt_deg = RadToDeg(MaxTiltRad(*r));
  for (std::size_t k = 0; k < r->transfers.size(); ++k) {
    const TransferResult& t1 = r->transfers[k];
    const TransferResult& t3 = r3.transfers[k];
    if (t1.from != t3.from || t1.to != t3.to || !(t1.sigma_rad > 0.0)) continue;
    const double d_rad =
        WrapRadSymmetric(t1.orientation_offset_rad - t3.orientation_offset_rad);
    const double ratio = std::abs(d_rad) / t1.sigma_rad;
    if (ratio <= 1.0) continue;
    Finding f;
    f.severity = ratio > 3.0 ? FindingSeverity::kModelRejected
                             : FindingSeverity::kWarning;
    f.check = "euler1d_model";
    f.set = r->name;
    f.where = "transfer " + t1.from + " -> " + t1.to + " [" +
              StrPrintf("%.2f", t1.t_from_s) + " -> " +
              StrPrintf("%.2f", t1.t_to_s) + " s]";
    f.message =
        "the 1-D integration (z gyro only, platform assumed level) "
        "differs from the 3-D integration of the same samples by " +
        StrPrintf("%+.2f", RadToMgon(d_rad)) + " mgon, " +
        StrPrintf("%.1f", ratio) +
        " times the transfer's sigma; the "
        "platform is tilted up to " +
        StrPrintf("%.3f", tilt_deg) +
        " deg in this set's rests. The 1-D model does not hold "
        "here (tilt or tilt changes between the rests): use --method "
        "euler3d or batch";
    r->findings.push_back(f);
  }
}

// The stations as a graph of transfers: each transfer's end points
// (-1: a station not in the list) and approximate orientations, by
// breadth-first search from the known stations (the datum).
struct StationGraph {
  std::vector<int> from, to;  // per transfer
  std::vector<double> approx_rad;
  std::vector<char> reached;
};

StationGraph ApproximateOrientations(
    const std::vector<StationPrior>& stations,
    const std::vector<TransferResult>& transfers) {
  const std::size_t ns = stations.size();
  std::map<std::string, std::size_t> idx;
  for (std::size_t i = 0; i < ns; ++i) idx[stations[i].name] = i;
  StationGraph g;
  g.approx_rad.assign(ns, 0.0);
  g.reached.assign(ns, 0);
  std::queue<std::size_t> q;
  for (std::size_t i = 0; i < ns; ++i) {
    if (stations[i].known) {
      g.approx_rad[i] = stations[i].orientation_rad;
      g.reached[i] = 1;
      q.push(i);
    }
  }
  g.from.resize(transfers.size());
  g.to.resize(transfers.size());
  for (std::size_t k = 0; k < transfers.size(); ++k) {
    const auto f = idx.find(transfers[k].from), t = idx.find(transfers[k].to);
    g.from[k] = f == idx.end() ? -1 : static_cast<int>(f->second);
    g.to[k] = t == idx.end() ? -1 : static_cast<int>(t->second);
  }
  while (!q.empty()) {
    const std::size_t i = q.front();
    q.pop();
    for (std::size_t k = 0; k < transfers.size(); ++k) {
      const int a = g.from[k], c = g.to[k];
      if (a < 0 || c < 0) continue;
      if (a == static_cast<int>(i) && !g.reached[c]) {
        g.approx_rad[c] = g.approx_rad[i] + transfers[k].orientation_offset_rad;
        g.reached[c] = 1;
        q.push(c);
      } else if (c == static_cast<int>(i) && !g.reached[a]) {
        g.approx_rad[a] = g.approx_rad[i] - transfers[k].orientation_offset_rad;
        g.reached[a] = 1;
        q.push(a);
      }
    }
  }
  return g;
}

// The transfers that connect two reached stations (`used`): design matrix
// A (do_k = o_to - o_from) over the parameters `param`, reduced
// observations l, and their covariance C (the given joint one, else the
// transfers' own sigmas).
struct TransferSystem {
  std::vector<std::size_t> used;
  Eigen::MatrixXd A, C;
  Eigen::VectorXd l;
};

TransferSystem TransferObservations(const std::vector<TransferResult>& transfers,
                                    const Eigen::MatrixXd& covariance_rad2,
                                    const StationGraph& g,
                                    const std::vector<int>& param, int np) {
  TransferSystem sys;
  for (std::size_t k = 0; k < transfers.size(); ++k) {
    const int a = g.from[k], c = g.to[k];
    if (a < 0 || c < 0 || !g.reached[a] || !g.reached[c] || a == c) continue;
    sys.used.push_back(k);
  }
  const Eigen::Index nu = static_cast<Eigen::Index>(sys.used.size());
  const bool full_cov =
      covariance_rad2.rows() == static_cast<Eigen::Index>(transfers.size()) &&
      covariance_rad2.cols() == static_cast<Eigen::Index>(transfers.size());
  sys.A = Eigen::MatrixXd::Zero(nu, np);
  sys.l.resize(nu);
  sys.C = Eigen::MatrixXd::Zero(nu, nu);
  for (Eigen::Index u = 0; u < nu; ++u) {
    const std::size_t k = sys.used[u];
    if (param[g.to[k]] >= 0) sys.A(u, param[g.to[k]]) += 1.0;
    if (param[g.from[k]] >= 0) sys.A(u, param[g.from[k]]) -= 1.0;
    sys.l(u) = AngleDifferenceRad(transfers[k].orientation_offset_rad,
                                  g.approx_rad[g.to[k]] -
                                      g.approx_rad[g.from[k]]);
    for (Eigen::Index v = 0; v < nu; ++v) {
      if (full_cov) {
        sys.C(u, v) = covariance_rad2(k, sys.used[v]);
      } else if (u == v) {
        const double s = transfers[k].sigma_rad;
        sys.C(u, u) = s > 0.0 ? s * s : 1.0;
      }
    }
  }
  return sys;
}

}  // namespace

std::vector<StationResult> CombineStations(
    const std::vector<StationPrior>& stations,
    const std::vector<TransferResult>& transfers,
    const Eigen::MatrixXd& covariance_rad2, CombinationDetail* detail) {
  const std::size_t ns = stations.size();
  std::vector<StationResult> out(ns);
  for (std::size_t i = 0; i < ns; ++i) {
    out[i].name = stations[i].name;
    out[i].known = stations[i].known;
    out[i].determined = false;
    out[i].orientation_rad = std::numeric_limits<double>::quiet_NaN();
    out[i].sigma_rad = std::numeric_limits<double>::quiet_NaN();
  }
  const StationGraph g = ApproximateOrientations(stations, transfers);
  // Parameters: reached stations that are not fixed; known stations with
  // a sigma are weighted priors.
  std::vector<int> param(ns, -1);
  int np = 0;
  for (std::size_t i = 0; i < ns; ++i) {
    if (!g.reached[i]) continue;
    const bool fixed = stations[i].known && !(stations[i].sigma_rad > 0.0);
    if (!fixed) param[i] = np++;
  }
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(np, np);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(np);
  for (std::size_t i = 0; i < ns; ++i) {
    if (param[i] >= 0 && stations[i].known) {
      const double w = 1.0 / (stations[i].sigma_rad * stations[i].sigma_rad);
      N(param[i], param[i]) += w;
      b(param[i]) +=
          w * AngleDifferenceRad(stations[i].orientation_rad, g.approx_rad[i]);
    }
  }
  const TransferSystem sys =
      TransferObservations(transfers, covariance_rad2, g, param, np);
  if (!sys.used.empty()) {
    // The covariance is block diagonal (one block per set) and positive
    // definite; its Cholesky factor whitens A and l.
    Eigen::LLT<Eigen::MatrixXd> llt(sys.C);
    if (llt.info() != Eigen::Success) {
      throw std::invalid_argument(
          "CombineStations: the transfer covariance is not positive definite");
    }
    const Eigen::MatrixXd WA = llt.solve(sys.A);
    N += sys.A.transpose() * WA;
    b += WA.transpose() * sys.l;
  }
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(np);
  Eigen::MatrixXd Qxx = Eigen::MatrixXd::Zero(np, np);
  if (np > 0) {
    Eigen::LDLT<Eigen::MatrixXd> ldlt(N);
    dx = ldlt.solve(b);
    Qxx = ldlt.solve(Eigen::MatrixXd::Identity(np, np));
  }
  if (detail != nullptr) {
    detail->used = sys.used;
    detail->v_rad = sys.A * dx - sys.l;
    detail->C_rad2 = sys.C;
    detail->Qvv_rad2 = sys.C - sys.A * Qxx * sys.A.transpose();
  }
  for (std::size_t i = 0; i < ns; ++i) {
    if (!g.reached[i]) continue;
    out[i].determined = true;
    if (param[i] < 0) {
      out[i].orientation_rad = WrapRad0To2Pi(stations[i].orientation_rad);
      out[i].sigma_rad = 0.0;
    } else {
      out[i].orientation_rad = WrapRad0To2Pi(g.approx_rad[i] + dx(param[i]));
      out[i].sigma_rad = std::sqrt(std::max(0.0, Qxx(param[i], param[i])));
    }
  }
  return out;
}

std::vector<DirectionSummary> SummarizeByDirection(
    const std::vector<TransferResult>& transfers) {
  std::vector<DirectionSummary> out;
  std::vector<std::vector<double>> values;
  for (const TransferResult& t : transfers) {
    std::size_t j = 0;
    while (j < out.size() && !(out[j].from == t.from && out[j].to == t.to)) {
      ++j;
    }
    if (j == out.size()) {
      DirectionSummary d;
      d.from = t.from;
      d.to = t.to;
      out.push_back(d);
      values.emplace_back();
    }
    values[j].push_back(t.orientation_offset_rad);
  }
  for (std::size_t j = 0; j < out.size(); ++j) {
    const std::vector<double>& v = values[j];
    // Mean relative to the first value so that the +-pi wrap is harmless.
    double sum = 0.0;
    for (double x : v) sum += AngleDifferenceRad(x, v[0]);
    const double mean_rel = sum / static_cast<double>(v.size());
    double ss = 0.0;
    for (double x : v) {
      const double d = AngleDifferenceRad(x, v[0]) - mean_rel;
      ss += d * d;
    }
    out[j].count = static_cast<int>(v.size());
    out[j].mean_rad = WrapRadSymmetric(v[0] + mean_rel);
    out[j].sd_rad =
        v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  }
  return out;
}

ProcessResult ProcessCampaignData(const CampaignData& data,
                                  const ProcessOptions& options) {
  if (options.method == Method::kBatch) {
    throw std::invalid_argument(
        "ProcessCampaignData: the Euler pipeline has no batch method");
  }
  ProcessResult result;
  result.method = options.method;
  TransferOptions topt;
  topt.method = options.method;
  topt.min_alignment_s = options.min_alignment_s;
  for (const SetData& set : data.sets) {
    SetResult r;
    try {
      r = ProcessSet(data, set, topt);
      if (r.ok && options.method == Method::kEuler1d) {
        TestEuler1dAgainst3d(data, set, topt, &r);
      }
    } catch (const InputError& e) {
      r = SetResult();
      r.name = set.name;
      r.rate_hz = set.rate_hz;
      r.samples = set.samples.size();
      r.ok = false;
      r.error = e.what();
    }
    if (!r.ok) result.failed_sets.push_back(r.name);
    for (const TransferResult& t : r.transfers) result.transfers.push_back(t);
    for (const LoopMisclosure& l : r.loops) result.loops.push_back(l);
    result.sets.push_back(std::move(r));
  }
  // The transfers' joint covariance: one block per set (sets independent).
  Eigen::MatrixXd cov_rad2 =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(result.transfers.size()),
                            static_cast<Eigen::Index>(result.transfers.size()));
  Eigen::Index at = 0;
  for (const SetResult& r : result.sets) {
    const Eigen::Index n = static_cast<Eigen::Index>(r.transfers.size());
    if (r.transfer_covariance_rad2.rows() == n) {
      cov_rad2.block(at, at, n, n) = r.transfer_covariance_rad2;
    } else {
      for (Eigen::Index k = 0; k < n; ++k) {
        const double s = r.transfers[static_cast<std::size_t>(k)].sigma_rad;
        cov_rad2(at + k, at + k) = s * s;
      }
    }
    at += n;
  }
  // The scale factor is one per campaign: its term couples the sets too
  // (transfer.h); the set blocks already hold it within each set.
  {
    const TransferNoise noise = TransferNoiseOf(data);
    const Eigen::Index n = static_cast<Eigen::Index>(result.transfers.size());
    for (Eigen::Index k = 0; k < n; ++k) {
      for (Eigen::Index m = 0; m < n; ++m) {
        const TransferResult& a = result.transfers[static_cast<std::size_t>(k)];
        const TransferResult& b = result.transfers[static_cast<std::size_t>(m)];
        if (a.set == b.set) continue;
        cov_rad2(k, m) += TransferScaleCovarianceRad2(noise, a, b);
      }
    }
  }
  // The combination with its model tests: w-tests of the transfers and
  // the loop misclosures, flagged transfers removed one at a time
  // (combination_tests.h).
  TestAndCombineTransfers(data.stations, cov_rad2, &result);
  result.summary = SummarizeByDirection(result.transfers);

  auto& st = result.settings;
  st.emplace_back("method", MethodName(options.method));
  st.emplace_back("alignment", "once per set, first static period (>= " +
                                   StrPrintf("%g", options.min_alignment_s) +
                                   " s)");
  st.emplace_back("integration", options.method == Method::kEuler1d
                                     ? "1D Euler per axis (case z)"
                                     : "3D Euler angles, paper eq. (1), "
                                       "earth rate removed");
  AddCampaignNoiseSettings(data, &st);
  st.emplace_back("imu_to_gap1_offset_gon",
                  data.delta_rad ? StrPrintf("%.5f", RadToGon(*data.delta_rad))
                                 : std::string("estimate (0 used; cancels)"));
  return result;
}

void AddCampaignNoiseSettings(
    const CampaignData& data,
    std::vector<std::pair<std::string, std::string>>* settings) {
  settings->emplace_back("latitude_deg",
                         StrPrintf("%.6f", RadToDeg(data.site.latitude_rad)));
  settings->emplace_back("arw_deg_per_h_per_sqrt_hz",
                         StrPrintf("%g", data.imu.arw_deg_per_h_per_sqrt_hz));
  settings->emplace_back("ac_sigma_mgon",
                         StrPrintf("%g", RadToMgon(data.ac_sigma_rad)));
}

}  // namespace azt
