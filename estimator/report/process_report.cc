#include "estimator/report/process_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "estimator/batch/problem.h"
#include "estimator/report/batch_report.h"
#include "estimator/report/plot_data.h"
#include "io/text_format.h"
#include "models/angle.h"
#include "models/imu_noise.h"

namespace azt {
namespace {

constexpr double kArcsecPerDeg = 3600.0;

std::string Join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) s += sep;
    s += v[i];
  }
  return s;
}

nlohmann::json Vec(const Eigen::Vector3d& v, double scale) {
  return nlohmann::json::array({v.x() * scale, v.y() * scale, v.z() * scale});
}

}  // namespace

bool ParseReportUnits(const std::string& name, ReportUnits* units) {
  if (name == "gon") {
    *units = ReportUnits::kGon;
  } else if (name == "deg") {
    *units = ReportUnits::kDeg;
  } else {
    return false;
  }
  return true;
}

AngleFormat::AngleFormat(ReportUnits u)
    : large_unit(u == ReportUnits::kGon ? "gon" : "deg"),
      small_unit(u == ReportUnits::kGon ? "mgon" : "arcsec"),
      large_fmt(u == ReportUnits::kGon ? "%.5f" : "%.6f"),
      units(u) {}

double AngleFormat::Large(double rad) const {
  return units == ReportUnits::kGon ? RadToGon(rad) : RadToDeg(rad);
}

double AngleFormat::Small(double rad) const {
  return units == ReportUnits::kGon ? RadToMgon(rad)
                                    : RadToDeg(rad) * kArcsecPerDeg;
}

namespace {

// The tests of the joint batch adjustment a geodesist checks before using
// its result: variance factor and global test, the IMU-to-GAP1 offset, the
// AC readings removed by data snooping (named by file:line and time).
void WriteBatchTests(const batch::BatchResult& b, const AngleFormat& u,
                     std::ostream& out) {
  char line[256];
  out << "\njoint adjustment (batch):\n";
  std::snprintf(line, sizeof(line),
                "  residuals %d, parameters %d, solve %.2f s\n"
                "  a-posteriori variance factor s0^2 = %.3f\n"
                "  global test: Omega = %.2f, dof %.0f, chi2 quantile (%.0f %%) "
                "%.2f -> %s\n",
                b.num_residuals, b.num_parameters, b.solve_time_s,
                b.variance_factor, b.global_test.statistic, b.global_test.dof,
                100.0 * (1.0 - b.global_test.alpha), b.global_test.quantile,
                b.global_test.passed ? "passed" : "REJECTED");
  out << line;
  out << "  IMU-to-GAP1 offset " << StrPrintf(u.large_fmt, u.Large(b.delta_rad))
      << " " << u.large_unit;
  if (b.delta_estimated) {
    std::snprintf(line, sizeof(line), " +- %.2f %s (estimated)",
                  u.Small(b.delta_sigma_rad), u.small_unit);
    out << line;
  } else {
    out << " (fixed)";
  }
  out << "\n";
  if (b.outliers.empty()) {
    out << "  data snooping: no AC reading flagged\n";
    return;
  }
  out << "  data snooping removed " << b.outliers.size()
      << " AC reading(s):\n";
  for (const batch::Outlier& o : b.outliers) {
    std::snprintf(line, sizeof(line), "w = %.2f, residual %.2f %s",
                  o.w, u.Small(o.residual_rad), u.small_unit);
    out << "    round " << o.iteration << ": set " << o.set << ", "
        << o.station << " at "
        << ReadingPlace(o.source_file, o.source_line, o.time_s) << ": "
        << line << "\n";
  }
}

// The details behind the batch tests: the largest w-tests with their
// redundancy numbers and minimal detectable biases, and the solver's notes.
void WriteBatchDetails(const batch::BatchResult& b, const AngleFormat& u,
                       std::ostream& out) {
  std::vector<const batch::AcDiagnostic*> ac;
  for (const batch::AcDiagnostic& d : b.ac) ac.push_back(&d);
  std::sort(ac.begin(), ac.end(), [](const auto* a, const auto* c) {
    return std::abs(a->w) > std::abs(c->w);
  });
  if (ac.empty() && b.messages.empty()) return;
  out << "\njoint adjustment (batch), details:\n";
  if (!ac.empty()) {
    out << "  largest w-tests of the AC readings (w, redundancy r, MDB):\n";
  }
  char line[160];
  for (size_t k = 0; k < ac.size() && k < 5; ++k) {
    std::snprintf(line, sizeof(line), "w = %+.2f, r = %.2f, MDB %.2f %s",
                  ac[k]->w, ac[k]->redundancy, u.Small(ac[k]->mdb_rad),
                  u.small_unit);
    out << "    set " << ac[k]->set << ", " << ac[k]->station << " at "
        << ReadingPlace(ac[k]->source_file, ac[k]->source_line,
                        ac[k]->time_s)
        << ": " << line << "\n";
  }
  for (const std::string& m : b.messages) out << "  note: " << m << "\n";
}

}  // namespace

void WriteRunHeader(const RunInfo& run, std::ostream& out) {
  out << run.program << " - IMU-based azimuth transfer\n"
      << "run:      " << run.utc_time << "\n"
      << "command:  " << run.command_line << "\n"
      << "campaign: " << run.campaign_path << "\n"
      << "input files (size, SHA-256):\n";
  for (const FileDigest& d : run.inputs) {
    out << "  " << d.path << "  " << d.size_bytes << " bytes  " << d.sha256
        << "\n";
  }
  out << "\n";
}

nlohmann::json RunInfoToJson(const RunInfo& run) {
  nlohmann::json inputs = nlohmann::json::array();
  for (const FileDigest& d : run.inputs) {
    inputs.push_back(
        {{"path", d.path}, {"size_bytes", d.size_bytes}, {"sha256", d.sha256}});
  }
  return {{"program", run.program},
          {"utc_time", run.utc_time},
          {"command_line", run.command_line},
          {"campaign", run.campaign_path},
          {"inputs", inputs}};
}

const char* ProcessStatusCode(const ProcessResult& r) {
  if (!r.AllSetsOk()) return "failed";
  if (r.ModelRejected()) return "model_rejected";
  for (const Finding& f : r.AllFindings()) {
    if (f.severity == FindingSeverity::kWarning) return "warnings";
  }
  return "ok";
}

void WriteProcessStatus(const ProcessResult& r, std::ostream& out) {
  const std::vector<Finding> findings = r.AllFindings();
  const std::string code = ProcessStatusCode(r);
  if (code == "failed") {
    out << "status: FAILED: " << r.failed_sets.size()
        << " set(s) could not be processed (" << Join(r.failed_sets, ", ")
        << "); see below\n";
  } else if (code == "model_rejected") {
    out << "status: MODEL REJECTED - results written, model rejected (exit "
           "status 3); do not use these results before the cause below is "
           "found\n";
  } else if (code == "warnings") {
    out << "status: model tests passed, with warnings\n";
  } else {
    out << "status: model tests passed\n";
  }
  // Rejections first, then warnings, then notes; within a severity the
  // direct causes (stop rules, lost stations, inconsistent readings) before
  // their consequences (w-tests left, groups), so that the first line
  // names the worst set, station and rest (docs/model-tests.md).
  std::vector<Finding> ordered = findings;
  std::stable_sort(ordered.begin(), ordered.end(),
                   [](const Finding& a, const Finding& b) {
                     auto rank = [](const Finding& f) {
                       static const char* kOrder[] = {
                           "snooping_stop", "station_lost", "transfer_stop",
                           "occupation_spread", "loop_misclosure", "w_test"};
                       for (int i = 0; i < 6; ++i)
                         if (f.check == kOrder[i]) return i;
                       return 6;
                     };
                     return rank(a) < rank(b);
                   });
  for (FindingSeverity sev :
       {FindingSeverity::kModelRejected, FindingSeverity::kWarning,
        FindingSeverity::kNote}) {
    for (const Finding& f : ordered) {
      if (f.severity != sev) continue;
      out << "  " << FindingSeverityName(f.severity) << ": ";
      std::vector<std::string> ctx;
      if (!f.set.empty()) ctx.push_back("set " + f.set);
      if (!f.station.empty()) ctx.push_back("station " + f.station);
      if (!f.where.empty()) ctx.push_back(f.where);
      if (!ctx.empty()) out << "[" << Join(ctx, ", ") << "] ";
      out << f.message << "\n";
    }
  }
}

nlohmann::json FindingsToJson(const std::vector<Finding>& findings) {
  nlohmann::json a = nlohmann::json::array();
  for (const Finding& f : findings) {
    a.push_back({{"severity", FindingSeverityName(f.severity)},
                 {"check", f.check},
                 {"set", f.set},
                 {"station", f.station},
                 {"where", f.where},
                 {"message", f.message}});
  }
  return a;
}

namespace {

// The processing of one set: samples, static periods with their readings,
// alignment, transfers and loops.
void WriteSetDetails(const ProcessResult& r, const SetResult& s,
                     const AngleFormat& u, std::ostream& out) {
  const char* L = u.large_fmt;
  const std::string lu = std::string(" ") + u.large_unit;
  const std::string su = std::string(" ") + u.small_unit;
  out << "\nset " << s.name << ": ";
  if (!s.ok) {
    out << "FAILED\n  " << s.error << "\n";
    return;
  }
  out << s.samples << " samples at " << StrPrintf("%.3f", s.rate_hz) << " Hz";
  if (s.preprocess.outliers > 0 || !s.preprocess.filter.empty()) {
    out << "; " << s.preprocess.outliers << " outliers replaced";
    if (!s.preprocess.filter.empty()) out << "; " << s.preprocess.filter;
  }
  out << "\n  static periods (mean rate case x y z deg/h; mean specific "
         "force m/s^2):\n";
  for (std::size_t p = 0; p < s.static_periods.size(); ++p) {
    const StaticPeriodReport& sp = s.static_periods[p];
    const Eigen::Vector3d w = sp.mean_omega_ib_c_rad_s / DegPerHToRadPerS(1.0);
    out << "    " << p + 1 << "  [" << StrPrintf("%.2f", sp.t0_s) << ", "
        << StrPrintf("%.2f", sp.t1_s) << "] s  rate "
        << StrPrintf("%8.3f", w.x()) << " " << StrPrintf("%8.3f", w.y()) << " "
        << StrPrintf("%8.3f", w.z()) << "  f "
        << StrPrintf("%.5f", sp.mean_f_ib_c_m_s2.x()) << " "
        << StrPrintf("%.5f", sp.mean_f_ib_c_m_s2.y()) << " "
        << StrPrintf("%.5f", sp.mean_f_ib_c_m_s2.z());
    if (sp.readings > 0) {
      out << "  " << sp.readings << " readings (" << Join(sp.stations, ", ")
          << ")";
    }
    out << "\n";
  }
  const AlignmentReport& a = s.alignment;
  out << "  alignment on period " << a.period + 1 << " ("
      << StrPrintf("%.1f", a.duration_s) << " s): gyro bias case "
      << StrPrintf("%.4f", a.gyro_bias_c_rad_s.x() / DegPerHToRadPerS(1.0))
      << " "
      << StrPrintf("%.4f", a.gyro_bias_c_rad_s.y() / DegPerHToRadPerS(1.0))
      << " "
      << StrPrintf("%.4f", a.gyro_bias_c_rad_s.z() / DegPerHToRadPerS(1.0))
      << " deg/h";
  if (r.method == Method::kEuler1d) {
    out << " (z only, earth rotation included)\n";
  } else {
    out << "\n    roll " << StrPrintf("%.4f", RadToDeg(a.roll_rad))
        << " deg, pitch " << StrPrintf("%.4f", RadToDeg(a.pitch_rad))
        << " deg, heading " << StrPrintf(L, u.Large(a.heading_rad)) << lu
        << " from " << a.heading_source << "\n";
  }
  out << "  transfers:\n";
  for (const TransferResult& t : s.transfers) {
    out << "    " << t.from << " -> " << t.to << "  ["
        << StrPrintf("%.2f", t.t_from_s) << " -> "
        << StrPrintf("%.2f", t.t_to_s) << " s]  heading change "
        << StrPrintf(L, u.Large(t.heading_change_rad)) << lu << "  offset "
        << StrPrintf(L, u.Large(t.orientation_offset_rad)) << lu << "  sigma "
        << StrPrintf("%.2f", u.Small(t.sigma_rad)) << su;
    if (t.w_tested) {
      out << "  w " << StrPrintf("%+.2f", t.w)
          << (t.flagged ? "  FLAGGED" : "");
    } else if (r.method != Method::kBatch) {
      out << "  w untestable";
    }
    out << "\n";
  }
  for (const LoopMisclosure& l : s.loops) {
    out << "  loop " << Join(l.stations, " -> ") << ": misclosure "
        << StrPrintf("%.2f", u.Small(l.misclosure_rad)) << su << " (sigma "
        << StrPrintf("%.2f", u.Small(l.sigma_rad)) << ")";
    out << "  w " << StrPrintf("%+.2f", l.w) << (l.flagged ? "  FLAGGED" : "");
    out << "\n";
  }
}

// The station orientations with their sigma, and the datum they refer to.
void WriteStations(const ProcessResult& r, const AngleFormat& u,
                   std::ostream& out) {
  const std::string lu = std::string(" ") + u.large_unit;
  const std::string su = std::string(" ") + u.small_unit;
  std::vector<std::string> datum;
  for (const StationResult& st : r.stations) {
    if (st.known) datum.push_back(st.name);
  }
  out << (r.batch ? "\nstations (joint adjustment of all sets"
                  : "\nstations (joint combination of all transfers");
  out << "; orientation = azimuth of the Hz zero; datum "
      << (datum.empty() ? std::string("(none)") : Join(datum, ", ")) << "):\n";
  if (!r.frame.empty()) out << "  frame: " << r.frame << "\n";
  for (const StationResult& st : r.stations) {
    out << "  " << st.name << ": ";
    if (!st.determined) {
      out << "not determined (no transfer connects it to a known station)\n";
      continue;
    }
    out << StrPrintf(u.large_fmt, u.Large(st.orientation_rad)) << lu;
    if (st.known && st.sigma_rad == 0.0) {
      out << " (fixed datum)\n";
      continue;
    }
    out << " +- " << StrPrintf("%.2f", u.Small(st.sigma_rad)) << su;
    if (r.sigma_scale != 1.0) {
      out << " a priori, +- "
          << StrPrintf("%.2f", u.Small(st.sigma_rad * r.sigma_scale)) << su
          << " rescaled (s0 = " << StrPrintf("%.3f", r.sigma_scale) << ")";
    } else if (st.sigma_rescaled_rad > 0.0) {
      out << " a priori, +- "
          << StrPrintf("%.2f", u.Small(st.sigma_rescaled_rad)) << su
          << " rescaled (per residual group)";
    }
    out << (st.known ? " (known, adjusted)" : "") << "\n";
  }
}

// The transfers per direction, the loops, and every transfer the w-tests
// flagged.
void WriteTransferSummary(const ProcessResult& r, const AngleFormat& u,
                          std::ostream& out) {
  const std::string lu = std::string(" ") + u.large_unit;
  const std::string su = std::string(" ") + u.small_unit;
  out << "\ntransfers per direction (orientation offset):\n";
  for (const DirectionSummary& d : r.summary) {
    out << "  " << d.from << " -> " << d.to << ": n " << d.count << ", mean "
        << StrPrintf(u.large_fmt, u.Large(d.mean_rad)) << lu << ", SD "
        << StrPrintf("%.2f", u.Small(d.sd_rad)) << su << "\n";
  }
  if (!r.loops.empty()) {
    // The statistics of the loops plot (estimator/report/plot_data.h), over all.
    std::vector<const LoopMisclosure*> loops;
    for (const LoopMisclosure& l : r.loops) loops.push_back(&l);
    const MisclosureStats st = ComputeMisclosureStats(loops);
    out << "  closed loops: n " << r.loops.size() << ", mean misclosure "
        << StrPrintf("%.2f", u.Small(st.mean_rad)) << su;
    if (r.loops.size() > 1) {
      out << ", SD " << StrPrintf("%.2f", u.Small(st.sd_rad)) << su;
    }
    out << "\n";
  }
  for (const SetResult& s : r.sets) {
    for (const TransferResult& t : s.transfers) {
      if (!t.flagged) continue;
      out << "  FLAGGED: set " << s.name << " " << t.from << " -> " << t.to
          << " [" << StrPrintf("%.2f", t.t_from_s) << " -> "
          << StrPrintf("%.2f", t.t_to_s) << " s], w " << StrPrintf("%+.2f", t.w)
          << "\n";
    }
  }
}

}  // namespace

void WriteProcessReport(const ProcessResult& r, std::ostream& out,
                        ReportUnits units) {
  const AngleFormat u(units);
  out << "azimuth transfer, method " << MethodName(r.method) << "\n";
  WriteProcessStatus(r, out);
  out << "\n== summary ==\n";
  WriteStations(r, u, out);
  WriteTransferSummary(r, u, out);
  if (r.batch) WriteBatchTests(*r.batch, u, out);
  if (!r.failed_sets.empty()) {
    out << "\nFAILED sets: " << Join(r.failed_sets, ", ") << "\n";
  }
  out << "\n== details per set ==\n";
  for (const SetResult& s : r.sets) WriteSetDetails(r, s, u, out);
  if (r.batch) WriteBatchDetails(*r.batch, u, out);
  out << "\nsettings:\n";
  for (const auto& kv : r.settings) {
    out << "  " << kv.first << ": " << kv.second << "\n";
  }
}

namespace {

nlohmann::json StationsToJson(const ProcessResult& r) {
  nlohmann::json stations = nlohmann::json::object();
  for (const StationResult& s : r.stations) {
    nlohmann::json st;
    st["known"] = s.known;
    st["determined"] = s.determined;
    if (s.determined) {
      st["orientation_gon"] = RadToGon(s.orientation_rad);
      st["sigma_mgon"] = RadToMgon(s.sigma_rad);
      st["sigma_rescaled_mgon"] =
          RadToMgon(RescaledSigmaRad(r, s.sigma_rad, s.sigma_rescaled_rad));
    } else {
      st["orientation_gon"] = nullptr;
      st["sigma_mgon"] = nullptr;
    }
    stations[s.name] = st;
  }
  return stations;
}

nlohmann::json TransfersToJson(const ProcessResult& r) {
  using nlohmann::json;
  json transfers = json::array();
  for (const TransferResult& t : r.transfers) {
    transfers.push_back({{"set", t.set},
                         {"from", t.from},
                         {"to", t.to},
                         {"orientation_offset_gon",
                          RadToGon(t.orientation_offset_rad)},
                         {"sigma_mgon", RadToMgon(t.sigma_rad)},
                         {"sigma_rescaled_mgon",
                          RadToMgon(RescaledSigmaRad(r, t.sigma_rad,
                                                     t.sigma_rescaled_rad))},
                         {"w", t.w_tested ? json(t.w) : json()},
                         {"flagged", t.flagged},
                         {"heading_change_gon", RadToGon(t.heading_change_rad)},
                         {"t_from_s", t.t_from_s},
                         {"t_to_s", t.t_to_s},
                         {"readings_from", t.readings_from},
                         {"readings_to", t.readings_to},
                         {"from_period", t.from_period + 1},
                         {"to_period", t.to_period + 1}});
  }
  return transfers;
}

// One set: its samples, rests and (when processed) alignment.
nlohmann::json SetToJson(const ProcessResult& r, const SetResult& s) {
  using nlohmann::json;
  const double deg_h = DegPerHToRadPerS(1.0);
  json js;
  js["name"] = s.name;
  js["ok"] = s.ok;
  if (!s.ok) js["error"] = s.error;
  js["samples"] = s.samples;
  js["rate_hz"] = s.rate_hz;
  js["outliers"] = s.preprocess.outliers;
  if (!s.preprocess.filter.empty()) js["filter"] = s.preprocess.filter;
  json periods = json::array();
  for (const StaticPeriodReport& p : s.static_periods) {
    periods.push_back(
        {{"t0_s", p.t0_s},
         {"t1_s", p.t1_s},
         {"samples", p.samples},
         {"mean_rate_c_deg_per_h", Vec(p.mean_omega_ib_c_rad_s, 1.0 / deg_h)},
         {"mean_specific_force_c_m_s2", Vec(p.mean_f_ib_c_m_s2, 1.0)},
         {"readings", p.readings},
         {"stations", p.stations}});
  }
  js["static_periods"] = periods;
  if (s.ok) {
    json a;
    a["period"] = s.alignment.period + 1;
    a["duration_s"] = s.alignment.duration_s;
    a["gyro_bias_c_deg_per_h"] = Vec(s.alignment.gyro_bias_c_rad_s, 1.0 / deg_h);
    if (r.method != Method::kEuler1d) {
      a["roll_deg"] = RadToDeg(s.alignment.roll_rad);
      a["pitch_deg"] = RadToDeg(s.alignment.pitch_rad);
      a["heading_gon"] = RadToGon(s.alignment.heading_rad);
      a["heading_source"] = s.alignment.heading_source;
    }
    js["alignment"] = a;
  }
  return js;
}

}  // namespace

nlohmann::json ProcessResultToJson(const ProcessResult& r) {
  using nlohmann::json;
  json j;
  j["method"] = MethodName(r.method);
  {
    const std::string code = ProcessStatusCode(r);
    j["status"] = {{"code", code},
                   {"model_rejected", code == "model_rejected"},
                   {"exit_status", code == "failed"           ? 1
                                   : code == "model_rejected" ? 3
                                                              : 0},
                   {"findings", FindingsToJson(r.AllFindings())},
                   {"sigma_scale", r.sigma_scale}};
  }
  j["stations"] = StationsToJson(r);
  j["transfers"] = TransfersToJson(r);
  json loops = json::array();
  for (const LoopMisclosure& l : r.loops) {
    loops.push_back({{"set", l.set},
                     {"stations", l.stations},
                     {"misclosure_mgon", RadToMgon(l.misclosure_rad)},
                     {"sigma_mgon", RadToMgon(l.sigma_rad)},
                     {"w", l.w},
                     {"flagged", l.flagged}});
  }
  j["loops"] = loops;
  json summary = json::array();
  for (const DirectionSummary& d : r.summary) {
    summary.push_back({{"from", d.from},
                       {"to", d.to},
                       {"count", d.count},
                       {"mean_gon", RadToGon(d.mean_rad)},
                       {"sd_mgon", RadToMgon(d.sd_rad)}});
  }
  j["summary"] = summary;
  json sets = json::array();
  for (const SetResult& s : r.sets) sets.push_back(SetToJson(r, s));
  j["sets"] = sets;
  j["failed_sets"] = r.failed_sets;
  json settings = json::object();
  for (const auto& kv : r.settings) settings[kv.first] = kv.second;
  j["settings"] = settings;
  if (r.batch) {
    // docs/results.md batch keys: variance_factor, global_test, outliers, covariance
    // (and diagnostics), from the joint adjustment.
    const json extras = batch::BatchExtrasToJson(*r.batch);
    for (auto it = extras.begin(); it != extras.end(); ++it) j[it.key()] = it.value();
  }
  return j;
}

}  // namespace azt
