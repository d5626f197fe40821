#include "estimator/report/batch_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "estimator/batch/model_tests.h"
#include "estimator/combination_tests.h"
#include "estimator/pipeline.h"
#include "io/parallel.h"
#include "io/text_format.h"
#include "models/angle.h"
#include "models/conventions.h"
#include "models/imu_noise.h"

namespace azt {
namespace batch {

namespace {

// Mean epoch of the AC readings of a static period (its start when it has
// none), s.
double MeanReadingTime(const SetData& s, int period) {
  double sum_s = 0.0;
  int n = 0;
  for (const AcObservation& a : s.ac) {
    if (a.period != period) continue;
    sum_s += a.time_s;
    ++n;
  }
  return n > 0 ? sum_s / n : s.static_periods[period].t0_s;
}

// Heading change between two static periods from the adjusted attitudes
// (each period has one), continuous over whole turns: the adjusted yaw
// difference is exact modulo 2 pi, and the integrated heading track (which
// holds the number of turns, e.g. 400 gon on a turning table) picks the
// branch. Track values at the periods' mid epochs suffice for that (a rest
// does not turn, and the branches are 2 pi apart).
double AdjustedHeadingChange(const SetData& s, const SetEstimate& e,
                             int from_period, int to_period,
                             const std::vector<double>& track_time_s,
                             const std::vector<double>& track_heading_rad) {
  const int n = static_cast<int>(e.static_attitudes.size());
  if (from_period < 0 || to_period < 0 || from_period >= n ||
      to_period >= n ||
      to_period >= static_cast<int>(s.static_periods.size())) {
    return 0.0;
  }
  const double wrapped_rad =
      WrapRadSymmetric(e.static_attitudes[to_period].yaw_rad -
                       e.static_attitudes[from_period].yaw_rad);
  if (track_time_s.empty()) return wrapped_rad;
  auto track_at = [&](int period) {
    const StaticPeriod& sp = s.static_periods[period];
    const double t_s = 0.5 * (sp.t0_s + sp.t1_s);
    const auto it =
        std::lower_bound(track_time_s.begin(), track_time_s.end(), t_s);
    const std::size_t k = std::min<std::size_t>(
        static_cast<std::size_t>(it - track_time_s.begin()),
        track_time_s.size() - 1);
    return track_heading_rad[k];
  };
  const double integrated_rad = track_at(to_period) - track_at(from_period);
  const double turns =
      std::round((integrated_rad - wrapped_rad) / (2.0 * kPi));
  return wrapped_rad + 2.0 * kPi * turns;
}

// The settings of a batch run, as complete as the Euler pipeline's
// (pipeline.cc).
void AppendBatchSettings(
    const CampaignData& data, const BatchResult& r,
    std::vector<std::pair<std::string, std::string>>* settings) {
  // "value fixed" or "value estimated, sigma s mgon".
  auto parameter = [&](const char* fmt, double value, bool estimated,
                       double sigma_rad) {
    return StrPrintf(fmt, value) +
           (estimated ? " estimated, sigma " +
                            StrPrintf("%.3f", RadToMgon(sigma_rad)) + " mgon"
                      : std::string(" fixed"));
  };
  auto& st = *settings;
  st.emplace_back("method", MethodName(Method::kBatch));
  st.emplace_back("adjustment",
                  "joint least squares of all sets (Ceres): gyro rates over "
                  "intervals, static specific force, AC readings; one "
                  "attitude per static period, first occupation of each "
                  "set as the transfers' datum");
  bool drift = false;
  for (const SetEstimate& e : r.sets) drift |= !e.bias_drift_t_s.empty();
  st.emplace_back("gyro bias model",
                  drift ? "Gauss-Markov drift (bias segments)"
                        : "one constant bias per set");
  AddCampaignNoiseSettings(data, &st);
  st.emplace_back("imu_to_gap1_offset_gon",
                  parameter("%.5f", RadToGon(r.delta_rad), r.delta_estimated,
                            r.delta_sigma_rad));
  st.emplace_back("imu_to_gap1_tilt_mgon",
                  parameter("%.3f", RadToMgon(r.epsilon_rad),
                            r.epsilon_estimated, r.epsilon_sigma_rad));
  st.emplace_back("batch variance factor",
                  StrPrintf("%.4f", r.variance_factor));
  if (!r.variance_components.empty()) {
    std::string v = std::string(r.variance_components_converged
                                    ? "estimated"
                                    : "estimated, NOT converged") +
                    " (Foerstner, iterated; the sigmas carry them):";
    for (const VarianceComponent& vc : r.variance_components) {
      v += " " + (vc.group == "ac" ? "AC " + vc.station : std::string("IMU")) +
           " " +
           (vc.estimated ? StrPrintf("%.3f", vc.factor) + " +- " +
                               StrPrintf("%.3f", vc.sigma)
                         : std::string("1 (r < 1, not estimated)"));
    }
    st.emplace_back("variance components", v);
  }
}

// The static periods of a set with their mean rates, specific forces and
// the readings in them.
std::vector<StaticPeriodReport> StaticPeriodReports(const SetData& s) {
  std::vector<StaticPeriodReport> out;
  for (const StaticPeriod& sp : s.static_periods) {
    StaticPeriodReport rep;
    rep.t0_s = sp.t0_s;
    rep.t1_s = sp.t1_s;
    rep.samples = sp.end - sp.begin;
    for (std::size_t i = sp.begin; i < sp.end; ++i) {
      rep.mean_omega_ib_c_rad_s += s.samples[i].omega_ib_c_rad_s;
      rep.mean_f_ib_c_m_s2 += s.samples[i].f_ib_c_m_s2;
    }
    if (rep.samples > 0) {
      rep.mean_omega_ib_c_rad_s /= static_cast<double>(rep.samples);
      rep.mean_f_ib_c_m_s2 /= static_cast<double>(rep.samples);
    }
    out.push_back(rep);
  }
  for (const AcObservation& a : s.ac) {
    if (a.period < 0) continue;
    StaticPeriodReport& rep = out[a.period];
    ++rep.readings;
    bool seen = false;
    for (const auto& st : rep.stations) seen |= st == a.station;
    if (!seen) rep.stations.push_back(a.station);
  }
  return out;
}

// The first static period's adjusted attitude and bias as the set's
// "alignment", and its heading track.
void AlignmentAndTrack(const CampaignData& data, const SetData& s,
                       const SetEstimate& e, SetResult* sr) {
  sr->alignment.period = 0;
  if (!s.static_periods.empty()) {
    sr->alignment.duration_s =
        s.static_periods[0].t1_s - s.static_periods[0].t0_s;
  }
  sr->alignment.gyro_bias_c_rad_s = e.bias_c_rad_s;
  if (!e.static_attitudes.empty()) {
    sr->alignment.roll_rad = e.static_attitudes[0].roll_rad;
    sr->alignment.pitch_rad = e.static_attitudes[0].pitch_rad;
    sr->alignment.heading_rad = e.static_attitudes[0].yaw_rad;
  }
  sr->alignment.heading_source = "batch adjustment";
  // Heading track for the plots (paper Fig. 5, left) and the transfers'
  // heading changes (batch::HeadingTrackOf, ~10 Hz as the Euler pipeline
  // keeps it); the batch's own where it computed them
  // (BatchOptions::heading_tracks). The transfers come from the
  // adjustment.
  if (!e.track_time_s.empty()) {
    sr->track_time_s = e.track_time_s;
    sr->track_heading_rad = e.track_heading_rad;
    return;
  }
  HeadingTrackOf(s, e, data.site.latitude_rad, &sr->track_time_s,
                 &sr->track_heading_rad);
}

// The transfers of set s (in RunBatch order, from index `first`) with
// their readings, epochs and heading change; returns the index after them.
std::size_t SetTransfers(const SetData& s, const BatchResult& r,
                         std::size_t si, std::size_t first, SetResult* sr) {
  std::size_t k = first;
  while (k < r.transfers.size() && r.transfers[k].set == s.name) {
    const TransferResult& t = r.transfers[k];
    TransferResult tr = t;  // set, stations, periods, offset, sigmas
    for (const AcObservation& a : s.ac) {
      if (a.period == t.from_period) ++tr.readings_from;
      if (a.period == t.to_period) ++tr.readings_to;
    }
    // Epochs as in the Euler pipeline: the mean time of the readings.
    tr.t_from_s = MeanReadingTime(s, t.from_period);
    tr.t_to_s = MeanReadingTime(s, t.to_period);
    if (si < r.sets.size()) {
      tr.heading_change_rad = AdjustedHeadingChange(
          s, r.sets[si], t.from_period, t.to_period, sr->track_time_s,
          sr->track_heading_rad);
    }
    sr->transfers.push_back(tr);
    ++k;
  }
  return k;
}

// Loops of the transfers [first, end) of a set: from each transfer, the
// shortest run back to its start, with the sigma from the transfers'
// covariance.
void SetLoops(const SetData& s, const BatchResult& r, std::size_t first,
              std::size_t end, SetResult* sr) {
  for (std::size_t a = first; a < end; ++a) {
    double sum = 0.0;
    std::vector<std::string> stations{r.transfers[a].from};
    for (std::size_t b = a; b < end; ++b) {
      sum += r.transfers[b].orientation_offset_rad;
      stations.push_back(r.transfers[b].to);
      if (r.transfers[b].to == r.transfers[a].from) {
        LoopMisclosure l;
        l.set = s.name;
        l.stations = stations;
        l.misclosure_rad = WrapRadSymmetric(sum);
        double var = 0.0;
        for (std::size_t i = a; i <= b; ++i)
          for (std::size_t j = a; j <= b; ++j)
            var += r.transfer_covariance.matrix(i, j);
        l.sigma_rad = std::sqrt(std::max(0.0, var));
        sr->loops.push_back(l);
        break;
      }
    }
  }
}

}  // namespace

ProcessResult BatchToProcessResult(const CampaignData& data,
                                   const BatchResult& r) {
  ProcessResult p;
  p.method = Method::kBatch;
  // The heading tracks integrate every sample: the sets on two threads.
  std::vector<SetResult> tracked(data.sets.size());
  ForEachIndex(tracked.size(), [&](std::size_t si) {
    if (si < r.sets.size())
      AlignmentAndTrack(data, data.sets[si], r.sets[si], &tracked[si]);
  });
  std::size_t first_transfer = 0;
  for (std::size_t si = 0; si < data.sets.size(); ++si) {
    const SetData& s = data.sets[si];
    SetResult& sr = tracked[si];
    sr.name = s.name;
    sr.ok = true;
    sr.rate_hz = s.rate_hz;
    sr.samples = s.samples.size();
    sr.static_periods = StaticPeriodReports(s);
    const std::size_t end = SetTransfers(s, r, si, first_transfer, &sr);
    SetLoops(s, r, first_transfer, end, &sr);
    first_transfer = end;
    p.transfers.insert(p.transfers.end(), sr.transfers.begin(),
                       sr.transfers.end());
    p.loops.insert(p.loops.end(), sr.loops.begin(), sr.loops.end());
    p.sets.push_back(std::move(sr));
  }
  for (const StationEstimate& e : r.stations) {
    StationResult st;
    st.name = e.name;
    st.known = e.known;
    st.determined = e.known || e.estimated;
    st.orientation_rad = e.orientation_rad;
    st.sigma_rad = e.sigma_rad;
    st.sigma_rescaled_rad = e.sigma_rescaled_rad;
    p.stations.push_back(st);
  }
  p.summary = SummarizeByDirection(p.transfers);
  AppendBatchSettings(data, r, &p.settings);
  // Loop misclosures: w and flags as for the Euler methods (one family of
  // transfers and loops, combination_tests.h); the batch's own tests of
  // the readings are its data snooping and group tests.
  FlagLoops(CombinationCritical(p), &p);
  AddBatchFindings(r, &p, &p.sigma_scale);
  // Per-group sigmas only where the model tests applied that rule.
  if (!p.sigma_rescaled_per_group) {
    for (StationResult& st : p.stations) st.sigma_rescaled_rad = 0.0;
    for (TransferResult& t : p.transfers) t.sigma_rescaled_rad = 0.0;
    for (SetResult& sr : p.sets)
      for (TransferResult& t : sr.transfers) t.sigma_rescaled_rad = 0.0;
  }
  return p;
}

namespace {

// Unit of a covariance parameter at the report edge and the factor from SI.
void EdgeUnit(const std::string& si_unit, std::string* unit, double* factor) {
  if (si_unit == "rad") {
    *unit = "mgon";
    *factor = RadToMgon(1.0);
  } else if (si_unit == "rad/s") {
    *unit = "deg/h";
    *factor = RadPerSToDegPerH(1.0);
  } else {
    *unit = "ppm";
    *factor = 1e6;
  }
}

nlohmann::json OutliersToJson(const BatchResult& r) {
  nlohmann::json outliers = nlohmann::json::array();
  for (const Outlier& o : r.outliers) {
    outliers.push_back({{"set", o.set},
                        {"observation", o.observation + 1},
                        {"station", o.station},
                        {"time_s", o.time_s},
                        {"file", o.source_file},
                        {"line", o.source_line},
                        {"w", o.w},
                        {"residual_mgon", RadToMgon(o.residual_rad)},
                        {"iteration", o.iteration}});
  }
  return outliers;
}

// Model tests (model_tests.h): the group tests in one family with the
// global test, and the snooping stop rule.
void ModelTestsToJson(const BatchResult& r, nlohmann::json* j) {
  using nlohmann::json;
  json groups = json::array();
  for (const GroupTest& g : r.group_tests.groups) {
    groups.push_back(
        {{"kind", g.kind == ResidualGroupKind::kAcStation ? "ac_station"
                                                          : "imu_set"},
         {"set", g.set},
         {"station", g.station},
         {"residuals", g.residuals},
         {"redundancy", g.redundancy},
         {"variance_factor", g.variance_factor},
         {"critical", g.tested ? json(g.critical) : json()},
         {"tested", g.tested},
         {"passed", g.passed}});
  }
  (*j)["group_tests"] = {{"alpha_family", r.group_tests.alpha_family},
                         {"alpha_test", r.group_tests.alpha_test},
                         {"tests", r.group_tests.tests},
                         {"groups", groups}};
  (*j)["snooping_stop"] = {{"stopped", r.snooping_stop.stopped},
                           {"rule", r.snooping_stop.rule},
                           {"set", r.snooping_stop.set},
                           {"station", r.snooping_stop.station},
                           {"w", r.snooping_stop.w},
                           {"message", r.snooping_stop.message}};
}

// Covariance: joint parameters, then per-ride transfers, at the report
// edge's units.
nlohmann::json CovarianceToJson(const BatchResult& r) {
  using nlohmann::json;
  std::vector<std::string> names, units;
  std::vector<double> factors;
  for (std::size_t i = 0; i < r.covariance.parameters.size(); ++i) {
    std::string unit;
    double f = 1.0;
    EdgeUnit(r.covariance.units[i], &unit, &f);
    names.push_back(r.covariance.parameters[i]);
    units.push_back(unit);
    factors.push_back(f);
  }
  const std::size_t nj = names.size();
  for (const auto& t : r.transfer_covariance.parameters) {
    names.push_back("transfer " + t);
    units.push_back("mgon");
    factors.push_back(RadToMgon(1.0));
  }
  const std::size_t n = names.size();
  json matrix = json::array();
  for (std::size_t a = 0; a < n; ++a) {
    json row = json::array();
    for (std::size_t b = 0; b < n; ++b) {
      double v = 0.0;
      if (a < nj && b < nj) v = r.covariance.matrix(a, b);
      if (a >= nj && b >= nj) v = r.transfer_covariance.matrix(a - nj, b - nj);
      row.push_back(v * factors[a] * factors[b]);
    }
    matrix.push_back(row);
  }
  return {{"parameters", names},
          {"units", units},
          {"matrix", matrix},
          {"note",
           "entries in unit_i * unit_j (mgon^2 between angles); stations, "
           "calibration and biases from the joint adjustment, transfers from "
           "the per-ride adjustments; cross terms between the two are 0"}};
}

nlohmann::json AcReadingsToJson(const BatchResult& r) {
  using nlohmann::json;
  json ac = json::array();
  for (const AcDiagnostic& d : r.ac) {
    ac.push_back(
        {{"set", d.set},
         {"observation", d.observation + 1},
         {"station", d.station},
         {"time_s", d.time_s},
         {"file", d.source_file},
         {"line", d.source_line},
         {"residual_mgon", RadToMgon(d.residual_rad)},
         {"redundancy", d.redundancy},
         {"w", d.w},
         {"mdb_mgon",
          std::isfinite(d.mdb_rad) ? json(RadToMgon(d.mdb_rad)) : json()}});
  }
  return ac;
}

nlohmann::json CalibrationToJson(const BatchResult& r) {
  return {{"delta_gon", RadToGon(r.delta_rad)},
          {"delta_sigma_mgon", RadToMgon(r.delta_sigma_rad)},
          {"delta_estimated", r.delta_estimated},
          {"epsilon_mgon", RadToMgon(r.epsilon_rad)},
          {"epsilon_sigma_mgon", RadToMgon(r.epsilon_sigma_rad)},
          {"epsilon_estimated", r.epsilon_estimated},
          {"gyro_scale_ppm",
           {r.scale.x() * 1e6, r.scale.y() * 1e6, r.scale.z() * 1e6}},
          {"gyro_scale_sigma_ppm",
           {r.scale_sigma.x() * 1e6, r.scale_sigma.y() * 1e6,
            r.scale_sigma.z() * 1e6}},
          {"gyro_scale_estimated", r.scale_estimated}};
}

nlohmann::json BatchSetsToJson(const BatchResult& r) {
  using nlohmann::json;
  json sets = json::array();
  for (const SetEstimate& s : r.sets) {
    const Eigen::Vector3d b = s.bias_c_rad_s * RadPerSToDegPerH(1.0);
    const Eigen::Vector3d sb = s.bias_sigma_c_rad_s * RadPerSToDegPerH(1.0);
    json headings = json::array(), sig = json::array();
    for (std::size_t p = 0; p < s.static_attitudes.size(); ++p) {
      headings.push_back(
          RadToGon(WrapRad0To2Pi(s.static_attitudes[p].yaw_rad)));
      sig.push_back(RadToMgon(s.static_heading_sigma_rad[p]));
    }
    sets.push_back({{"set", s.name},
                    {"gyro_bias_deg_per_h", {b.x(), b.y(), b.z()}},
                    {"gyro_bias_sigma_deg_per_h", {sb.x(), sb.y(), sb.z()}},
                    {"static_heading_gon", headings},
                    {"static_heading_sigma_mgon", sig}});
  }
  return sets;
}

}  // namespace

nlohmann::json BatchExtrasToJson(const BatchResult& r) {
  nlohmann::json j;
  j["variance_factor"] = r.variance_factor;
  j["global_test"] = {{"statistic", r.global_test.statistic},
                      {"quantile", r.global_test.quantile},
                      {"passed", r.global_test.passed},
                      {"dof", r.global_test.dof},
                      {"alpha", r.global_test.alpha}};
  j["outliers"] = OutliersToJson(r);
  ModelTestsToJson(r, &j);
  j["covariance"] = CovarianceToJson(r);
  j["ac_readings"] = AcReadingsToJson(r);
  j["calibration"] = CalibrationToJson(r);
  j["batch_sets"] = BatchSetsToJson(r);
  if (!r.variance_components.empty()) {
    nlohmann::json groups = nlohmann::json::array();
    for (const VarianceComponent& vc : r.variance_components) {
      groups.push_back({{"group", vc.group},
                        {"station", vc.station},
                        {"residuals", vc.residuals},
                        {"redundancy", vc.redundancy},
                        {"factor", vc.factor},
                        {"sigma", vc.sigma},
                        {"estimated", vc.estimated}});
    }
    j["variance_components"] = {
        {"method", "Foerstner, iterated"},
        {"iterations", r.variance_component_iterations},
        {"converged", r.variance_components_converged},
        {"groups", groups}};
  }
  j["messages"] = r.messages;
  j["num_residuals"] = r.num_residuals;
  j["num_parameters"] = r.num_parameters;
  j["solve_time_s"] = r.solve_time_s;
  return j;
}

}  // namespace batch
}  // namespace azt
