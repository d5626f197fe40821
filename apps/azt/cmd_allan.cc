// azt allan FILE [--json F] [--taus octave|decade|LIST] [--psd F.csv]
//                [--out DIR]:
// overlapping Allan deviation per gyro axis with confidence intervals, the
// ARW read at tau = 1 s beside a -1/2-slope fit, bias instability from the
// minimum / 0.664 and from a noise-model fit (estimator/noise/allan.h), and
// optionally the Welch PSD (estimator/noise/psd.h) as CSV. JSON keys: docs/results.md.
//
// A CSV log is streamed: each row goes straight into the Allan accumulator
// (8 bytes per sample and axis) and the Welch accumulator (one segment), the
// samples themselves are never held. Binary logs are read whole by
// ReadKvhBinary, then fed the same way. Missing samples (sequence gaps) are
// bridged by linear interpolation between the neighbouring rates, because
// the Allan deviation needs equally spaced samples; their number is printed
// and written to the JSON (bridged_samples), never hidden.
#include <gflags/gflags.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "apps/azt/command.h"
#include "apps/azt/common_flags.h"
#include "apps/azt/plots.h"
#include "estimator/noise/allan.h"
#include "estimator/noise/gap_bridge.h"
#include "estimator/noise/psd.h"
#include "io/atomic_file.h"
#include "io/errors.h"
#include "io/file_kind.h"
#include "io/imu_log.h"
#include "io/kvh_binary.h"
#include "io/kvh_csv.h"
#include "models/imu_noise.h"

DEFINE_string(taus, "octave",
              "Allan tau grid: octave (m = 1, 2, 4, ...), decade (see "
              "--points_per_decade) or a comma-separated list of taus in s");
DEFINE_int32(points_per_decade, 10, "Taus per decade of --taus decade");
DEFINE_string(psd, "",
              "Also write the Welch PSD per axis to this CSV file "
              "(frequency, (deg/h)^2/Hz and deg/h/sqrt(Hz))");
DEFINE_int32(psd_segment, 4096,
             "Welch segment length in samples (Hann window, 50 % overlap)");
DEFINE_bool(fit_gauss_markov, false,
            "Let the bias-instability fit use a first-order Gauss-Markov "
            "term instead of flicker noise where it fits better");
DEFINE_double(gm_correlation_time_s, 0.0,
              "Correlation time of that Gauss-Markov term in s (0: searched)");

// Binary logs: the time base and gyro format, as azt inspect takes them.
DECLARE_double(rate_hz);
DECLARE_string(rotation_format);

namespace azt {
namespace cli {
namespace {

constexpr const char* kAxisNames[3] = {"x", "y", "z"};
// Band of the white-noise level read from the PSD (Hz): above the
// bias-instability corner, below the sample-level colouring of real KVH
// data (docs/conventions.md: not white at the sample level).
constexpr double kPsdArwBandLowHz = 0.1;
constexpr double kPsdArwBandHighHz = 1.0;

nlohmann::json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string Num(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

// Significant digits for the table.
std::string Sig(double v, int digits = 4) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  return buf;
}

AllanOptions OptionsFromFlags() {
  AllanOptions o;
  if (FLAGS_taus == "octave") {
    o.grid = AllanTauGrid::kOctave;
  } else if (FLAGS_taus == "decade") {
    o.grid = AllanTauGrid::kDecade;
    o.points_per_decade = FLAGS_points_per_decade;
  } else {
    o.grid = AllanTauGrid::kList;
    std::stringstream in(FLAGS_taus);
    std::string item;
    while (std::getline(in, item, ',')) {
      char* end = nullptr;
      const double t = std::strtod(item.c_str(), &end);
      if (item.empty() || end == item.c_str() || *end != '\0' ||
          !(std::isfinite(t) && t > 0.0)) {
        throw UsageError{
            "--taus must be octave, decade or a comma-separated "
            "list of positive taus in s; '" +
            item + "' is not a tau"};
      }
      o.taus_s.push_back(t);
    }
  }
  o.fit_gauss_markov = FLAGS_fit_gauss_markov;
  o.gauss_markov_correlation_time_s = FLAGS_gm_correlation_time_s;
  if (FLAGS_gm_correlation_time_s > 0.0) o.fit_gauss_markov = true;
  const std::string error = o.Validate();
  if (!error.empty()) throw UsageError{error};
  return o;
}

// Feeds the samples of a log, equally spaced, into both accumulators.
class Feeder {
 public:
  Feeder(AllanAccumulator* allan, WelchAccumulator* welch)
      : allan_(allan), welch_(welch) {}

  // missing: samples lost before s (from the sequence counter).
  void Add(const ImuSample& s, long missing) {
    Bridge(s, missing);
    Push(s.omega_ib_c_rad_s);
    previous_ = s.omega_ib_c_rad_s;
    have_previous_ = true;
  }
  // The `missing` samples before s, interpolated from the previous one.
  void Bridge(const ImuSample& s, long missing) {
    if (have_previous_ && missing > 0) {
      BridgeGap(previous_, s.omega_ib_c_rad_s, missing,
                [this](const Eigen::Vector3d& w) { Push(w); });
      bridged_ += missing;
      ++bridged_gaps_;
    }
  }
  long bridged() const { return bridged_; }
  long bridged_gaps() const { return bridged_gaps_; }

 private:
  void Push(const Eigen::Vector3d& w) {
    allan_->Add(w);
    if (welch_ != nullptr) welch_->Add(w);
  }
  AllanAccumulator* allan_;
  WelchAccumulator* welch_;
  Eigen::Vector3d previous_ = Eigen::Vector3d::Zero();
  bool have_previous_ = false;
  long bridged_ = 0;
  long bridged_gaps_ = 0;
};

// The rows of one reader through a Feeder, gaps counted as the reader
// counts them (estimator/noise/gap_bridge.h).
struct RowFeed {
  RowFeed(AllanAccumulator* allan, double nominal_rate_hz)
      : feeder(allan, nullptr), gaps(128, nominal_rate_hz) {}
  Feeder feeder;
  SequenceGapCounter gaps;
  long rows = 0;
  ImuSample first_row;

  void Row(const ImuSample& s) {
    const long missing = gaps.MissingBefore(s);
    if (rows == 0) first_row = s;
    ++rows;
    feeder.Add(s, missing);
  }
};

// A large CSV log in two parts on two threads (as ReadKvhCsv reads it,
// io/kvh_csv.h), each part streamed into its own accumulator, joined in
// order: the second part's sums continue the first's
// (AllanAccumulator::Append, equal to one pass to ~1e-15), the samples
// missing at the split bridged as in one pass. False, with *allan
// untouched, when the log is read in one pass instead (no Time column,
// small, a single core, a broken time order at the split: one pass names
// it). Without the Welch PSD only (its segments would cross the split).
bool FeedCsvInTwoParts(const std::string& path, const ImuReadOptions& options,
                       AllanAccumulator* allan, ImuLog* summary,
                       long* bridged, long* bridged_gaps) {
  if (std::thread::hardware_concurrency() < 2) return false;
  KvhCsvReader first(options);
  first.Open(path);
  const long split = KvhCsvSplitOffset(first, path, 0.5, kKvhCsvParallelBytes);
  if (split < 0) return false;
  first.LimitTo(split);
  const double rate_hz = first.nominal_rate_hz();
  // Each thread's accumulator and feed on cache lines of their own: both
  // are written at every row, and a line written by two threads bounces
  // between the cores (this false sharing was 15 % of azt allan).
  struct alignas(128) Part {
    explicit Part(double rate_hz) : allan(3), feed(&allan, rate_hz) {}
    AllanAccumulator allan;
    RowFeed feed;
  };
  Part p1(rate_hz), p2(rate_hz);
  AllanAccumulator &allan1 = p1.allan, &allan2 = p2.allan;
  RowFeed &part1 = p1.feed, &part2 = p2.feed;
  ImuSample s;
  if (!first.Next(&s)) return false;
  part1.Row(s);
  allan2.StartAfter(allan1);
  KvhCsvReader second(options);
  second.OpenPart(first, split);
  std::exception_ptr second_error;
  std::thread worker([&]() {
    try {
      ImuSample x;
      while (second.Next(&x)) part2.Row(x);
    } catch (...) {
      second_error = std::current_exception();
    }
  });
  try {
    while (first.Next(&s)) part1.Row(s);
  } catch (const InputError&) {
    worker.join();
    // Only when blank lines alone follow the split could this row be the
    // truncated tail of the log: one pass decides.
    if (second_error || part2.rows > 0) throw;
    return false;
  } catch (...) {
    worker.join();
    throw;
  }
  worker.join();
  if (second_error) RethrowPartError(second_error, first.line());
  if (part2.rows > 0) {
    if (!first.AppendPart(second, part2.first_row)) return false;
    const ImuSample& f2 = part2.first_row;
    part1.feeder.Bridge(f2, part1.gaps.MissingBefore(f2));
    allan1.Append(&allan2);
  }
  *allan = std::move(allan1);
  *summary = first.Summary();
  *bridged = part1.feeder.bridged() + part2.feeder.bridged();
  *bridged_gaps = part1.feeder.bridged_gaps() + part2.feeder.bridged_gaps();
  return true;
}

void WritePsdCsv(const std::string& path, const PsdResult& r) {
  AtomicOutputFile file(path);
  std::ostream& out = file.stream();
  out << "# Welch PSD, Hann window, 50 % overlap, segment " << r.segment_length
      << " samples, " << r.segments << " segments, f_s "
      << Num(r.sample_rate_hz, 6) << " Hz; white noise: ARW = sqrt(PSD / 2)\n";
  out << "frequency_hz";
  for (const char* a : kAxisNames) out << ",psd_" << a << "_deg2_per_h2_per_hz";
  for (const char* a : kAxisNames)
    out << ",asd_" << a << "_deg_per_h_per_sqrt_hz";
  out << "\n";
  char buf[64];
  for (std::size_t k = 0; k < r.frequency_hz.size(); ++k) {
    std::snprintf(buf, sizeof(buf), "%.9g", r.frequency_hz[k]);
    out << buf;
    for (int a = 0; a < 3; ++a) {
      std::snprintf(buf, sizeof(buf), ",%.9g", r.psd_deg2_per_h2_per_hz[a][k]);
      out << buf;
    }
    for (int a = 0; a < 3; ++a) {
      std::snprintf(buf, sizeof(buf), ",%.9g",
                    r.AmplitudeDegPerHPerSqrtHz(a, int(k)));
      out << buf;
    }
    out << "\n";
  }
  file.Commit();
}

nlohmann::json AxisJson(const AllanAxisResult& r) {
  nlohmann::json j;
  j["arw_deg_per_h_per_sqrt_hz"] = NumberOrNull(r.arw_deg_per_h_per_sqrt_hz);
  j["arw_ci_deg_per_h_per_sqrt_hz"] = {NumberOrNull(r.arw_ci_low),
                                       NumberOrNull(r.arw_ci_high)};
  j["arw_tau_s"] = r.arw_tau_s;
  j["arw_interpolated"] = r.arw_interpolated;
  j["arw_extrapolated"] = r.arw_extrapolated;
  j["arw_bracket_tau_s"] = {r.arw_bracket_tau_s[0], r.arw_bracket_tau_s[1]};
  j["arw_fit"] = {
      {"arw_deg_per_h_per_sqrt_hz",
       NumberOrNull(r.arw_fit_deg_per_h_per_sqrt_hz)},
      {"sigma_deg_per_h_per_sqrt_hz", NumberOrNull(r.arw_fit_sigma)},
      {"slope", -0.5},
      {"tau_range_s",
       {NumberOrNull(r.arw_fit_tau_min_s), NumberOrNull(r.arw_fit_tau_max_s)}},
      {"points", r.arw_fit_points}};
  j["bias_instability_deg_per_h"] = NumberOrNull(r.bi_min_deg_per_h);
  j["bias_instability_tau_s"] = NumberOrNull(r.bi_min_tau_s);
  j["bias_instability_at_grid_end"] = r.bi_min_at_grid_end;
  j["adev_min_deg_per_h"] = NumberOrNull(r.adev_min_deg_per_h);
  j["adev_min_ci_deg_per_h"] = {NumberOrNull(r.adev_min_ci_low_deg_per_h),
                                NumberOrNull(r.adev_min_ci_high_deg_per_h)};
  const AllanNoiseFit& f = r.fit;
  if (f.valid) {
    j["bias_instability_fit"] = {
        {"bias_instability_deg_per_h", f.bias_instability_deg_per_h},
        {"tau_s", f.bias_instability_tau_s},
        {"terms", f.terms},
        {"arw_deg_per_h_per_sqrt_hz", f.arw_deg_per_h_per_sqrt_hz},
        {"flicker_bi_deg_per_h", f.flicker_bi_deg_per_h},
        {"rate_random_walk_deg_per_h_per_sqrt_h", f.rrw_deg_per_h_per_sqrt_h},
        {"gauss_markov_sigma_deg_per_h", f.gauss_markov_sigma_deg_per_h},
        {"gauss_markov_correlation_time_s", f.gauss_markov_correlation_time_s},
        {"model_min_adev_deg_per_h", f.model_min_adev_deg_per_h},
        {"model_min_tau_s", f.model_min_tau_s},
        {"tau_range_s", {f.tau_min_s, f.tau_max_s}},
        {"points", f.points},
        {"weighted_rms_log", f.weighted_rms_log}};
  } else {
    j["bias_instability_fit"] = nullptr;
  }
  std::vector<double> tau, adev, lo, hi, edf;
  std::vector<long long> m;
  for (const AllanPoint& p : r.points) {
    tau.push_back(p.tau_s);
    adev.push_back(p.adev_deg_per_h);
    lo.push_back(p.ci_low_deg_per_h);
    hi.push_back(p.ci_high_deg_per_h);
    edf.push_back(p.edf);
    m.push_back(p.m);
  }
  j["tau_s"] = tau;
  j["adev_deg_per_h"] = adev;
  j["ci_low_deg_per_h"] = lo;
  j["ci_high_deg_per_h"] = hi;
  j["edf"] = edf;
  j["m"] = m;
  return j;
}

void PrintReport(const std::string& path, const ImuLog& summary,
                 const AllanResult& res, const AllanOptions& o, long bridged,
                 long bridged_gaps, const PsdResult* psd, std::ostream& out) {
  out << "azt allan " << path << ": " << res.samples << " samples";
  if (bridged > 0) out << " (" << bridged << " of them bridged)";
  out << ", " << Num(summary.measured_rate_hz, 3) << " Hz measured (tau0 "
      << Sig(res.sample_interval_s * 1e3, 6) << " ms), "
      << Num(res.samples * res.sample_interval_s, 1) << " s\n";
  if (!summary.rate_warning.empty())
    out << "note: " << summary.rate_warning << "\n";
  if (bridged > 0) {
    out << "note: " << bridged << " missing samples in " << bridged_gaps
        << " gaps bridged by linear interpolation (equal spacing needed)\n";
  }
  for (double t : res.dropped_taus_s) {
    out << "note: tau " << t << " s is outside [tau0, T/2] and was skipped\n";
  }
  out << "\nOverlapping Allan deviation, deg/h, with "
      << Num(100.0 * o.confidence_level, 1)
      << " % confidence intervals (chi-square, edf for white rate noise)\n";
  char line[256];
  std::snprintf(line, sizeof(line), "%12s %9s", "tau_s", "edf");
  out << line;
  for (const char* a : kAxisNames) {
    std::snprintf(line, sizeof(line), "   %-26s",
                  (std::string("adev_") + a + " [low, high]").c_str());
    out << line;
  }
  out << "\n";
  const AllanAxisResult& x = res.axes[0];
  for (std::size_t i = 0; i < x.points.size(); ++i) {
    std::snprintf(line, sizeof(line), "%12s %9s",
                  Sig(x.points[i].tau_s, 6).c_str(),
                  Sig(x.points[i].edf, 4).c_str());
    out << line;
    for (int a = 0; a < 3; ++a) {
      const AllanPoint& p = res.axes[a].points[i];
      const std::string cell = Sig(p.adev_deg_per_h) + " [" +
                               Sig(p.ci_low_deg_per_h, 3) + ", " +
                               Sig(p.ci_high_deg_per_h, 3) + "]";
      std::snprintf(line, sizeof(line), "   %-26s", cell.c_str());
      out << line;
    }
    out << "\n";
  }
  out << "\nARW = Allan deviation at tau = 1 s (IEEE 952), deg/h/sqrt(Hz)";
  if (x.arw_interpolated) {
    out << ", log-log between tau " << Sig(x.arw_bracket_tau_s[0], 6) << " and "
        << Sig(x.arw_bracket_tau_s[1], 6) << " s";
  }
  if (x.arw_extrapolated)
    out << ", EXTRAPOLATED with the -1/2 law (1 s not covered)";
  out << ":\n";
  for (int a = 0; a < 3; ++a) {
    const AllanAxisResult& r = res.axes[a];
    out << "  " << kAxisNames[a] << "  " << Num(r.arw_deg_per_h_per_sqrt_hz, 4)
        << " [" << Num(r.arw_ci_low, 4) << ", " << Num(r.arw_ci_high, 4)
        << "]   -1/2-slope fit " << Num(r.arw_fit_deg_per_h_per_sqrt_hz, 4)
        << " +- " << Num(r.arw_fit_sigma, 4) << " (tau "
        << Sig(r.arw_fit_tau_min_s) << " .. " << Sig(r.arw_fit_tau_max_s)
        << " s, " << r.arw_fit_points << " points)";
    if (psd != nullptr) {
      out << "   PSD "
          << Num(psd->ArwFromBand(a, kPsdArwBandLowHz, kPsdArwBandHighHz), 4)
          << " (" << kPsdArwBandLowHz << "-" << kPsdArwBandHighHz << " Hz)";
    }
    out << "\n";
  }
  out << "\nBias instability, deg/h:\n";
  for (int a = 0; a < 3; ++a) {
    const AllanAxisResult& r = res.axes[a];
    out << "  " << kAxisNames[a] << "  minimum/0.664 "
        << Num(r.bi_min_deg_per_h, 4) << " at tau " << Sig(r.bi_min_tau_s)
        << " s";
    if (r.bi_min_at_grid_end) out << " (curve still falling: upper bound)";
    if (r.fit.valid && r.fit.terms == "white") {
      out << "   fit: white noise alone explains the curve over "
          << Sig(r.fit.tau_min_s) << " .. " << Sig(r.fit.tau_max_s)
          << " s (no bias term resolved)";
    } else if (r.fit.valid) {
      out << "   fit " << Num(r.fit.bias_instability_deg_per_h, 4) << " ("
          << r.fit.terms << ", tau " << Sig(r.fit.bias_instability_tau_s)
          << " s, fitted over " << Sig(r.fit.tau_min_s) << " .. "
          << Sig(r.fit.tau_max_s) << " s)";
    }
    out << "\n";
  }
  if (psd != nullptr) {
    out << "\nPSD: " << psd->segments << " segments of " << psd->segment_length
        << " samples";
    if (psd->unused_samples > 0) {
      out << ", last " << psd->unused_samples << " samples in no segment";
    }
    out << ", written to " << FLAGS_psd << "\n";
  }
}

// The JSON of `azt allan --json` (docs/results.md).
nlohmann::json AllanJson(const std::string& path, const AllanResult& result,
                         const ImuLog& summary, const AllanOptions& options,
                         long bridged, const PsdResult* psd) {
  const double rate_hz = summary.measured_rate_hz;
  nlohmann::json j;
  j["file"] = path;
  j["samples"] = result.samples;
  j["rate_hz"] = rate_hz;
  j["sample_interval_s"] = result.sample_interval_s;
  j["duration_s"] = result.samples * result.sample_interval_s;
  j["missing_samples"] = summary.missing_samples;
  j["bridged_samples"] = bridged;
  j["confidence_level"] = options.confidence_level;
  j["edf_noise"] = "white_fm";
  j["memory_bytes_per_sample_per_axis"] =
      AllanAccumulator::kBytesPerSamplePerAxis;
  j["dropped_taus_s"] = result.dropped_taus_s;
  for (int a = 0; a < 3; ++a)
    j["axes"][kAxisNames[a]] = AxisJson(result.axes[a]);
  if (psd) {
    j["psd"] = {{"file", FLAGS_psd},
                {"segment_length", psd->segment_length},
                {"segments", psd->segments},
                {"window", "hann"},
                {"overlap", 0.5},
                {"arw_band_hz", {kPsdArwBandLowHz, kPsdArwBandHighHz}}};
    for (int a = 0; a < 3; ++a) {
      j["psd"]["arw_from_psd_deg_per_h_per_sqrt_hz"][kAxisNames[a]] =
          NumberOrNull(
              psd->ArwFromBand(a, kPsdArwBandLowHz, kPsdArwBandHighHz));
    }
  }
  return j;
}

// The Welch PSD of the log; a usage error when the log is shorter than one
// segment.
std::unique_ptr<PsdResult> ComputePsd(const WelchAccumulator& welch,
                                      std::int64_t samples, double rate_hz) {
  if (welch.segments() == 0) {
    throw UsageError{"the log has " + std::to_string(samples) +
                     " samples, fewer than one PSD segment of " +
                     std::to_string(FLAGS_psd_segment) +
                     "; choose a smaller --psd_segment"};
  }
  return std::make_unique<PsdResult>(welch.Result(rate_hz));
}

// The plots of --out DIR (apps/azt/plots.h), the folder created first.
std::vector<PlotResult> WritePlots(const std::string& path,
                                   const AllanResult& result,
                                   const AllanOptions& options,
                                   const PsdResult* psd) {
  MakeOutputFolder(FLAGS_out);
  return WriteAllanPlots(FLAGS_out,
                         std::filesystem::path(path).filename().string(),
                         result, options.confidence_level, psd,
                         kPsdArwBandLowHz, kPsdArwBandHighHz);
}

int RunAllan(const std::vector<std::string>& positional, const Context& ctx) {
  if (positional.size() != 1) throw UsageError{"'allan' takes one IMU log"};
  const std::string& path = positional[0];
  const AllanOptions options = OptionsFromFlags();
  WelchOptions welch_options;
  welch_options.segment_length = FLAGS_psd_segment;
  if (!FLAGS_psd.empty()) {
    const std::string e = welch_options.Validate();
    if (!e.empty()) throw UsageError{e};
  }

  AllanAccumulator allan(3);
  std::unique_ptr<WelchAccumulator> welch;
  if (!FLAGS_psd.empty()) welch.reset(new WelchAccumulator(3, welch_options));
  Feeder feeder(&allan, welch.get());

  ImuReadOptions read_options;
  read_options.nominal_rate_hz = FLAGS_rate_hz;
  ImuLog summary;
  const FileKind kind = DetectFileKind(path);
  long parts_bridged = -1, parts_bridged_gaps = -1;
  if (kind == FileKind::kKvhCsv && welch == nullptr &&
      FeedCsvInTwoParts(path, read_options, &allan, &summary, &parts_bridged,
                        &parts_bridged_gaps)) {
    // read in two parts
  } else if (kind == FileKind::kKvhCsv) {
    parts_bridged = parts_bridged_gaps = -1;
    KvhCsvReader reader(read_options);
    reader.Open(path);
    ImuSample s;
    SequenceGapCounter gaps(128, reader.nominal_rate_hz());
    while (reader.Next(&s)) feeder.Add(s, gaps.MissingBefore(s));
    summary = reader.Summary();
  } else if (kind == FileKind::kKvhBinaryA || kind == FileKind::kKvhBinaryB) {
    if (FLAGS_rotation_format == "delta") {
      read_options.rotation_format = RotationFormat::kDelta;
    } else if (FLAGS_rotation_format != "rate") {
      throw UsageError{"--rotation_format must be 'rate' or 'delta'"};
    }
    summary = ReadKvhBinary(path, read_options);
    // As ReadKvhBinary counted them: with the nominal rate.
    SequenceGapCounter gaps(256, read_options.nominal_rate_hz);
    for (const ImuSample& s : summary.samples)
      feeder.Add(s, gaps.MissingBefore(s));
    summary.samples.clear();
    summary.samples.shrink_to_fit();
  } else {
    throw InputError(path, 0,
                     std::string("expected a KVH 1750 log (CSV or binary), "
                                 "found ") +
                         FileKindName(kind));
  }
  const long bridged = parts_bridged >= 0 ? parts_bridged : feeder.bridged();
  const long bridged_gaps =
      parts_bridged >= 0 ? parts_bridged_gaps : feeder.bridged_gaps();
  if (bridged != summary.missing_samples) {
    ctx.err << "azt allan: warning: bridged " << bridged
              << " samples, the reader counted " << summary.missing_samples
              << " missing\n";
  }
  if (allan.samples() < 4) {
    throw InputError(path, 0,
                     "the Allan deviation needs at least 4 samples, "
                     "the log has " +
                         std::to_string(allan.samples()));
  }
  const double rate_hz = summary.measured_rate_hz;
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) {
    throw InputError(path, 0,
                     "cannot tell the sample rate of the log (no "
                     "time column and no data rate); give --rate_hz");
  }
  const AllanResult result = allan.Compute(1.0 / rate_hz, options);
  if (result.axes[0].points.empty()) {
    throw UsageError{"no tau of --taus lies within [tau0, T/2] = [" +
                     Sig(1.0 / rate_hz) + ", " +
                     Sig(0.5 * allan.samples() / rate_hz) + "] s"};
  }
  std::unique_ptr<PsdResult> psd;
  if (welch) psd = ComputePsd(*welch, allan.samples(), rate_hz);

  const nlohmann::json j = AllanJson(path, result, summary, options, bridged,
                                     psd.get());
  // All computed: now write the outputs (each atomically).
  if (psd) WritePsdCsv(FLAGS_psd, *psd);
  if (!FLAGS_json.empty()) WriteFileAtomically(FLAGS_json, j.dump(2) + "\n");
  const std::vector<PlotResult> plots =
      FLAGS_out.empty() ? std::vector<PlotResult>()
                        : WritePlots(path, result, options, psd.get());
  PrintReport(path, summary, result, options, bridged, bridged_gaps,
              psd.get(), ctx.out);
  ctx.out.flush();
  if (!FLAGS_out.empty()) ReportPlots("allan", FLAGS_out, plots, ctx.err);
  return kExitOk;
}

}  // namespace

extern const Command kAllanCommand = {
    "allan",
    "allan FILE [--json F] [--taus octave|decade|LIST] [--psd F.csv] "
    "[--out DIR]",
    "Allan deviation, ARW and bias instability per gyro axis",
    "Computes the overlapping Allan deviation of the three gyro axes of an "
    "IMU log (KVH CSV streamed, 8 bytes per sample and axis; KVH binary) on "
    "an octave, decade or given tau grid, with chi-square confidence "
    "intervals from the equivalent degrees of freedom. Reports ARW as the "
    "Allan deviation at tau = 1 s (IEEE 952) beside a -1/2-slope fit, and "
    "bias instability as the Allan minimum / 0.664 beside a fit of white + "
    "flicker (or Gauss-Markov) terms, each with the tau where it was read. "
    "--psd writes the Welch PSD (Hann, 50 % overlap) as CSV. Missing "
    "samples are bridged by linear interpolation and counted. --out DIR "
    "draws the Allan deviation (all axes, and each with its ARW and BI "
    "read-outs) and, with --psd, the PSD: data files, gnuplot scripts, PNG "
    "and SVG. --json: the "
    "keys (axes -> x|y|z -> arw_deg_per_h_per_sqrt_hz, "
    "bias_instability_deg_per_h, tau_s, adev_deg_per_h) and more.",
    {"json", "out", "taus", "points_per_decade", "psd", "psd_segment",
     "fit_gauss_markov", "gm_correlation_time_s", "rate_hz", "rotation_format"},
    &RunAllan};

}  // namespace cli
}  // namespace azt
