#include "estimator/combination_tests.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "estimator/batch/model_tests.h"
#include "estimator/pipeline.h"
#include "estimator/stats/chi_square.h"
#include "io/text_format.h"
#include "models/angle.h"

namespace azt {
namespace {

std::string TransferName(const TransferResult& t) {
  return t.from + " -> " + t.to + " (rests " +
         std::to_string(t.from_period + 1) + " -> " +
         std::to_string(t.to_period + 1) + ")";
}

}  // namespace

double CombinationCritical(int tests, double alpha_family) {
  const double a =
      tests > 0 ? 1.0 - std::pow(1.0 - alpha_family,
                                 1.0 / static_cast<double>(tests))
                : alpha_family;
  return NormalQuantile(1.0 - 0.5 * a);
}

double CombinationCritical(const ProcessResult& r) {
  return CombinationCritical(
      static_cast<int>(r.transfers.size() + r.loops.size()));
}

void FlagLoops(double critical, ProcessResult* r) {
  auto flag = [&](LoopMisclosure* l) {
    l->w = l->sigma_rad > 0.0 ? l->misclosure_rad / l->sigma_rad : 0.0;
    l->flagged = std::abs(l->w) > critical;
  };
  for (LoopMisclosure& l : r->loops) flag(&l);
  for (SetResult& s : r->sets)
    for (LoopMisclosure& l : s.loops) flag(&l);
}

TransferTests TestTransfers(const std::vector<StationPrior>& stations,
                            const std::vector<TransferResult>& transfers,
                            const Eigen::MatrixXd& cov, int loops,
                            double alpha_family) {
  TransferTests out;
  const std::size_t n = transfers.size();
  out.alpha_family = alpha_family;
  out.tests = static_cast<int>(n) + loops;
  out.alpha_test =
      out.tests > 0
          ? 1.0 - std::pow(1.0 - alpha_family, 1.0 / static_cast<double>(out.tests))
          : alpha_family;
  out.critical = CombinationCritical(out.tests, alpha_family);
  out.w.assign(n, 0.0);
  out.tested.assign(n, false);
  out.flagged.assign(n, false);
  const bool full_cov = cov.rows() == static_cast<Eigen::Index>(n) &&
                        cov.cols() == static_cast<Eigen::Index>(n);
  std::vector<std::size_t> active(n);
  for (std::size_t k = 0; k < n; ++k) active[k] = k;
  for (;;) {
    std::vector<TransferResult> sub;
    for (std::size_t k : active) sub.push_back(transfers[k]);
    Eigen::MatrixXd subcov;
    if (full_cov) {
      const Eigen::Index m = static_cast<Eigen::Index>(active.size());
      subcov.resize(m, m);
      for (Eigen::Index a = 0; a < m; ++a)
        for (Eigen::Index b = 0; b < m; ++b)
          subcov(a, b) = cov(static_cast<Eigen::Index>(active[a]),
                             static_cast<Eigen::Index>(active[b]));
    }
    CombinationDetail d;
    out.stations = CombineStations(stations, sub, subcov, &d);
    for (std::size_t k : active) {
      out.w[k] = 0.0;
      out.tested[k] = false;
    }
    const Eigen::Index nu = static_cast<Eigen::Index>(d.used.size());
    std::size_t worst = n;
    if (nu > 0) {
      const Eigen::MatrixXd P =
          d.C_rad2.llt().solve(Eigen::MatrixXd::Identity(nu, nu));
      const Eigen::VectorXd Pv = P * d.v_rad;
      const Eigen::MatrixXd M = P * d.Qvv_rad2 * P;
      for (Eigen::Index u = 0; u < nu; ++u) {
        const std::size_t k = active[d.used[static_cast<std::size_t>(u)]];
        const double r = P(u, u) > 0.0 ? M(u, u) / P(u, u) : 0.0;
        if (!(r > kMinTestableRedundancy)) continue;
        out.tested[k] = true;
        out.w[k] = Pv(u) / std::sqrt(M(u, u));
        if (worst == n || std::abs(out.w[k]) > std::abs(out.w[worst]))
          worst = k;
      }
    }
    if (worst == n || !(std::abs(out.w[worst]) > out.critical)) break;
    // Another transfer with the same |w| (to 1e-6): their w-tests are
    // perfectly correlated (one loop is all the redundancy, e.g. a single
    // set A -> B -> A) and cannot tell which is wrong: none is removed;
    // the loop test reports the misfit.
    bool tied = false;
    for (std::size_t k : active) {
      if (k != worst && out.tested[k] &&
          std::abs(std::abs(out.w[k]) - std::abs(out.w[worst])) <=
              1e-6 * std::abs(out.w[worst]))
        tied = true;
    }
    if (tied) break;
    // The stop rule (batch/model_tests.h), for transfers.
    const std::size_t removed = out.removal_order.size();
    // A transfer sharing an occupation (set, rest) with a removed one: the
    // occupation's readings are the blunder, both its transfers carry it.
    bool shares = false, same_set = false;
    for (std::size_t k : out.removal_order) {
      const TransferResult& a = transfers[k];
      const TransferResult& b = transfers[worst];
      same_set |= a.set == b.set;
      shares |= a.set == b.set &&
                (a.from_period == b.to_period || a.to_period == b.from_period);
    }
    if (static_cast<double>(removed + 1) >
        std::max(2.0, batch::kMaxRemovedFraction * static_cast<double>(n))) {
      out.stopped = true;
      out.stop_transfer = worst;
      out.stop_message =
          "the w-tests would remove " + std::to_string(removed + 1) + " of " +
          std::to_string(n) + " transfers (more than 10 %; next: set " +
          transfers[worst].set + " " + TransferName(transfers[worst]) +
          ", w = " + StrPrintf("%.1f", out.w[worst]) +
          "): the model does not fit these data";
      break;
    }
    if (removed > 0 && same_set && !shares &&
        std::abs(out.w[worst]) > batch::kMaxWAfterRemoval) {
      out.stopped = true;
      out.stop_transfer = worst;
      out.stop_message = "after removing " + std::to_string(removed) +
                         " transfer(s), |w| is still " +
                         StrPrintf("%.1f", std::abs(out.w[worst])) +
                         " > 10 in the same set (set " + transfers[worst].set +
                         " " + TransferName(transfers[worst]) +
                         "): a systematic error of the set, not a blunder";
      break;
    }
    out.flagged[worst] = true;
    out.removal_order.push_back(worst);
    active.erase(std::find(active.begin(), active.end(), worst));
  }
  return out;
}

void TestAndCombineTransfers(const std::vector<StationPrior>& stations,
                             const Eigen::MatrixXd& cov,
                             ProcessResult* r) {
  const TransferTests t =
      TestTransfers(stations, r->transfers, cov, static_cast<int>(r->loops.size()));
  r->stations = t.stations;
  std::map<std::string, SetResult*> set_of;
  for (SetResult& s : r->sets) set_of[s.name] = &s;
  auto attach = [&](const Finding& f) {
    auto it = set_of.find(f.set);
    if (it != set_of.end()) {
      it->second->findings.push_back(f);
    } else {
      r->findings.push_back(f);
    }
  };
  const std::string family =
      "family-wise alpha " + StrPrintf("%g", t.alpha_family * 100.0) +
      " % over " + std::to_string(t.tests) +
      " transfer and loop tests, each at " +
      StrPrintf("%.3g", t.alpha_test * 100.0) + " %, critical |w| " +
      StrPrintf("%.2f", t.critical);
  // Write w and flags back (campaign list and per-set copies, same order).
  std::map<std::string, std::size_t> next_in_set;
  std::map<std::string, bool> set_flagged;
  for (std::size_t k = 0; k < r->transfers.size(); ++k) {
    TransferResult& tr = r->transfers[k];
    tr.w = t.w[k];
    tr.w_tested = t.tested[k] || t.flagged[k];
    tr.flagged = t.flagged[k];
    set_flagged[tr.set] = set_flagged[tr.set] || tr.flagged;
    auto it = set_of.find(tr.set);
    if (it != set_of.end()) {
      std::size_t& j = next_in_set[tr.set];
      if (j < it->second->transfers.size()) {
        it->second->transfers[j].w = tr.w;
        it->second->transfers[j].w_tested = tr.w_tested;
        it->second->transfers[j].flagged = tr.flagged;
      }
      ++j;
    }
  }
  if (t.stopped) {
    const TransferResult& tr = r->transfers[t.stop_transfer];
    Finding f;
    f.severity = FindingSeverity::kModelRejected;
    f.check = "transfer_stop";
    f.set = tr.set;
    f.station = tr.to;
    f.where = "transfer " + TransferName(tr);
    f.message = t.stop_message + " (" + family + "); " +
                batch::LikelyCausesText();
    attach(f);
  }
  for (std::size_t k : t.removal_order) {
    const TransferResult& tr = r->transfers[k];
    Finding f;
    f.severity = FindingSeverity::kWarning;
    f.check = "transfer_w_test";
    f.set = tr.set;
    f.station = tr.to;
    f.where = "transfer " + TransferName(tr);
    f.message = "transfer flagged: w = " + StrPrintf("%+.2f", tr.w) + " (" +
                family +
                "), removed from the station combination; likely causes: a "
                "blunder in the readings at " +
                tr.from + " or " + tr.to +
                ", a disturbance during the ride, a clock offset";
    attach(f);
  }
  // Loops.
  FlagLoops(t.critical, r);
  for (const LoopMisclosure& l : r->loops) {
    if (!l.flagged) continue;
    std::string path;
    for (std::size_t i = 0; i < l.stations.size(); ++i)
      path += (i ? " -> " : "") + l.stations[i];
    Finding f;
    f.set = l.set;
    f.station = l.stations.size() > 1 ? l.stations[1] : "";
    f.where = "loop " + path;
    f.check = "loop_misclosure";
    const bool explained = set_flagged[l.set];
    const std::string text =
        "loop misclosure " + StrPrintf("%.2f", RadToMgon(l.misclosure_rad)) +
        " mgon, w = " + StrPrintf("%+.1f", l.w) + " (" + family + ")";
    if (std::abs(l.w) > batch::kMaxWAfterRemoval && !explained) {
      f.severity = FindingSeverity::kModelRejected;
      f.message = text + ", not explained by a flagged transfer: the set is "
                  "inconsistent; " + batch::LikelyCausesText();
    } else {
      f.severity = FindingSeverity::kWarning;
      f.message = text + (explained ? "; its set has a flagged transfer"
                                    : "; check the set's readings and ride");
    }
    attach(f);
  }
  // Stations reached by a single transfer: untestable.
  std::map<std::string, int> count;
  for (std::size_t k = 0; k < r->transfers.size(); ++k) {
    if (t.flagged[k]) continue;
    ++count[r->transfers[k].from];
    ++count[r->transfers[k].to];
  }
  for (const StationPrior& st : stations) {
    const bool fixed = st.known && !(st.sigma_rad > 0.0);
    if (fixed || count[st.name] != 1) continue;
    Finding f;
    f.severity = FindingSeverity::kNote;
    f.check = "untestable_station";
    f.station = st.name;
    f.message = "station " + st.name +
                " is reached by a single transfer: its orientation cannot be "
                "tested (no redundancy); add a second ride or set";
    attach(f);
  }
}

}  // namespace azt
