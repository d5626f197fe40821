#include "estimator/batch/model_tests.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "estimator/batch/problem.h"
#include "estimator/stats/chi_square.h"
#include "io/text_format.h"
#include "models/angle.h"
#include "models/imu_noise.h"

namespace azt {
namespace batch {
namespace {

std::string RestText(int period) {
  return period >= 0 ? "rest " + std::to_string(period + 1) : std::string();
}

}  // namespace

GroupTestSummary RunGroupTests(const GroupTestInput& in, double alpha_family) {
  GroupTestSummary out;
  out.alpha_family = alpha_family;
  const std::size_t ns = in.set_names.size();
  // AC groups per station (first appearance order) and IMU groups per set.
  std::map<std::string, std::size_t> station_group;
  std::vector<GroupTest> ac_groups;
  std::vector<GroupTest> imu(ns);
  std::vector<double> ac_hat_of_set(ns, 0.0);
  double ac_redundancy = 0.0;
  for (std::size_t s = 0; s < ns; ++s) {
    imu[s].kind = ResidualGroupKind::kImuSet;
    imu[s].set = in.set_names[s];
  }
  for (const ResidualRow& r : in.rows) {
    if (r.kind == ResidualGroupKind::kAcStation) {
      auto it = station_group.find(r.station);
      if (it == station_group.end()) {
        it = station_group.emplace(r.station, ac_groups.size()).first;
        GroupTest g;
        g.kind = ResidualGroupKind::kAcStation;
        g.station = r.station;
        ac_groups.push_back(g);
      }
      GroupTest& g = ac_groups[it->second];
      ++g.residuals;
      g.omega += r.v * r.v;
      g.redundancy += std::max(0.0, r.redundancy);
      ac_redundancy += std::max(0.0, r.redundancy);
      if (r.set >= 0 && r.set < static_cast<int>(ns))
        ac_hat_of_set[r.set] += 1.0 - std::max(0.0, r.redundancy);
    } else if (r.set >= 0 && r.set < static_cast<int>(ns)) {
      ++imu[r.set].residuals;
      imu[r.set].omega += r.v * r.v;
    }
  }
  // IMU redundancy: the exact total shared in proportion to each set's
  // residuals minus its own parameters (see the header).
  const double r_total =
      static_cast<double>(in.num_residuals - in.num_parameters);
  const double r_imu = std::max(0.0, r_total - ac_redundancy);
  std::vector<double> weight(ns, 0.0);
  double weight_sum = 0.0;
  for (std::size_t s = 0; s < ns; ++s) {
    const int u_s = s < in.set_parameters.size() ? in.set_parameters[s] : 0;
    weight[s] = std::max(
        0.0, imu[s].residuals - u_s + ac_hat_of_set[s]);
    weight_sum += weight[s];
  }
  for (std::size_t s = 0; s < ns; ++s) {
    imu[s].redundancy = weight_sum > 0.0 ? r_imu * weight[s] / weight_sum : 0.0;
  }
  for (GroupTest& g : ac_groups) out.groups.push_back(g);
  for (GroupTest& g : imu) out.groups.push_back(g);

  // Sidak level over the tested groups and the global test.
  int tested = 0;
  for (GroupTest& g : out.groups) {
    g.tested = g.redundancy >= 1.0;
    tested += g.tested ? 1 : 0;
  }
  out.tests = tested + 1;
  out.alpha_test =
      1.0 - std::pow(1.0 - alpha_family, 1.0 / static_cast<double>(out.tests));
  for (GroupTest& g : out.groups) {
    g.alpha = out.alpha_test;
    if (g.redundancy > 0.0) g.variance_factor = g.omega / g.redundancy;
    if (!g.tested) continue;
    g.critical =
        ChiSquareQuantile(1.0 - out.alpha_test, g.redundancy) / g.redundancy;
    g.passed = g.variance_factor <= g.critical;
  }
  return out;
}

std::vector<InconsistentOccupation> FindInconsistentOccupations(
    const CampaignData& c) {
  std::vector<InconsistentOccupation> out;
  const double arw =
      ArwDegPerHPerSqrtHzToRadPerSqrtS(c.imu.arw_deg_per_h_per_sqrt_hz);
  for (std::size_t si = 0; si < c.sets.size(); ++si) {
    const SetData& s = c.sets[si];
    std::map<std::pair<int, std::string>, std::vector<int>> occ;
    for (std::size_t k = 0; k < s.ac.size(); ++k)
      occ[{s.ac[k].period, s.ac[k].station}].push_back(static_cast<int>(k));
    for (const auto& [key, idx] : occ) {
      if (idx.size() < 2) continue;
      double t_lo = s.ac[idx.front()].time_s, t_hi = t_lo;
      for (int k : idx) {
        t_lo = std::min(t_lo, s.ac[k].time_s);
        t_hi = std::max(t_hi, s.ac[k].time_s);
      }
      const double sigma_d_rad =
          std::sqrt(c.ac_sigma_rad * c.ac_sigma_rad + arw * arw * (t_hi - t_lo));
      if (!(sigma_d_rad > 0.0)) continue;
      auto dev = [&](int a, int b) {
        return std::abs(WrapRadSymmetric(s.ac[a].hz_rad - s.ac[b].hz_rad));
      };
      // The medoid among the face-I readings when there are any: a face-II
      // reading may be unreduced (200 gon off), a face-I reading never is,
      // so every occupation keeps the same side of such a split.
      bool any_face_one = false;
      for (int k : idx) any_face_one |= s.ac[k].face == 1;
      int medoid = idx.front();
      double best = -1.0;
      for (int a : idx) {
        if (any_face_one && s.ac[a].face != 1) continue;
        double sum = 0.0;
        for (int b : idx) sum += dev(a, b);
        if (best < 0.0 || sum < best) best = sum, medoid = a;
      }
      InconsistentOccupation io;
      for (int k : idx) {
        const double d = dev(k, medoid);
        if (!(d > 10.0 * sigma_d_rad)) continue;
        io.excluded.push_back(k);
        if (d > io.worst_rad) {
          io.worst_rad = d;
          io.where = s.ac[k].source_file.empty()
                         ? "reading " + std::to_string(k + 1)
                         : s.ac[k].source_file + ":" +
                               std::to_string(s.ac[k].source_line);
        }
      }
      if (io.excluded.size() < 2) continue;  // one blunder: data snooping
      io.set = s.name;
      io.station = key.second;
      io.set_index = static_cast<int>(si);
      io.period = key.first;
      io.readings = static_cast<int>(idx.size());
      io.sigma_d_rad = sigma_d_rad;
      out.push_back(io);
    }
  }
  return out;
}

// The third rule applies within a set (model_tests.h gives the rules): a
// second blunder of |w| > 10 in the same set is far less likely than a
// systematic error of the set that the first removal did not explain;
// blunders in different sets are independent and removed one by one.
SnoopingStop CheckSnoopingStop(
    const std::vector<std::pair<std::string, std::string>>& removed,
    const std::string& set, const std::string& station, int period, double w,
    int total_readings, bool after_removal) {
  SnoopingStop stop;
  stop.set = set;
  stop.station = station;
  stop.period = period;
  stop.w = w;
  stop.removed = static_cast<int>(removed.size());
  int same = 0;
  bool same_set = false;
  for (const auto& [s, st] : removed) {
    same += (s == set && st == station);
    same_set |= s == set;
  }
  const std::string w_text = StrPrintf("%.1f", w);
  if (same + 1 > kMaxRemovedPerOccupation) {
    stop.stopped = true;
    stop.rule = "per_station";
    stop.message = "data snooping would remove reading " +
                   std::to_string(same + 1) + " of station " + station +
                   " in set " + set + " (w = " + w_text + "); more than " +
                   std::to_string(kMaxRemovedPerOccupation) +
                   " per station and set is not a gross error but a "
                   "systematic one: the set is inconsistent";
  } else if (static_cast<double>(removed.size() + 1) >
             kMaxRemovedFraction * static_cast<double>(total_readings)) {
    stop.stopped = true;
    stop.rule = "fraction";
    stop.message = "data snooping would remove " +
                   std::to_string(removed.size() + 1) + " of " +
                   std::to_string(total_readings) +
                   " readings (more than 10 %; next: station " + station +
                   " in set " + set + ", w = " + w_text +
                   "): the model does not fit these data";
  } else if (after_removal && same_set && std::abs(w) > kMaxWAfterRemoval) {
    stop.stopped = true;
    stop.rule = "w_after_removal";
    stop.message = "after removing " + std::to_string(removed.size()) +
                   " reading(s), |w| is still " +
                   StrPrintf("%.1f", std::abs(w)) +
                   " > 10 in the same set (station " + station + " in set " +
                   set + "): a systematic error of the set, not a blunder";
  }
  return stop;
}

std::map<std::string, double> AcGroupsToRescale(const GroupTestSummary& gt) {
  std::map<std::string, double> out;
  for (const GroupTest& g : gt.groups) {
    if (!g.tested || g.passed) continue;
    if (g.kind != ResidualGroupKind::kAcStation ||
        g.variance_factor > kModelErrorVarianceFactor)
      return {};
    out[g.station] = g.variance_factor;
  }
  return out;
}

std::string LikelyCausesText() {
  return "likely causes: units (Hz/V in degrees instead of gon, a gyro "
         "logged in rad/s under a deg/s header), face reduction (face-II "
         "readings not reduced, Hz off by 200 gon), a mislabelled station, "
         "a clock offset between the total station and the IMU "
         "(tps_time_offset_s)";
}

namespace {

// The direct causes, model rejections each: the snooping stop rule,
// occupations inconsistent before the adjustment, w-tests still beyond the
// critical value, occupations that lost every reading.
void AddDirectRejections(const BatchResult& r, std::vector<Finding>* out) {
  std::vector<Finding>& rejected = *out;
  // 1. The snooping stop rule.
  if (r.snooping_stop.stopped) {
    Finding f;
    f.severity = FindingSeverity::kModelRejected;
    f.check = "snooping_stop";
    f.set = r.snooping_stop.set;
    f.station = r.snooping_stop.station;
    f.where = RestText(r.snooping_stop.period);
    f.message = r.snooping_stop.message + "; " + LikelyCausesText();
    rejected.push_back(f);
  }
  // 1b. Occupations inconsistent before the adjustment.
  for (const InconsistentOccupation& io : r.inconsistent_occupations) {
    Finding f;
    f.severity = FindingSeverity::kModelRejected;
    f.check = "occupation_inconsistent";
    f.set = io.set;
    f.station = io.station;
    f.where = RestText(io.period) + ", " + io.where;
    const double worst_gon = RadToGon(io.worst_rad);
    const std::string first =
        std::abs(worst_gon - 200.0) < 1.0
            ? "Hz about 200 gon apart: face reduction (face-II readings not "
              "reduced); "
            : "";
    f.message = std::to_string(io.excluded.size()) + " of the " +
                std::to_string(io.readings) + " readings of station " +
                io.station + " in " + RestText(io.period) + " of set " +
                io.set + " deviate by up to " + StrPrintf("%.4f", worst_gon) +
                " gon from the others (expected <= 10 x " +
                StrPrintf("%.2f", RadToMgon(io.sigma_d_rad)) +
                " mgon): the occupation is inconsistent, those readings were "
                "left out of the adjustment; " +
                first + LikelyCausesText();
    rejected.push_back(f);
  }
  // 2. w-tests still beyond the critical value (stop, or snooping off).
  {
    const AcDiagnostic* worst = nullptr;
    int beyond = 0;
    for (const AcDiagnostic& d : r.ac) {
      if (!(std::abs(d.w) > r.w_critical)) continue;
      ++beyond;
      if (worst == nullptr || std::abs(d.w) > std::abs(worst->w)) worst = &d;
    }
    if (worst != nullptr && r.w_critical > 0.0) {
      Finding f;
      f.severity = FindingSeverity::kModelRejected;
      f.check = "w_test";
      f.set = worst->set;
      f.station = worst->station;
      f.where = ReadingPlace(worst->source_file, worst->source_line,
                             worst->time_s);
      f.message =
          std::to_string(beyond) +
          " AC reading(s) still beyond the w-test's critical value " +
          StrPrintf("%.2f", r.w_critical) +
          " after data snooping; worst w = " + StrPrintf("%.1f", worst->w) +
          " (residual " + StrPrintf("%.2f", RadToMgon(worst->residual_rad)) +
          " mgon)";
      rejected.push_back(f);
    }
  }
  // 3. Occupations that lost every reading.
  for (const LostOccupation& lo : r.lost_occupations) {
    Finding f;
    f.severity = FindingSeverity::kModelRejected;
    f.check = "station_lost";
    f.set = lo.set;
    f.station = lo.station;
    f.where = RestText(lo.period);
    f.message = "all " + std::to_string(lo.readings) + " reading(s) of station " +
                lo.station + " in this rest were removed by data snooping: the "
                "set gives no transfer to or from it; " + LikelyCausesText();
    rejected.push_back(f);
  }
}

// The state the group tests leave for the global test and the rescaling.
struct GroupOutcome {
  bool noise_off = false;
  const GroupTest* worst_group = nullptr;
};

// The group tests: a noise level off (warning) or a model error (rejected).
GroupOutcome AddGroupFindings(const GroupTestSummary& gt,
                              const std::string& family,
                              std::vector<Finding>* rejected_out,
                              std::vector<Finding>* warnings_out) {
  std::vector<Finding>& rejected = *rejected_out;
  std::vector<Finding>& warnings = *warnings_out;
  bool noise_off = false;
  const GroupTest* worst_group = nullptr;
  for (const GroupTest& g : gt.groups) {
    if (!g.tested || g.passed) continue;
    if (worst_group == nullptr ||
        g.variance_factor / g.critical >
            worst_group->variance_factor / worst_group->critical)
      worst_group = &g;
  }
  for (const GroupTest& g : gt.groups) {
    if (!g.tested || g.passed) continue;
    Finding f;
    f.check = g.kind == ResidualGroupKind::kAcStation ? "group_ac_station"
                                                      : "group_imu_set";
    f.set = g.set;
    f.station = g.station;
    const std::string what =
        g.kind == ResidualGroupKind::kAcStation
            ? "the AC readings of station " + g.station
            : "the IMU residuals (gyro, levelling) of set " + g.set;
    const std::string stat =
        "variance factor " + StrPrintf("%.3g", g.variance_factor) +
        " (redundancy " + StrPrintf("%.1f", g.redundancy) + ", critical " +
        StrPrintf("%.3g", g.critical) + "; " + family + ")";
    if (g.variance_factor > kModelErrorVarianceFactor) {
      f.severity = FindingSeverity::kModelRejected;
      f.message = what + " are inconsistent as a whole: " + stat +
                  ", beyond a noise level (sigma off by more than a factor "
                  "2); " +
                  (g.kind == ResidualGroupKind::kAcStation
                       ? LikelyCausesText()
                       : "a rotation inside a rest, a wrong IMU model, or " +
                             LikelyCausesText());
      rejected.push_back(f);
    } else {
      noise_off = true;
      f.severity = FindingSeverity::kWarning;
      f.message =
          "noise level off: " + what + " give " + stat +
          "; no single reading stands out, so the a-priori noise (" +
          (g.kind == ResidualGroupKind::kAcStation ? "ac_sigma_mgon"
                                                   : "imu ARW") +
          ") is likely too small (real KVH 1750s: ARW 0.62-0.71 against a "
          "data sheet 0.55 deg/h/sqrt(Hz)); sigmas rescaled, see below";
      warnings.push_back(f);
    }
  }
  GroupOutcome outcome;
  outcome.noise_off = noise_off;
  outcome.worst_group = worst_group;
  return outcome;
}

// The global test in the same family as the groups: with no rejection and
// s0^2 within a noise level, a warning (noise level off).
void AddGlobalTestFinding(const BatchResult& r, const std::string& family,
                          GroupOutcome* outcome,
                          std::vector<Finding>* rejected_out,
                          std::vector<Finding>* warnings_out) {
  const GroupTestSummary& gt = r.group_tests;
  std::vector<Finding>& rejected = *rejected_out;
  std::vector<Finding>& warnings = *warnings_out;
  bool& noise_off = outcome->noise_off;
  const GroupTest* worst_group = outcome->worst_group;
  const double dof = r.global_test.dof;
  bool global_rejected = false;
  if (dof > 0.0) {
    const double q = ChiSquareQuantile(1.0 - gt.alpha_test, dof);
    global_rejected = r.global_test.statistic > q;
    if (global_rejected && rejected.empty() &&
        r.variance_factor <= kModelErrorVarianceFactor) {
      noise_off = true;
      if (worst_group == nullptr) {
        Finding f;
        f.severity = FindingSeverity::kWarning;
        f.check = "global_test";
        f.message = "noise level off: global variance factor s0^2 = " +
                    StrPrintf("%.3g", r.variance_factor) + " (dof " +
                    StrPrintf("%.0f", dof) + ", critical " +
                    StrPrintf("%.3g", q / dof) + "; " + family +
                    ") while no group stands out; sigmas "
                    "rescaled, see below";
        warnings.push_back(f);
      }
    } else if (global_rejected && rejected.empty()) {
      Finding f;
      f.severity = FindingSeverity::kModelRejected;
      f.check = "global_test";
      f.message = "global variance factor s0^2 = " +
                  StrPrintf("%.3g", r.variance_factor) +
                  " is beyond a noise level (> 4); " + LikelyCausesText();
      rejected.push_back(f);
    }
  }
}

// Where only the noise level is off: the sigmas rescaled, per AC-station
// group where only those groups are off, else by the global s0.
void AddRescaling(const BatchResult& r, const GroupOutcome& outcome,
                  const std::vector<Finding>& rejected, ProcessResult* p,
                  double* sigma_scale, std::vector<Finding>* warnings_out) {
  const GroupTestSummary& gt = r.group_tests;
  const bool noise_off = outcome.noise_off;
  std::vector<Finding>& warnings = *warnings_out;
  const std::map<std::string, double> per_group = AcGroupsToRescale(gt);
  if (noise_off && rejected.empty() && !per_group.empty()) {
    p->sigma_rescaled_per_group = true;
    for (const auto& [station, s2] : per_group) {
      Finding f;
      f.severity = FindingSeverity::kWarning;
      f.check = "group_rescaled";
      f.station = station;
      f.message = "sigma of the AC readings of station " + station +
                  " rescaled by s_g = sqrt(" + StrPrintf("%.3g", s2) +
                  ") = " + StrPrintf("%.3f", std::sqrt(s2)) +
                  " (only this group is off, the IMU groups pass: the other "
                  "sigmas stay, no global s0); the stations' and transfers' "
                  "sigmas propagate it, report and result.json give both";
      warnings.push_back(f);
    }
  } else if (noise_off && rejected.empty()) {
    *sigma_scale = std::sqrt(std::max(1.0, r.variance_factor));
    Finding f;
    f.severity = FindingSeverity::kWarning;
    f.check = "sigma_rescaled";
    f.message = "sigmas rescaled by s0 = sqrt(" +
                StrPrintf("%.3g", r.variance_factor) +
                ") = " + StrPrintf("%.3f", *sigma_scale) +
                "; report and result.json give both the a-priori and the "
                "rescaled sigma";
    warnings.push_back(f);
  }
}

// Notes: the worst group where the model was rejected, and every reading
// data snooping removed.
void AddNotes(const BatchResult& r, const GroupOutcome& outcome,
              const std::vector<Finding>& rejected,
              std::vector<Finding>* notes_out) {
  const GroupTest* worst_group = outcome.worst_group;
  std::vector<Finding>& notes = *notes_out;
  // Where rejected: point at the worst group as well.
  if (!rejected.empty() && worst_group != nullptr) {
    bool already = false;
    for (const Finding& f : rejected)
      already |= f.check.rfind("group_", 0) == 0;
    if (!already) {
      Finding f;
      f.severity = FindingSeverity::kNote;
      f.check = "worst_group";
      f.set = worst_group->set;
      f.station = worst_group->station;
      f.message = "worst residual group: variance factor " +
                  StrPrintf("%.3g", worst_group->variance_factor) +
                  " (critical " + StrPrintf("%.3g", worst_group->critical) +
                  ")";
      notes.push_back(f);
    }
  }
  // Removed readings.
  for (const Outlier& o : r.outliers) {
    Finding f;
    f.severity = FindingSeverity::kNote;
    f.check = "snooping_removed";
    f.set = o.set;
    f.station = o.station;
    f.where = ReadingPlace(o.source_file, o.source_line, o.time_s) + ", " +
              RestText(o.period);
    f.message = "removed by data snooping: w = " + StrPrintf("%.1f", o.w) +
                ", residual " + StrPrintf("%.2f", RadToMgon(o.residual_rad)) +
                " mgon";
    notes.push_back(f);
  }

}

// Attach each finding to the set it names, else to the campaign; the
// rejections worst first, then the warnings, then the notes.
void AttachFindings(std::vector<Finding> rejected,
                    const std::vector<Finding>& warnings,
                    const std::vector<Finding>& notes, ProcessResult* p) {
  auto attach = [&](const Finding& f) {
    for (SetResult& s : p->sets) {
      if (!f.set.empty() && s.name == f.set) {
        s.findings.push_back(f);
        return;
      }
    }
    p->findings.push_back(f);
  };
  std::stable_sort(rejected.begin(), rejected.end(),
                   [](const Finding& a, const Finding& b) {
                     auto rank = [](const Finding& f) {
                       if (f.check == "occupation_inconsistent") return 0;
                       if (f.check == "snooping_stop") return 0;
                       if (f.check == "station_lost") return 1;
                       if (f.check == "w_test") return 2;
                       return 3;
                     };
                     return rank(a) < rank(b);
                   });
  for (const Finding& f : rejected) attach(f);
  for (const Finding& f : warnings) attach(f);
  for (const Finding& f : notes) attach(f);
}

}  // namespace

void AddBatchFindings(const BatchResult& r, ProcessResult* p,
                      double* sigma_scale) {
  *sigma_scale = 1.0;
  std::vector<Finding> rejected, warnings, notes;
  const GroupTestSummary& gt = r.group_tests;
  const std::string family = "family-wise alpha " +
                             StrPrintf("%g", gt.alpha_family * 100.0) +
                             " % over " + std::to_string(gt.tests) +
                             " tests (global + groups), each at " +
                             StrPrintf("%.3g", gt.alpha_test * 100.0) + " %";
  AddDirectRejections(r, &rejected);
  GroupOutcome outcome = AddGroupFindings(gt, family, &rejected, &warnings);
  AddGlobalTestFinding(r, family, &outcome, &rejected, &warnings);
  AddRescaling(r, outcome, rejected, p, sigma_scale, &warnings);
  AddNotes(r, outcome, rejected, &notes);
  AttachFindings(std::move(rejected), warnings, notes, p);
}

}  // namespace batch
}  // namespace azt
