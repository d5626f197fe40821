#include "estimator/campaign_processing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "estimator/batch/problem.h"
#include "estimator/plausibility.h"
#include "estimator/report/batch_report.h"
#include "estimator/rest_check.h"
#include "io/campaign.h"
#include "io/errors.h"
#include "io/file_kind.h"
#include "io/kvh_binary.h"
#include "io/kvh_csv.h"
#include "io/parallel.h"
#include "io/text_format.h"
#include "models/angle.h"

namespace azt {
namespace {

std::string ListPeriods(const std::vector<StaticPeriod>& p) {
  std::string s;
  for (std::size_t i = 0; i < p.size() && i < 8; ++i) {
    if (i > 0) s += ", ";
    s += "[" + StrPrintf("%.2f", p[i].t0_s) + ", " +
         StrPrintf("%.2f", p[i].t1_s) + "]";
  }
  if (p.size() > 8) s += ", ...";
  if (s.empty()) return "none";
  // Absolute (Unix) times also as UTC, to compare with the field book.
  const std::string utc0 = UtcTimeText(p.front().t0_s);
  if (!utc0.empty()) {
    s += " s = " + utc0 + " .. " + UtcTimeText(p.back().t1_s);
  }
  return s;
}

// " (2026-12-15 20:50:12.0 UTC)" for an absolute time, else "".
std::string Utc(double t_s) {
  const std::string u = UtcTimeText(t_s);
  return u.empty() ? u : " (" + u + ")";
}

// Readings that all miss the rests by about one offset: the
// tps_time_offset_s change d that puts the most of them at rest. Candidates:
// whole hours (a forgotten time zone or daylight saving time, -14 .. +14 h),
// UTC midnight of the log's day plus whole hours (a GSI time of day against
// an IMU log in Unix time), and every shift that moves one reading to the
// middle of one static period (any other constant). Among the best, whole
// hours are preferred, then the smallest |d|. Returns false unless the best
// places every reading at rest and more than d = 0 does.
bool ProposeTimeOffset(const std::vector<double>& times_s,
                       const std::vector<StaticPeriod>& periods,
                       double log_start_s, double* d_s, int* placed) {
  auto count = [&](double d) {
    int n = 0;
    for (double t : times_s) {
      for (const StaticPeriod& p : periods) {
        if (t + d >= p.t0_s && t + d <= p.t1_s) {
          ++n;
          break;
        }
      }
    }
    return n;
  };
  std::vector<std::pair<double, bool>> candidates;  // d, whole hours
  for (int k = -14; k <= 14; ++k) candidates.push_back({k * 3600.0, true});
  if (log_start_s > 1e8) {
    const double midnight_s = std::floor(log_start_s / 86400.0) * 86400.0;
    for (int k = -14; k <= 14; ++k)
      candidates.push_back({midnight_s + k * 3600.0, true});
  }
  for (double t : times_s)
    for (const StaticPeriod& p : periods)
      candidates.push_back({std::round(0.5 * (p.t0_s + p.t1_s) - t), false});
  const int now = count(0.0);
  int best = -1;
  double best_d = 0.0;
  bool best_hours = false;
  for (const auto& [d, hours] : candidates) {
    const int n = count(d);
    const bool better =
        n > best || (n == best && hours && !best_hours) ||
        (n == best && hours == best_hours && std::fabs(d) < std::fabs(best_d));
    if (better) {
      best = n;
      best_d = d;
      best_hours = hours;
    }
  }
  *d_s = best_d;
  *placed = best;
  return best == static_cast<int>(times_s.size()) && best > now;
}

// Static periods with the excluded log spans cut out; pieces shorter than
// min_static_s (the motion detection's minimum rest) are dropped.
std::vector<StaticPeriod> CutSpans(const std::vector<StaticPeriod>& periods,
                                   const std::vector<ImuSample>& samples,
                                   const std::vector<const Exclusion*>& spans,
                                   double min_static_s) {
  std::vector<StaticPeriod> out = periods;
  for (const Exclusion* x : spans) {
    std::vector<StaticPeriod> next;
    for (const StaticPeriod& p : out) {
      if (x->t1_s < p.t0_s || x->t0_s > p.t1_s) {
        next.push_back(p);
        continue;
      }
      // The span [t0, t1] is closed: the piece before it ends at the last
      // sample before t0, the piece after it starts at the first after t1.
      auto first_at_or_after = [&](double t) {
        return static_cast<std::size_t>(
            std::lower_bound(samples.begin(), samples.end(), t,
                             [](const ImuSample& a, double v) {
                               return a.time_s < v;
                             }) -
            samples.begin());
      };
      auto first_after = [&](double t) {
        return static_cast<std::size_t>(
            std::upper_bound(samples.begin(), samples.end(), t,
                             [](double v, const ImuSample& a) {
                               return v < a.time_s;
                             }) -
            samples.begin());
      };
      StaticPeriod pieces[2] = {p, p};
      pieces[0].end = std::min(p.end, first_at_or_after(x->t0_s));
      pieces[1].begin = std::max(p.begin, first_after(x->t1_s));
      for (StaticPeriod q : pieces) {
        if (q.end <= q.begin) continue;
        q.t0_s = samples[q.begin].time_s;
        q.t1_s = samples[q.end - 1].time_s;
        if (!(q.t1_s - q.t0_s >= min_static_s)) continue;
        next.push_back(q);
      }
    }
    out = std::move(next);
  }
  return out;
}

ImuLog ReadLog(const std::string& path, const ImuReadOptions& options) {
  const FileKind kind = DetectFileKind(path);
  switch (kind) {
    case FileKind::kKvhCsv:
      return ReadKvhCsv(path, options);
    case FileKind::kKvhBinaryA:
    case FileKind::kKvhBinaryB:
      return ReadKvhBinary(path, options);
    default:
      throw InputError(path, 0,
                       std::string("expected a KVH 1750 log (CSV or binary), "
                                   "found ") +
                           FileKindName(kind));
  }
}

// Hand-given rests are tested like detected ones (estimator/
// motion_detection.h, stage 3): a span at either end that still moves is a
// warning naming the set and the span.
void AddManualRestFindings(const SetData& d,
                           const MotionDetectionOptions& motion,
                           LoadedSet* out) {
  for (std::size_t i = 0; i < d.static_periods.size(); ++i) {
    const StaticPeriod& p = d.static_periods[i];
    const SettleCheck check = CheckSettled(d.samples, d.rate_hz, p, motion);
    if (!check.moves) continue;
    Finding f;
    f.severity = FindingSeverity::kWarning;
    f.check = "static_interval_moves";
    f.set = d.name;
    std::string spans;
    if (!check.settled) {
      spans = "[" + StrPrintf("%.2f", p.t0_s) + ", " +
              StrPrintf("%.2f", p.t1_s) + "]";
      f.message = "the hand-given static interval " + spans +
                  " s never settles into the IMU noise: the platform turns "
                  "or accelerates throughout";
    } else {
      if (check.period.t0_s > p.t0_s) {
        spans += "[" + StrPrintf("%.2f", p.t0_s) + ", " +
                 StrPrintf("%.2f", check.period.t0_s) + "]";
      }
      if (check.period.t1_s < p.t1_s) {
        if (!spans.empty()) spans += " and ";
        spans += "[" + StrPrintf("%.2f", check.period.t1_s) + ", " +
                 StrPrintf("%.2f", p.t1_s) + "]";
      }
      f.message = "the hand-given static interval [" +
                  StrPrintf("%.2f", p.t0_s) + ", " + StrPrintf("%.2f", p.t1_s) +
                  "] s still moves in " + spans +
                  " s (rate or specific force differ from the rest's mean "
                  "beyond the IMU noise; the platform settles after the "
                  "ride); the rest is modelled as one attitude, so this "
                  "motion goes into the transfer: start the interval at " +
                  StrPrintf("%.2f", check.period.t0_s) + " s and end it at " +
                  StrPrintf("%.2f", check.period.t1_s) + " s, or use 'auto'";
    }
    f.where = "t = " + spans + " s (" + d.imu_file + ")";
    out->findings.push_back(std::move(f));
  }
}

// A reading outside every detected rest but in the steady run a rest was
// cut from (the platform still settles there, docs/rests.md; or a piece
// of that run split off by a false alarm of the change test) is tied to
// that rest; the batch ties it to the attitude at its own epoch (knot
// chain). A note says so.
void TieToSettlingRest(const SetData& d,
                       const std::vector<StaticPeriod>& steady,
                       AcObservation* a, LoadedSet* out) {
  if (steady.size() != d.static_periods.size()) return;
  for (std::size_t q = 0; q < steady.size(); ++q) {
    if (a->time_s < steady[q].t0_s || a->time_s > steady[q].t1_s) continue;
    a->period = static_cast<int>(q);
    const StaticPeriod& p = d.static_periods[q];
    Finding f;
    f.severity = FindingSeverity::kNote;
    f.check = "reading_in_settle";
    f.set = d.name;
    f.where = a->source_file + ":" + std::to_string(a->source_line);
    f.message = "reading of station " + a->station +
                " at t = " + StrPrintf("%.2f", a->time_s) +
                " s lies in the settle " +
                (a->time_s < p.t0_s ? "before" : "after") + " rest " +
                std::to_string(q + 1) + " [" + StrPrintf("%.2f", p.t0_s) +
                ", " + StrPrintf("%.2f", p.t1_s) +
                "] s (left out of the rest by the detection: the platform may "
                "still turn there): tied to the attitude "
                "at its own epoch (batch knot chain, docs/rests.md)";
    out->findings.push_back(std::move(f));
    return;
  }
}

// The set's IMU log read, checked (samples, rate) and preprocessed into
// out->data; the reader's warnings become notes and findings.
void ReadSetLog(const Campaign& c, const SetSpec& spec,
                const ProcessOptions& options, LoadedSet* out) {
  SetData& d = out->data;
  ImuLog log = ReadLog(spec.imu_path, c.ImuOptions());
  if (log.samples.size() < 2) {
    throw InputError(spec.imu_path, 0, "the IMU log holds fewer than 2 samples");
  }
  d.rate_hz = log.measured_rate_hz;
  if (!(d.rate_hz > 0.0)) {
    throw InputError(spec.imu_path, 0,
                     "no sample rate: give imu.rate_hz in the campaign");
  }
  if (!log.rate_warning.empty()) out->notes.push_back(log.rate_warning);
  if (!log.truncation_warning.empty()) {
    Finding f;
    f.severity = FindingSeverity::kWarning;
    f.check = "truncated_row";
    f.set = spec.name;
    f.where = log.truncation_warning.substr(
        0, log.truncation_warning.find(": "));
    f.message = log.truncation_warning.substr(f.where.size() + 2) +
                "; check that the log's end is where the set ended";
    out->findings.push_back(f);
  }
  if (log.sequence_gaps > 0) {
    out->notes.push_back(std::to_string(log.sequence_gaps) +
                         " sequence gap(s), " +
                         std::to_string(log.missing_samples) +
                         " missing samples (integrated across)");
  }
  if (log.bad_status_samples > 0) {
    out->notes.push_back(std::to_string(log.bad_status_samples) +
                         " samples with a status other than 0x77");
  }
  d.samples = std::move(log.samples);
  out->preprocess = Preprocess(options.preprocess, d.rate_hz, &d.samples);
}

// Static periods: the set's intervals, else the campaign's default
// (intervals or auto), tested against the campaign imu's noise. Detected
// rests also give the steady runs they were cut from (*steady: a reading
// in the settle before a rest is tied to it, at its own epoch: knot chain).
void FindSetRests(const Campaign& c, const SetSpec& spec,
                  const ProcessOptions& options, LoadedSet* out,
                  std::vector<StaticPeriod>* steady) {
  SetData& d = out->data;
  const MotionDetectionOptions motion =
      MotionOptionsForImu(options.motion, c.imu);
  const std::vector<StaticInterval>* manual = nullptr;
  if (spec.static_intervals) {
    manual = &*spec.static_intervals;
  } else if (!spec.static_intervals_auto &&
             !c.processing.static_intervals_auto) {
    manual = &c.processing.static_intervals;
  }
  if (manual != nullptr) {
    std::vector<std::array<double, 2>> iv;
    for (const StaticInterval& s : *manual) iv.push_back({s.t0_s, s.t1_s});
    std::string error;
    if (!StaticPeriodsFromIntervals(d.samples, iv, &d.static_periods, &error)) {
      throw InputError(c.path, spec.yaml_line, "set " + spec.name + ": " + error);
    }
    out->notes.push_back("static periods from the campaign's intervals");
    AddManualRestFindings(d, motion, out);
  } else {
    d.static_periods = DetectStaticPeriods(d.samples, d.rate_hz, motion, steady);
  }
}

// The campaign's exclusions of one set, by kind; dropped_by counts the
// readings each exclusion (index into Campaign::exclusions) removed.
struct SetExclusions {
  std::vector<const Exclusion*> spans, stations, readings;
  std::vector<int> dropped_by;

  SetExclusions(const Campaign& c, const std::string& set)
      : dropped_by(c.exclusions.size(), 0) {
    for (const Exclusion& x : c.exclusions) {
      if (x.set != set) continue;
      if (x.kind == ExclusionKind::kImuSpan) spans.push_back(&x);
      if (x.kind == ExclusionKind::kStation) stations.push_back(&x);
      if (x.kind == ExclusionKind::kReading) readings.push_back(&x);
    }
  }
  // The exclusion that drops a reading (the last that applies), or null.
  const Exclusion* Excluding(const std::string& station, const TpsReading& r,
                             double t_imu_s) const {
    const Exclusion* excluded_by = nullptr;
    for (const Exclusion* x : stations)
      if (x->station == station) excluded_by = x;
    for (const Exclusion* x : readings)
      if (x->file == r.source_file && x->line == r.source_line)
        excluded_by = x;
    for (const Exclusion* x : spans)
      if (t_imu_s >= x->t0_s && t_imu_s <= x->t1_s) excluded_by = x;
    return excluded_by;
  }
};

[[noreturn]] void ThrowNoRest(const Campaign& c, const SetSpec& spec,
                              const SetData& d) {
  const std::string cause = NoRestCause(
      PlausibilityContext{c.site(), c.imu, MgonToRad(c.ac_sigma_mgon)}, d);
  if (!cause.empty()) {
    throw InputError(spec.imu_path, 0,
                     "set " + spec.name + ": no static period found: " + cause);
  }
  throw InputError(spec.imu_path, 0,
                   "set " + spec.name +
                       ": no static period found in the IMU log (give "
                       "static_intervals or check the motion-detection "
                       "thresholds)");
}

// One TPS reading as an observation of the set, tied to the static period
// the file assigns (GSI `periods`) or that holds its epoch, else to the
// steady run of a detected rest. False: it lies outside every rest.
bool TieReading(const SetSpec& spec, const TpsFileSpec& f, const TpsReading& r,
                const std::vector<StaticPeriod>& steady, LoadedSet* out,
                AcObservation* a) {
  const SetData& d = out->data;
  a->station = r.station.empty() ? f.station : r.station;
  a->time_s = r.time_s + spec.tps_time_offset_s;
  a->hz_rad = r.hz_rad;
  a->v_rad = r.v_rad;
  a->face = r.face;
  a->source_file = r.source_file.empty() ? f.path : r.source_file;
  a->source_line = r.source_line;
  if (r.period > 0) {
    if (r.period > static_cast<int>(d.static_periods.size())) {
      throw InputError(a->source_file, a->source_line,
                       "reading assigned to static period " +
                           std::to_string(r.period) + ", but set " +
                           spec.name + " has " +
                           std::to_string(d.static_periods.size()) +
                           " static period(s): " +
                           ListPeriods(d.static_periods));
    }
    a->period = r.period - 1;
    if (!std::isfinite(a->time_s)) {
      const StaticPeriod& p = d.static_periods[a->period];
      a->time_s = 0.5 * (p.t0_s + p.t1_s);
    }
    return true;
  }
  if (!std::isfinite(a->time_s)) {
    throw InputError(a->source_file, a->source_line,
                     "reading without a time and without a period "
                     "(give 'periods' for this GSI file)");
  }
  for (std::size_t q = 0; q < d.static_periods.size(); ++q) {
    if (a->time_s >= d.static_periods[q].t0_s &&
        a->time_s <= d.static_periods[q].t1_s) {
      a->period = static_cast<int>(q);
      break;
    }
  }
  if (a->period < 0) TieToSettlingRest(d, steady, a, out);
  return a->period >= 0;
}

// Readings outside every rest: the first one's file:line, and whether all
// readings would fall at rest with another tps_time_offset_s.
[[noreturn]] void ThrowOutsideReadings(const SetSpec& spec, const SetData& d,
                                       const std::vector<AcObservation>& outside) {
  const AcObservation& a = outside.front();
  const std::string offset_text =
      spec.tps_time_offset_s != 0.0
          ? "tps_time_offset_s " + StrPrintf("%.3f", spec.tps_time_offset_s) +
                " s applied"
          : std::string("no tps_time_offset_s set");
  std::string message =
      "reading of station " + a.station +
      " at t = " + StrPrintf("%.3f", a.time_s) + " s" + Utc(a.time_s) + " (" +
      offset_text + ") lies outside every static period of set " + spec.name +
      " (" + ListPeriods(d.static_periods) + " s); expected a time at rest";
  std::vector<double> times_s;
  for (const AcObservation& o : d.ac) times_s.push_back(o.time_s);
  for (const AcObservation& o : outside) times_s.push_back(o.time_s);
  double shift_s = 0.0;
  int placed = 0;
  if (ProposeTimeOffset(times_s, d.static_periods, d.samples.front().time_s,
                        &shift_s, &placed)) {
    message += "; " + std::to_string(outside.size()) + " of the set's " +
               std::to_string(times_s.size()) +
               " readings miss the rests, and all of them fall at rest "
               "with tps_time_offset_s: " +
               StrPrintf("%.1f", spec.tps_time_offset_s + shift_s) +
               " (IMU time = TPS time + tps_time_offset_s; were the "
               "clocks synchronised, is a time zone forgotten?)";
  } else if (outside.size() > 1) {
    message += " (" + std::to_string(outside.size()) + " readings of set " +
               spec.name + " are outside)";
  }
  throw InputError(a.source_file, a.source_line, message);
}

// One kNote a campaign exclusion of this set, with the user's reason and
// the readings it dropped.
void AddExclusionNotes(const Campaign& c, const SetSpec& spec,
                       const std::vector<int>& dropped_by, LoadedSet* out) {
  for (std::size_t k = 0; k < c.exclusions.size(); ++k) {
    const Exclusion& x = c.exclusions[k];
    if (x.set != spec.name) continue;
    Finding f;
    f.severity = FindingSeverity::kNote;
    f.check = "excluded";
    f.set = spec.name;
    f.station = x.station;
    f.where = x.kind == ExclusionKind::kReading
                  ? x.file_as_written + ":" + std::to_string(x.line)
                  : x.Describe();
    f.message = "excluded by the campaign (" + x.Describe() + "): " +
                x.reason;
    if (x.kind == ExclusionKind::kStation || x.kind == ExclusionKind::kImuSpan) {
      f.message += "; " + std::to_string(dropped_by[k]) + " reading(s) dropped";
    }
    out->findings.push_back(f);
  }
}

// Reads one set; throws InputError.
void LoadSet(const Campaign& c, const SetSpec& spec,
             const ProcessOptions& options, LoadedSet* out) {
  SetData& d = out->data;
  d.name = spec.name;
  d.imu_file = spec.imu_path;
  ReadSetLog(c, spec, options, out);
  std::vector<StaticPeriod> steady;
  FindSetRests(c, spec, options, out, &steady);
  SetExclusions excl(c, spec.name);
  if (!excl.spans.empty()) {
    d.static_periods = CutSpans(d.static_periods, d.samples, excl.spans,
                                options.motion.min_static_s);
    steady.clear();
  }
  if (d.static_periods.empty()) ThrowNoRest(c, spec, d);
  // Readings, tied to their static periods. Those outside every period are
  // collected first, so that the message can say whether all of them miss
  // by one offset.
  std::vector<AcObservation> outside;
  for (const TpsFileSpec& f : spec.tps) {
    for (const TpsReading& r : f.readings) {
      const std::string station = r.station.empty() ? f.station : r.station;
      const double t_imu_s = r.time_s + spec.tps_time_offset_s;
      if (const Exclusion* x = excl.Excluding(station, r, t_imu_s)) {
        ++excl.dropped_by[static_cast<std::size_t>(x - c.exclusions.data())];
        continue;
      }
      AcObservation a;
      if (TieReading(spec, f, r, steady, out, &a)) {
        d.ac.push_back(a);
      } else {
        outside.push_back(a);
      }
    }
  }
  if (!outside.empty()) ThrowOutsideReadings(spec, d, outside);
  AddExclusionNotes(c, spec, excl.dropped_by, out);
  std::stable_sort(d.ac.begin(), d.ac.end(),
                   [](const AcObservation& x, const AcObservation& y) {
                     return x.time_s < y.time_s;
                   });
  // Plausibility of the inputs (estimator/plausibility.h): the gyro and
  // accelerometers at rest, the readings of every rest. Throws for the
  // mistakes no estimate survives; the milder ones become findings.
  for (Finding& f : CheckSetPlausibility(
           PlausibilityContext{c.site(), c.imu, MgonToRad(c.ac_sigma_mgon)},
           d)) {
    out->findings.push_back(std::move(f));
  }
  out->ok = true;
}

// The precedence rules of the header: which of the calibration file's
// parameters are used, as what.
void ApplyCalibration(const Campaign& c, LoadedCampaign* out) {
  const CalibrationFile& f = *out->calibration;
  CampaignData& d = out->data;
  std::string src = f.path;
  if (!f.date_utc.empty()) src += ", " + f.date_utc;
  if (!f.source_campaign_name.empty())
    src += ", from campaign '" + f.source_campaign_name + "'";
  if (!f.imu_id.empty()) src += ", IMU " + f.imu_id;
  out->calibration_settings.emplace_back("calibration", src);
  std::vector<double> x0, sigma_edge;
  std::vector<int> file_index;  // rows of f.covariance used
  batch::CalibrationPrior prior;
  int row = 0;
  std::string used;
  auto note = [&](const std::string& k, const std::string& v) {
    out->calibration_settings.emplace_back(k, v);
  };
  if (f.delta_gon) {
    if (c.imu_to_gap1_offset_given && c.imu_to_gap1_offset_gon) {
      note("calibration delta",
           "not used: the campaign's imu_to_gap1_offset_gon " +
               StrPrintf("%.5f", *c.imu_to_gap1_offset_gon) +
               " gon takes precedence (file: " +
               StrPrintf("%.5f", *f.delta_gon) + " gon)");
    } else {
      d.delta_rad = GonToRad(*f.delta_gon);
      prior.delta_rad = GonToRad(*f.delta_gon);
      file_index.push_back(row);
      sigma_edge.push_back(MgonToRad(1.0));
      used += "delta " + StrPrintf("%.5f", *f.delta_gon) + " gon +- " +
              StrPrintf("%.2f", f.delta_sigma_mgon) + " mgon";
    }
    ++row;
  } else if (!c.imu_to_gap1_offset_given) {
    throw InputError(c.path, c.calibration_line,
                     "imu_to_gap1_offset_gon is not given and the calibration "
                     "file " + f.path +
                         " has no delta (null): give imu_to_gap1_offset_gon "
                         "(a number or 'estimate')");
  }
  if (f.epsilon_mgon) {
    if (c.imu_to_gap1_tilt_given && c.imu_to_gap1_tilt_mgon) {
      note("calibration epsilon",
           "not used: the campaign's imu_to_gap1_tilt_mgon " +
               StrPrintf("%.3f", *c.imu_to_gap1_tilt_mgon) +
               " mgon takes precedence (file: " +
               StrPrintf("%.3f", *f.epsilon_mgon) + " mgon)");
    } else {
      d.epsilon_rad = MgonToRad(*f.epsilon_mgon);
      prior.epsilon_rad = MgonToRad(*f.epsilon_mgon);
      file_index.push_back(row);
      sigma_edge.push_back(MgonToRad(1.0));
      used += std::string(used.empty() ? "" : ", ") + "epsilon " +
              StrPrintf("%.3f", *f.epsilon_mgon) + " +- " +
              StrPrintf("%.3f", f.epsilon_sigma_mgon) + " mgon";
    }
    ++row;
  }
  for (int i = 0; i < 3; ++i) {
    if (!f.scale_ppm[i]) continue;
    prior.scale[i] = *f.scale_ppm[i] * 1e-6;
    out->calibration_scale(i) = *f.scale_ppm[i] * 1e-6;
    file_index.push_back(row++);
    sigma_edge.push_back(1e-6);
    used += std::string(used.empty() ? "" : ", ") + "scale " + "xyz"[i] + " " +
            StrPrintf("%.2f", *f.scale_ppm[i]) + " +- " +
            StrPrintf("%.2f", f.scale_sigma_ppm[i]) + " ppm";
  }
  if (c.imu.gyro_scale_ppm > 0.0 &&
      (f.scale_ppm[0] || f.scale_ppm[1] || f.scale_ppm[2])) {
    note("calibration scale",
         "imu.gyro_scale_ppm is replaced by the calibration's scale factors");
  }
  const int k = static_cast<int>(file_index.size());
  prior.covariance.resize(k, k);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      prior.covariance(i, j) = f.covariance(file_index[i], file_index[j]) *
                               sigma_edge[i] * sigma_edge[j];
  if (k > 0) out->calibration_prior = prior;
  note("calibration used",
       used.empty() ? std::string("nothing (see above)")
                    : used + " (batch: weighted prior with the file's "
                             "covariance; euler: fixed values)");
}

}  // namespace

LoadedCampaign LoadCampaignData(const std::string& campaign_path,
                                const ProcessOptions& options) {
  return LoadCampaignData(LoadCampaign(campaign_path), options);
}

LoadedCampaign LoadCampaignData(const Campaign& c,
                                const ProcessOptions& options) {
  LoadedCampaign out;
  CampaignData& d = out.data;
  d.name = c.name;
  d.site = c.site();
  d.imu = c.imu;
  d.ac_sigma_rad = MgonToRad(c.ac_sigma_mgon);
  out.stations_line = c.stations.empty() ? 0 : c.stations.front().yaml_line;
  if (c.imu_to_gap1_offset_gon) d.delta_rad = GonToRad(*c.imu_to_gap1_offset_gon);
  if (c.imu_to_gap1_tilt_mgon) d.epsilon_rad = MgonToRad(*c.imu_to_gap1_tilt_mgon);
  for (const StationSpec& s : c.stations) {
    StationPrior p;
    p.name = s.name;
    p.known = s.orientation_gon.has_value();
    p.orientation_rad = p.known ? GonToRad(*s.orientation_gon) : 0.0;
    p.sigma_rad = MgonToRad(s.sigma_mgon);
    if (s.position) {
      const StationPositionSpec& q = *s.position;
      if (q.grid) {
        d.station_positions[s.name] =
            GridToGeodetic(c.frame, q.easting_m, q.northing_m, q.height_m);
      } else if (q.geodetic) {
        d.station_positions[s.name] = GeodeticPosition{
            DegToRad(q.latitude_deg), DegToRad(q.longitude_deg), q.height_m};
      } else {
        d.station_positions[s.name] = LocalEnuToGeodetic(
            d.site, Eigen::Vector3d(q.east_m, q.north_m, q.up_m));
      }
    }
    d.stations.push_back(p);
    if (s.reference && s.reference_azimuth_gon) {
      const StationReference& ref = *s.reference;
      out.reference_azimuths.push_back(
          {s.name, ref.target, GonToRad(ref.hz_gon), MgonToRad(ref.sigma_mgon),
           GonToRad(*s.reference_azimuth_gon),
           MgonToRad(s.reference_azimuth_sigma_mgon),
           c.path + ":" + std::to_string(ref.yaml_line)});
    }
  }
  // Declared frame: the datum into geodetic, the adjustment's frame.
  out.frame = BuildFrame(c, d.station_positions, d.site);
  for (StationPrior& p : d.stations) {
    if (p.known) {
      p.orientation_rad =
          WrapRad0To2Pi(p.orientation_rad - out.frame.OffsetRad(p.name));
    }
  }
  if (c.calibration_path) {
    out.calibration = LoadCalibrationFile(*c.calibration_path);
    ApplyCalibration(c, &out);
  }
  if (c.processing.method_given) {
    out.campaign_method = c.processing.method;
  }
  if (!c.processing.bias_drift.empty()) {
    batch::BiasDrift b = batch::BiasDrift::kAuto;
    batch::ParseBiasDrift(c.processing.bias_drift, &b);  // validated by io
    out.campaign_bias_drift = b;
  }
  out.campaign_variance_components = c.processing.variance_components;
  for (const Exclusion& x : c.exclusions) {
    if (x.kind != ExclusionKind::kSet) continue;
    Finding f;
    f.severity = FindingSeverity::kNote;
    f.check = "excluded";
    f.set = x.set;
    f.where = c.path + ":" + std::to_string(x.yaml_line);
    f.message = "set " + x.set + " excluded by the campaign, not read: " +
                x.reason;
    out.findings.push_back(f);
  }
  // The sets, each read and checked whole on one of two threads.
  std::vector<const SetSpec*> specs;
  for (const SetSpec& spec : c.sets)
    if (!spec.excluded) specs.push_back(&spec);
  out.sets.resize(specs.size());
  ForEachIndex(specs.size(), [&](std::size_t i) {
    LoadedSet& ls = out.sets[i];
    try {
      LoadSet(c, *specs[i], options, &ls);
    } catch (const InputError& e) {
      ls.ok = false;
      ls.error = e.what();
      ls.data = SetData();
      ls.data.name = specs[i]->name;
    }
  });
  return out;
}

namespace {

// The chosen method on the sets that loaded: the joint Ceres adjustment
// (it needs at least one set; its rests as it used them, knot chain,
// docs/rests.md), or the Euler pipeline with the calibration's scale
// factors corrected in the samples. *data is what was processed.
ProcessResult RunMethod(const LoadedCampaign& loaded,
                        const CampaignProcessOptions& options,
                        const ProcessOptions& po, CampaignData* data) {
  batch::BatchOptions batch_options = options.batch;
  if (loaded.calibration_prior) {
    batch_options.calibration_prior = loaded.calibration_prior;
  }
  if (po.method != Method::kBatch &&
      !loaded.calibration_scale.isZero(0.0)) {
    // Euler methods: the calibration's scale factors corrected in the
    // samples, omega_c / (1 + s) per case axis (bias estimated after).
    const Eigen::Vector3d one_plus_s =
        Eigen::Vector3d::Ones() + loaded.calibration_scale;
    for (SetData& s : data->sets)
      for (ImuSample& x : s.samples)
        x.omega_ib_c_rad_s = x.omega_ib_c_rad_s.cwiseQuotient(one_plus_s);
  }
  if (po.method != Method::kBatch) return ProcessCampaignData(*data, po);
  ProcessResult processed;
  if (data->sets.empty()) {
    processed.method = Method::kBatch;
    processed.settings.emplace_back("method", MethodName(Method::kBatch));
    return processed;
  }
  batch::BatchOptions bo = batch_options;
  if (bo.bias_drift == batch::BiasDrift::kAuto && loaded.campaign_bias_drift) {
    bo.bias_drift = *loaded.campaign_bias_drift;
  }
  bo.variance_components |= loaded.campaign_variance_components;
  bo.heading_tracks = true;  // BatchToProcessResult's plots and heading changes
  auto batch_result = std::make_shared<batch::BatchResult>(
      batch::RunBatchOnRestsMoved(data, bo));
  ApplySettles(batch_result->settles, data);
  processed = batch::BatchToProcessResult(*data, *batch_result);
  AddKnotFindings(*data, batch_result->knots, &processed.findings);
  processed.batch = batch_result;
  return processed;
}

// The processed sets with the load failures put back in campaign order,
// each with its loading findings and notes.
ProcessResult WithLoadFailures(const LoadedCampaign& loaded,
                               const ProcessResult& processed) {
  ProcessResult r = processed;
  r.sets.clear();
  r.failed_sets.clear();
  std::size_t next = 0;
  for (const LoadedSet& s : loaded.sets) {
    SetResult sr;
    if (s.ok) {
      sr = processed.sets.at(next++);
      sr.preprocess = s.preprocess;
    } else {
      sr.name = s.data.name;
      sr.ok = false;
      sr.error = s.error;
    }
    if (!sr.ok) r.failed_sets.push_back(sr.name);
    sr.findings.insert(sr.findings.begin(), s.findings.begin(),
                       s.findings.end());
    for (const std::string& n : s.notes) {
      r.settings.emplace_back("note " + sr.name, n);
    }
    r.sets.push_back(std::move(sr));
  }
  r.findings.insert(r.findings.begin(), loaded.findings.begin(),
                    loaded.findings.end());
  return r;
}

// The report's settings of the front end: the motion detection; the
// outlier threshold and low-pass of the preprocessing.
void AddMotionSettings(const MotionDetectionOptions& m, ProcessResult* r) {
  r->settings.emplace_back(
      "motion detection",
      "noise model (docs/rests.md): window " + StrPrintf("%g", m.window_s) +
          " s, step " + StrPrintf("%g", m.step_s) + " s, alpha change " +
          StrPrintf("%g", m.alpha_change) + ", alpha settle " +
          StrPrintf("%g", m.alpha_settle) + ", cruise above " +
          StrPrintf("%g", m.velocity_threshold_m_s) + " m/s, min static " +
          StrPrintf("%g", m.min_static_s) + " s, noise " +
          (m.gyro_noise_rad_per_sqrt_s > 0.0
               ? "from the campaign imu"
               : std::string("estimated from each log")));
}

void AddPreprocessSettings(const ProcessOptions& po, ProcessResult* r) {
  r->settings.emplace_back(
      "outlier threshold",
      po.preprocess.max_rate_step_rad_s > 0.0
          ? StrPrintf("%g", RadToDeg(po.preprocess.max_rate_step_rad_s)) +
                " deg/s between epochs"
          : std::string("off"));
  r->settings.emplace_back(
      "low-pass", po.preprocess.lowpass_corner_hz > 0.0
                      ? "zero-phase Butterworth 2nd order, corner " +
                            StrPrintf("%g", po.preprocess.lowpass_corner_hz) +
                            " Hz"
                      : std::string("off"));
}

}  // namespace

ProcessResult ProcessCampaignFile(const std::string& campaign_path,
                                  const CampaignProcessOptions& options) {
  return ProcessCampaign(LoadCampaign(campaign_path), options);
}

ProcessResult ProcessCampaign(const Campaign& campaign,
                              const CampaignProcessOptions& options) {
  LoadedCampaign loaded = LoadCampaignData(campaign, options.process);
  CheckDatum(loaded.data, campaign.path, loaded.stations_line);
  ProcessOptions po = options.process;
  std::string method_note;
  if (options.method) {
    po.method = *options.method;
    method_note = "command line";
  } else {
    po.method = loaded.campaign_method.value_or(Method::kBatch);
    method_note = loaded.campaign_method ? "campaign (processing.method)"
                                         : "default (batch)";
  }
  CampaignData data = loaded.data;
  for (LoadedSet& s : loaded.sets) {
    if (s.ok) data.sets.push_back(std::move(s.data));
  }
  const ProcessResult processed = RunMethod(loaded, options, po, &data);
  ProcessResult r = WithLoadFailures(loaded, processed);
  // Campaign-wide checks of the results.
  for (Finding& f : CheckKnownStationTransfers(data, r))
    r.findings.push_back(std::move(f));
  for (Finding& f : CheckReferenceTargets(loaded.reference_azimuths, r))
    r.findings.push_back(std::move(f));
  r.settings.insert(r.settings.begin() + (r.settings.empty() ? 0 : 1),
                    {"method source", method_note});
  for (const auto& kv : loaded.calibration_settings) r.settings.push_back(kv);
  const MotionDetectionOptions m =
      MotionOptionsForImu(po.motion, loaded.data.imu);
  AddMotionSettings(m, &r);
  // Every method models a rest as one attitude: test it (rest_check.h;
  // the batch's rests after its knot chain).
  AddRestCheckFindings(data, m, RestCheckOptions(), &r.findings);
  AddPreprocessSettings(po, &r);
  // Every orientation, transfer and azimuth in the declared frame.
  ResultToFrame(loaded.frame, &r);
  r.frame = loaded.frame.Description();
  r.settings.emplace_back("frame", r.frame);
  const std::vector<std::string> lines = loaded.frame.StationLines();
  for (std::size_t i = 0; i < lines.size(); ++i)
    r.settings.emplace_back("frame " + loaded.frame.stations[i].station,
                            lines[i]);
  return r;
}

}  // namespace azt
