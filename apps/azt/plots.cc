#include "apps/azt/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "estimator/batch/problem.h"
#include "estimator/combination_tests.h"
#include "estimator/report/plot_data.h"
#include "estimator/stats/chi_square.h"
#include "io/errors.h"
#include "io/text_format.h"
#include "models/angle.h"
#include "models/imu_noise.h"

namespace azt {
namespace cli {
namespace {

// Series colours (tableau 10; orange and red, the flag colours, last).
constexpr const char* kColours[] = {"#1f77b4", "#2ca02c", "#9467bd", "#8c564b",
                                    "#17becf", "#bcbd22", "#7f7f7f", "#e377c2",
                                    "#000000", "#ff7f0e", "#d62728"};
constexpr int kNumColours = sizeof(kColours) / sizeof(kColours[0]);
constexpr const char* kAxisColours[3] = {"#1f77b4", "#2ca02c", "#d62728"};
constexpr const char* kAxisNames[3] = {"x", "y", "z"};

// A number for a data column: %.9g, "nan" for a non-finite value (gnuplot
// reads it as undefined and skips the point).
std::string N(double v) {
  return std::isfinite(v) ? StrPrintf("%.9g", v) : "nan";
}

std::string Q(const std::string& s) { return GnuplotQuote(s); }

// A label as one data column: blanks become '_'.
std::string Column(std::string s) {
  for (char& c : s) {
    if (c == ' ' || c == '\t') c = '_';
  }
  return s.empty() ? "-" : s;
}

std::string Colour(int i) { return kColours[i % kNumColours]; }


// xtics naming the sets (only while they fit), the range one wider.
std::string SetAxis(const std::vector<std::string>& names) {
  std::ostringstream gp;
  gp << "unset xlabel\n";  // the tics name the sets
  gp << "set xrange [0.5:" << names.size() + 0.5 << "]\n";
  if (names.size() <= 20) {
    gp << "set xtics (";
    for (std::size_t i = 0; i < names.size(); ++i) {
      gp << (i ? ", " : "") << Q(names[i]) << " " << i + 1;
    }
    gp << ") noenhanced\n";
  } else {
    gp << "set xtics 1, " << (names.size() + 9) / 10 << "\n";
  }
  return gp.str();
}

// Heading during each ride relative to its start, all sets overlaid
// (paper Fig. 5, left).
PlotResult HeadingPlot(const std::string& dir, const ProcessResult& r,
                       const AngleFormat& u) {
  std::ostringstream h;
  h << "# azt process: integrated heading of each set (method "
    << MethodName(r.method) << "), paper Fig. 5 left\n"
    << "# one block per set (gnuplot index), in the order of the key\n"
    << "# columns: time since the set's first sample (s), heading minus the "
       "heading there ("
    << u.large_unit << ")\n";
  std::ostringstream plot;
  int block = 0;
  for (const SetResult& s : r.sets) {
    if (!s.ok || s.track_time_s.empty()) continue;
    h << "# block " << block << ": " << s.name << "\n";
    for (std::size_t k = 0; k < s.track_time_s.size(); ++k) {
      h << N(s.track_time_s[k] - s.track_time_s[0]) << " "
        << N(u.Large(s.track_heading_rad[k] - s.track_heading_rad[0])) << "\n";
    }
    h << "\n\n";
    plot << (block ? ", \\\n     " : "plot ") << (block ? "''" : "$DATA")
         << " index " << block << " using 1:2 with lines lw 1.2 lc rgb '"
         << Colour(block) << "' title " << Q(s.name);
    ++block;
  }
  if (block == 0) {
    PlotResult none;
    none.note = "no heading plot: no set has an integrated heading";
    return none;
  }
  PlotSpec spec;
  spec.name = "heading";
  spec.title = std::string("integrated heading during each set (") +
               MethodName(r.method) + ")";
  spec.data = h.str();
  spec.commands =
      "set xlabel 'time since the start of the set (s)'\n"
      "set ylabel 'heading change since the start (" +
      std::string(u.large_unit) + ")'\n" + "set key outside right top\n" +
      plot.str();
  return WritePlot(dir, spec);
}

// Orientation offsets minus the mean of their direction, per set, with the
// per-ride sigma as bars and the flagged transfers marked (Fig. 5 right):
// bit 1 the residual test above (all methods), bit 2 a transfer whose
// occupation lost an AC reading to the batch adjustment's data snooping
// (BatchResult::outliers).
PlotResult OffsetsPlot(const std::string& dir, const ProcessResult& r,
                       const AngleFormat& u) {
  const double ks = u.Small(MgonToRad(1.0));  // mgon -> small unit
  std::map<std::string, int> set_no;
  std::vector<std::string> set_names;
  for (const SetResult& s : r.sets) {
    set_names.push_back(s.name);
    set_no[s.name] = static_cast<int>(set_names.size());
  }
  std::set<std::pair<std::string, int>> snooped;  // (set, static period)
  if (r.batch) {
    for (const batch::Outlier& o : r.batch->outliers) {
      snooped.insert({o.set, o.period});
    }
  }
  const double k = CombinationCritical(r);
  const int ndir = static_cast<int>(r.summary.size());
  std::ostringstream o, plot;
  o << "# azt process: orientation-offset residuals (method "
    << MethodName(r.method) << "), paper Fig. 5 right\n"
    << "# residual = orientation offset of the transfer minus the mean of "
       "the unflagged transfers of its direction; sigma = the transfer's own "
       "(per-ride) sigma\n"
    << "# w = the correlated w-test of the transfer in the station "
       "combination (Euler methods; nan: untestable or batch); flags: bit 1 "
       "flagged and removed, |w| > "
    << StrPrintf("%.2f", k) << " (family-wise alpha 5 %"
    << "), bit 2 a reading of it removed by data snooping (batch)\n"
    << "# one block per direction (gnuplot index), in the order of the key\n"
    << "# columns: set_no x residual_" << u.small_unit << " sigma_"
    << u.small_unit << " w flags set direction\n";
  bool any_residual_flag = false, any_snooped = false;
  int rows = 0;
  for (int di = 0; di < ndir; ++di) {
    const DirectionSummary& d = r.summary[di];
    const std::string dir_name = d.from + "->" + d.to;
    // The library's flags; residuals to the mean of the unflagged transfers
    // (estimator/report/plot_data.h).
    const std::vector<const TransferResult*> ts =
        TransfersOfDirection(r, d.from, d.to);
    const DirectionResiduals test = ComputeDirectionResiduals(ts, d.mean_rad);
    const int nflagged = static_cast<int>(ts.size()) - test.accepted;
    const std::string mean_gon =
        StrPrintf(u.large_fmt, u.Large(WrapRadSymmetric(test.mean_rad))) + " " +
        u.large_unit;
    o << "# block " << di << ": " << dir_name << ", n " << ts.size() << " ("
      << nflagged << " flagged), mean of the unflagged " << mean_gon << ", SD "
      << StrPrintf("%.3f", test.sd_mgon * ks) << " " << u.small_unit << "\n";
    const double x_shift =
        ndir > 1 ? 0.24 * (di - 0.5 * (ndir - 1)) / (ndir - 1) : 0.0;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      const TransferResult& t = *ts[i];
      int flags = t.flagged ? kFlagResidualTest : 0;
      if (snooped.count({t.set, t.from_period}) ||
          snooped.count({t.set, t.to_period})) {
        flags |= kFlagDataSnooping;
      }
      any_residual_flag |= (flags & kFlagResidualTest) != 0;
      any_snooped |= (flags & kFlagDataSnooping) != 0;
      const int no = set_no.count(t.set) ? set_no[t.set] : 0;
      o << no << " " << N(no + x_shift) << " " << N(test.residual_mgon[i] * ks) << " "
        << N(u.Small(t.sigma_rad)) << " " << N(test.w[i]) << " " << flags << " "
        << Column(t.set) << " " << Column(dir_name) << "\n";
      ++rows;
    }
    o << "\n\n";
    plot << (di ? ", \\\n     ''" : "plot $DATA") << " index " << di
         << " using 2:3:4 with yerrorbars pt 7 ps 1.1 lw 1.2 lc rgb '"
         << Colour(di) << "' title "
         << Q(d.from + " → " + d.to + ": n " + std::to_string(ts.size()) +
              (nflagged ? " (" + std::to_string(nflagged) + " flagged)" : "") +
              ", mean " + mean_gon + ", SD " +
              StrPrintf("%.2f", test.sd_mgon * ks) + " " + u.small_unit);
  }
  if (rows == 0) {
    PlotResult none;
    none.note = "no offsets plot: no transfer";
    return none;
  }
  plot << ", \\\n     0 with lines lc rgb 'black' lw 1 notitle";
  if (any_residual_flag) {
    plot << ", \\\n     '' using 2:((int($6) & 1) ? $3 : 1/0) with points "
            "pt 12 ps 3 lw 2 lc rgb '#ff7f0e' title "
         << Q(StrPrintf(
                "flagged: |w| > %.2f (transfer w-test, family-wise α %g %%)", k,
                5.0));
  } else {
    plot << ", \\\n     keyentry with points pt 12 ps 0 lc rgb '#ff7f0e' "
            "title "
         << Q(StrPrintf("none with |w| > %.2f (family-wise α %g %%)", k, 5.0));
  }
  if (r.batch) {
    if (any_snooped) {
      plot << ", \\\n     '' using 2:((int($6) & 2) ? $3 : 1/0) with "
              "points pt 6 ps 3.6 lw 2 lc rgb '#d62728' title "
           << Q("flagged: AC reading removed by data snooping (batch)");
    } else {
      plot << ", \\\n     keyentry with points pt 6 ps 0 lc rgb '#d62728' "
              "title 'no AC reading removed by data snooping'";
    }
  }
  PlotSpec spec;
  spec.name = "offsets";
  spec.title = std::string("orientation-offset residuals per set (") +
               MethodName(r.method) + "), bars ±σ of each ride";
  spec.data = o.str();
  spec.commands = SetAxis(set_names) +
                  "set ylabel 'orientation offset − mean of its direction (" +
                  std::string(u.small_unit) + ")'\n" +
                  "set offsets 0, 0, graph 0.05, graph 0.05\n"
                  "set key outside below vertical maxrows 4\n" +
                  plot.str();
  return WritePlot(dir, spec);
}

// Closed-loop misclosures per set with their sigma (Fig. 7).
PlotResult LoopsPlot(const std::string& dir, const ProcessResult& r,
                     const AngleFormat& u) {
  if (r.loops.empty()) {
    PlotResult none;
    none.note = "no loops plot: no set returns to its first station";
    return none;
  }
  std::map<std::string, int> set_no;
  std::vector<std::string> set_names;
  for (const SetResult& s : r.sets) {
    set_names.push_back(s.name);
    set_no[s.name] = static_cast<int>(set_names.size());
  }
  // One series per loop path (A-B-A, ...), in order of appearance.
  const std::vector<LoopPath> paths = LoopsByPath(r.loops);
  const double k = CombinationCritical(r);
  std::ostringstream o, plot;
  o << "# azt process: closed-loop misclosures (method " << MethodName(r.method)
    << "), paper Fig. 7\n"
    << "# misclosure = sum of the orientation offsets of the loop (0 without "
       "error); w = misclosure / sigma; flagged: |w| > "
    << StrPrintf("%.2f", k) << "\n"
    << "# one block per loop (gnuplot index), in the order of the key\n"
    << "# columns: set_no x misclosure_" << u.small_unit << " sigma_"
    << u.small_unit << " w flagged set loop\n";
  bool any_flag = false;
  const int np = static_cast<int>(paths.size());
  for (int pi = 0; pi < np; ++pi) {
    const MisclosureStats st = ComputeMisclosureStats(paths[pi].loops);
    const double mean = u.Small(st.mean_rad), sd = u.Small(st.sd_rad);
    o << "# block " << pi << ": " << paths[pi].path << ", n " << st.count
      << ", mean " << StrPrintf("%.3f", mean) << " " << u.small_unit << ", SD "
      << StrPrintf("%.3f", sd) << " " << u.small_unit << "\n";
    const double x_shift =
        np > 1 ? 0.24 * (pi - 0.5 * (np - 1)) / (np - 1) : 0.0;
    for (const LoopMisclosure* l : paths[pi].loops) {
      const double m_mgon = u.Small(l->misclosure_rad);  // or arcsec
      const double s_mgon = u.Small(l->sigma_rad);
      const double w = s_mgon > 0.0 ? l->w : std::nan("");
      const int flagged = l->flagged ? 1 : 0;
      any_flag |= flagged != 0;
      const int no = set_no.count(l->set) ? set_no[l->set] : 0;
      o << no << " " << N(no + x_shift) << " " << N(m_mgon) << " " << N(s_mgon)
        << " " << N(w) << " " << flagged << " " << Column(l->set) << " "
        << Column(paths[pi].path) << "\n";
    }
    o << "\n\n";
    plot << (pi ? ", \\\n     ''" : "plot $DATA") << " index " << pi
         << " using 2:3:4 with yerrorbars pt 7 ps 1.1 lw 1.2 lc rgb '"
         << Colour(pi) << "' title "
         << Q(paths[pi].path + ": n " + std::to_string(st.count) + ", mean " +
              StrPrintf("%.2f", mean) + " " + u.small_unit + ", SD " +
              StrPrintf("%.2f", sd) + " " + u.small_unit);
  }
  plot << ", \\\n     0 with lines lc rgb 'black' lw 1 notitle";
  if (any_flag) {
    plot << ", \\\n     '' using 2:($6 > 0 ? $3 : 1/0) with points pt 12 "
            "ps 3 lw 2 lc rgb '#ff7f0e' title "
         << Q(StrPrintf("flagged: |w| > %.2f (family-wise α %g %%)", k, 5.0));
  } else {
    plot << ", \\\n     keyentry with points pt 12 ps 0 title "
         << Q(StrPrintf("none with |w| > %.2f (family-wise α %g %%)", k, 5.0));
  }
  PlotSpec spec;
  spec.name = "loops";
  spec.title = std::string("closed-loop misclosures per set (") +
               MethodName(r.method) + "), bars ±σ";
  spec.data = o.str();
  spec.commands = SetAxis(set_names) + "set ylabel 'loop misclosure (" +
                  std::string(u.small_unit) + ")'\n" +
                  "set offsets 0, 0, graph 0.05, graph 0.05\n"
                  "set key outside below vertical maxrows 4\n" +
                  plot.str();
  return WritePlot(dir, spec);
}

// allan.dat: the curves (block 0) and the read-outs (block 1).
std::string AllanData(const std::string& log_name, const AllanResult& r,
                      const std::string& ci) {
  std::ostringstream d;
  d << "# azt allan " << log_name
    << ": overlapping Allan deviation (deg/h) per gyro axis, paper Fig. 3\n"
    << "# confidence interval " << ci
    << " (chi-square of the equivalent degrees of freedom, white rate "
       "noise)\n"
    << "# block 0 columns: tau_s";
  for (const char* a : kAxisNames) {
    d << " adev_" << a << "_deg_per_h ci_low_" << a << "_deg_per_h ci_high_"
      << a << "_deg_per_h edf_" << a;
  }
  d << "\n";
  const std::size_t npts = r.axes[0].points.size();
  for (std::size_t i = 0; i < npts; ++i) {
    d << N(r.axes[0].points[i].tau_s);
    for (int a = 0; a < 3; ++a) {
      const AllanPoint& p = r.axes[a].points[i];
      d << " " << N(p.adev_deg_per_h) << " " << N(p.ci_low_deg_per_h) << " "
        << N(p.ci_high_deg_per_h) << " " << N(p.edf);
    }
    d << "\n";
  }
  d << "\n\n# block 1 (read-outs, one row per axis): axis_no arw_tau_s "
       "arw_deg_per_h_per_sqrt_hz adev_min_tau_s adev_min_deg_per_h "
       "bias_instability_deg_per_h (= adev_min / 0.664) "
       "bi_upper_bound (1: the curve still falls at its end)\n";
  for (int a = 0; a < 3; ++a) {
    const AllanAxisResult& x = r.axes[a];
    d << a << " " << N(x.arw_tau_s) << " " << N(x.arw_deg_per_h_per_sqrt_hz)
      << " " << N(x.bi_min_tau_s) << " " << N(x.adev_min_deg_per_h) << " "
      << N(x.bi_min_deg_per_h) << " " << (x.bi_min_at_grid_end ? 1 : 0) << "\n";
  }
  return d.str();
}

// Log-log axes of the Allan plots.
const char* const kAllanAxesSetup =
    "set logscale xy\nset format x '%g'\nset format y '%g'\n"
    "set autoscale xfix\n"
    "set xlabel 'averaging time τ (s)'\n"
    "set ylabel 'Allan deviation σ(τ) (deg/h)'\n"
    "set grid xtics ytics mxtics mytics\n";

// Overlay of the three axes.
PlotResult AllanOverlayPlot(const std::string& dir, const std::string& log_name,
                            const AllanResult& r, const std::string& ci,
                            const std::string& data) {
  std::ostringstream plot;
  plot << "set key top right\nplot ";
  for (int a = 0; a < 3; ++a) {
    const int c = 2 + 4 * a;
    const AllanAxisResult& x = r.axes[a];
    plot << (a ? ", \\\n     " : "") << (a ? "''" : "$DATA")
         << " index 0 using 1:" << c + 1 << ":" << c + 2
         << " with filledcurves fs transparent solid 0.2 noborder lc rgb '"
         << kAxisColours[a] << "' notitle, \\\n     '' index 0 using 1:" << c
         << " with linespoints pt 7 ps 0.5 lw 1.5 lc rgb '" << kAxisColours[a]
         << "' title "
         << Q(std::string(kAxisNames[a]) + ": ARW " +
              StrPrintf("%.4f", x.arw_deg_per_h_per_sqrt_hz) +
              " deg/h/√Hz, BI " + StrPrintf("%.4f", x.bi_min_deg_per_h) +
              " deg/h" + (x.bi_min_at_grid_end ? " (upper bound)" : ""));
  }
  plot << ", \\\n     keyentry with filledcurves fs transparent solid 0.3 "
          "lc rgb 'gray50' title "
       << Q("bands: " + ci + " confidence interval");
  PlotSpec spec;
  spec.name = "allan";
  spec.title = "Allan deviation of the gyros: " + log_name;
  spec.data = data;
  spec.commands = kAllanAxesSetup + plot.str();
  return WritePlot(dir, spec);
}

// One axis, with the read-outs drawn: the -1/2 line through the ARW at
// tau = 1 s (sigma = N / sqrt(tau), N in deg/h/sqrt(Hz) = deg/h sqrt(s))
// and the flat line at the Allan minimum, which is 0.664 BI for flicker
// noise (IEEE 952).
PlotResult AllanAxisPlot(const std::string& dir, const std::string& log_name,
                         const AllanResult& r, const std::string& ci, int a) {
  const AllanAxisResult& x = r.axes[a];
  const int c = 2 + 4 * a;
  const double arw = x.arw_deg_per_h_per_sqrt_hz;
  std::ostringstream plot;
  plot << "set key outside below left Left reverse vertical maxrows 6\n"
       << "arw = " << N(arw) << "\nadev_min = " << N(x.adev_min_deg_per_h)
       << "\n"
       << "plot $DATA index 0 using 1:" << c + 1 << ":" << c + 2
       << " with filledcurves fs transparent solid 0.25 noborder lc rgb '"
       << kAxisColours[a] << "' title " << Q(ci + " confidence interval")
       << ", \\\n     '' index 0 using 1:" << c
       << " with linespoints pt 7 ps 0.6 lw 1.5 lc rgb '" << kAxisColours[a]
       << "' title " << Q(std::string("σ(τ), gyro ") + kAxisNames[a])
       << ", \\\n     arw / sqrt(x) with lines dt 2 lw 1.5 lc rgb 'black' "
          "title "
       << Q("ARW N = σ(1 s) = " + StrPrintf("%.4f", arw) + " deg/h/√Hz (" +
            StrPrintf("%.5f", ArwDegPerHPerSqrtHzToDegPerSqrtH(arw)) +
            " deg/√h): slope −1/2 line N/√τ")
       << ", \\\n     adev_min with lines dt 4 lw 1.5 lc rgb '#ff7f0e' "
          "title "
       << Q("BI = σ_min / 0.664 = " + StrPrintf("%.4f", x.bi_min_deg_per_h) +
            " deg/h" + (x.bi_min_at_grid_end ? " (upper bound)" : "") +
            ": flat line at σ_min = " +
            StrPrintf("%.4f", x.adev_min_deg_per_h) +
            " deg/h, τ = " + StrPrintf("%g", x.bi_min_tau_s) + " s")
       << ", \\\n     '' index 1 every ::" << a << "::" << a
       << " using 2:3 with points pt 6 ps 2.5 lw 2 lc rgb 'black' title "
          "'ARW read-out (τ = 1 s)'"
       << ", \\\n     '' index 1 every ::" << a << "::" << a
       << " using 4:5 with points pt 4 ps 2.5 lw 2 lc rgb '#ff7f0e' title "
          "'Allan minimum'";
  PlotSpec spec;
  spec.name = std::string("allan_") + kAxisNames[a];
  spec.title = std::string("Allan deviation of gyro ") + kAxisNames[a] +
               ": " + log_name;
  spec.data_from = "allan";
  spec.height_px = 800;  // room for the key with the read-outs below
  spec.commands = kAllanAxesSetup + plot.str();
  return WritePlot(dir, spec);
}

// Welch PSD per axis (Fig. 4), the DC bin left out (log axis).
PlotResult PsdPlot(const std::string& dir, const std::string& log_name,
                   const PsdResult* psd, double psd_band_low_hz,
                   double psd_band_high_hz) {
  std::ostringstream p;
  p << "# azt allan " << log_name
    << ": Welch PSD of the gyros, paper Fig. 4 "
       "(without the DC and Nyquist bins)\n"
    << "# Hann window, 50 % overlap, " << psd->segments << " segments of "
    << psd->segment_length << " samples, f_s " << N(psd->sample_rate_hz)
    << " Hz; white rate noise: PSD = 2 ARW^2\n"
    << "# columns: frequency_hz";
  for (const char* a : kAxisNames) p << " psd_" << a << "_deg2_per_h2_per_hz";
  for (const char* a : kAxisNames)
    p << " asd_" << a << "_deg_per_h_per_sqrt_hz";
  p << "\n";
  // Bins 0 (DC, the segment mean removed) and L/2 (Nyquist, not doubled in
  // the one-sided convention of estimator/noise/psd.h, so half the white level)
  // are left out of the plot; the CSV of --psd has them.
  std::size_t k_end = psd->frequency_hz.size();
  if (psd->segment_length % 2 == 0 && k_end > 2) --k_end;
  for (std::size_t k = 1; k < k_end; ++k) {
    p << N(psd->frequency_hz[k]);
    for (int a = 0; a < 3; ++a)
      p << " " << N(psd->psd_deg2_per_h2_per_hz[a][k]);
    for (int a = 0; a < 3; ++a) {
      p << " " << N(psd->AmplitudeDegPerHPerSqrtHz(a, static_cast<int>(k)));
    }
    p << "\n";
  }
  std::ostringstream plot;
  plot << "set logscale xy\nset format x '%g'\nset format y '%g'\n"
       << "set autoscale xfix\n"
       << "set xlabel 'frequency (Hz)'\n"
       << "set ylabel 'PSD ((deg/h)²/Hz)'\n"
       << "set grid xtics ytics mxtics mytics\n"
       << "set key bottom left Left reverse\n"
       << "set arrow 1 from " << N(psd_band_low_hz) << ", graph 0 to "
       << N(psd_band_low_hz) << ", graph 1 nohead dt 3 lc rgb 'gray40'\n"
       << "set arrow 2 from " << N(psd_band_high_hz) << ", graph 0 to "
       << N(psd_band_high_hz) << ", graph 1 nohead dt 3 lc rgb 'gray40'\n";
  for (int a = 0; a < 3; ++a) {
    const double arw = psd->ArwFromBand(a, psd_band_low_hz, psd_band_high_hz);
    plot << (a ? ", \\\n     ''" : "plot $DATA") << " using 1:" << 2 + a
         << " with lines lw 1 lc rgb '" << kAxisColours[a] << "' title "
         << Q(std::string("gyro ") + kAxisNames[a]) << ", \\\n     "
         << N(2.0 * arw * arw) << " with lines dt 2 lw 1.5 lc rgb '"
         << kAxisColours[a] << "' title "
         << Q(std::string("white level of ") + kAxisNames[a] + " in " +
              StrPrintf("%g", psd_band_low_hz) + "–" +
              StrPrintf("%g", psd_band_high_hz) +
              " Hz: 2 ARW², ARW = " + StrPrintf("%.4f", arw) + " deg/h/√Hz");
  }
  PlotSpec spec;
  spec.name = "psd";
  spec.title = "power spectral density of the gyros: " + log_name;
  spec.data = p.str();
  spec.commands = plot.str();
  return WritePlot(dir, spec);
}

}  // namespace

void MakeOutputFolder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError(dir, 0,
                     "cannot create the output folder: " + ec.message());
  }
}

std::vector<PlotResult> WriteProcessPlots(const std::string& dir,
                                          const ProcessResult& r,
                                          const AngleFormat& units) {
  return {HeadingPlot(dir, r, units), OffsetsPlot(dir, r, units),
          LoopsPlot(dir, r, units)};
}

std::vector<PlotResult> WriteAllanPlots(
    const std::string& dir, const std::string& log_name, const AllanResult& r,
    double confidence_level, const PsdResult* psd, double psd_band_low_hz,
    double psd_band_high_hz) {
  const std::string ci = StrPrintf("%.1f %%", 100.0 * confidence_level);
  std::vector<PlotResult> plots = {
      AllanOverlayPlot(dir, log_name, r, ci, AllanData(log_name, r, ci))};
  for (int a = 0; a < 3; ++a) {
    plots.push_back(AllanAxisPlot(dir, log_name, r, ci, a));
  }
  if (psd != nullptr) {
    plots.push_back(
        PsdPlot(dir, log_name, psd, psd_band_low_hz, psd_band_high_hz));
  }
  return plots;
}

std::vector<PlotResult> WriteMonteCarloPlots(const std::string& dir,
                                             const std::string& scenario_name,
                                             const MonteCarloResult& r) {
  std::vector<PlotResult> plots;
  for (const MethodStats& m : r.methods) {
    const std::string method = MethodName(m.method);
    const std::vector<double>& e = m.errors_mgon;
    if (e.empty()) {
      PlotResult none;
      none.note = "no Monte Carlo plot for " + method + ": no transfer " +
                  "was processed";
      plots.push_back(none);
      continue;
    }
    const int n = static_cast<int>(e.size());
    const double mean = m.error.mean_mgon, sd = m.error.sd_mgon;
    const double sigma_pred = m.mean_predicted_sigma_mgon;
    // estimator/report/plot_data.h: every error and +-3.5 sigma of both normal
    // curves, sqrt(n) bins.
    const ErrorHistogram h = MakeErrorHistogram(e, mean, sd, sigma_pred);
    const double lo = h.low_mgon, hi = h.high_mgon, width = h.bin_width_mgon;
    const int bins = static_cast<int>(h.counts.size());
    const std::vector<int>& counts = h.counts;
    const std::string sigma_kind = m.method == Method::kBatch
                                       ? "predicted σ (batch covariance)"
                                       : "a priori σ (ARW and AC model)";
    std::ostringstream d;
    d << "# azt montecarlo '" << scenario_name << "', method " << method << ": "
      << r.runs << " runs, " << n
      << " transfers; error = estimated - true orientation offset (mgon)\n"
      << "# mean " << N(mean) << " mgon, SD " << N(sd) << " mgon; "
      << sigma_kind << " " << N(sigma_pred) << " mgon (mean over transfers)\n"
      << "# block 0 (histogram, " << bins << " bins of " << N(width)
      << " mgon): bin_center_mgon bin_low_mgon bin_high_mgon count\n";
    for (int b = 0; b < bins; ++b) {
      d << N(lo + (b + 0.5) * width) << " " << N(lo + b * width) << " "
        << N(lo + (b + 1) * width) << " " << counts[b] << "\n";
    }
    d << "\n\n# block 1 (normal densities scaled to counts per bin, n * "
         "width * pdf): error_mgon predicted_count empirical_count\n"
      << "# predicted: N(0, " << N(sigma_pred) << "), empirical: N(" << N(mean)
      << ", " << N(sd) << ")\n";
    constexpr int kCurvePoints = 241;
    for (int i = 0; i < kCurvePoints; ++i) {
      const double x = lo + (hi - lo) * i / (kCurvePoints - 1);
      const double pred = ExpectedCountPerBin(h, n, x, 0.0, sigma_pred);
      const double emp = ExpectedCountPerBin(h, n, x, mean, sd);
      d << N(x) << " " << N(pred) << " " << N(emp) << "\n";
    }
    d << "\n\n# block 2 (every error, run-major, in transfer order): "
         "error_mgon\n";
    for (double x : e) d << N(x) << "\n";

    std::ostringstream plot;
    plot << "set xlabel 'orientation-offset error: estimated − true (mgon)'\n"
         << "set ylabel 'transfers per bin'\n"
         << "set key top right\nset yrange [0:*]\n"
         << "set xrange [" << N(lo) << ":" << N(hi) << "]\n"
         << "set boxwidth " << N(width) << " absolute\n"
         << "set style fill solid 0.45 border rgb '#1f77b4'\n"
         << "plot $DATA index 0 using 1:4 with boxes lc rgb '#9ecae1' title "
         << Q("errors: " + std::to_string(n) + " transfers of " +
              std::to_string(r.runs) + " runs");
    if (sigma_pred > 0.0) {
      plot << ", \\\n     '' index 1 using 1:2 with lines lw 2 lc rgb "
              "'#d62728' title "
           << Q("N(0, " + StrPrintf("%.3f", sigma_pred) +
                " mgon): " + sigma_kind);
    }
    if (sd > 0.0) {
      plot << ", \\\n     '' index 1 using 1:3 with lines lw 2 dt 2 lc rgb "
              "'black' title "
           << Q("N(mean " + StrPrintf("%.3f", mean) + ", SD " +
                StrPrintf("%.3f", sd) + " mgon): empirical");
    }
    PlotSpec spec;
    spec.name = "montecarlo_" + method;
    spec.title = "Monte Carlo of '" + scenario_name + "': errors of " + method;
    spec.data = d.str();
    spec.commands = plot.str();
    plots.push_back(WritePlot(dir, spec));
  }
  return plots;
}

void ReportPlots(const std::string& verb, const std::string& dir,
                 const std::vector<PlotResult>& plots, std::ostream& err) {
  int images = 0, data = 0;
  for (const PlotResult& p : plots) {
    images += static_cast<int>(p.images.size());
    data += !p.script_path.empty();
  }
  if (images > 0) {
    err << "azt " << verb << ": " << images / 2 << " plot(s) (PNG, SVG) "
        << "with their data and gnuplot scripts in " << dir << "\n";
  }
  if (data > 0 && !GnuplotAvailable()) {
    err << "azt " << verb << ": note: gnuplot not found: the data "
        << "files (.dat) and scripts (.gp) are in " << dir
        << ", no images; install gnuplot-nox and run 'gnuplot NAME.gp' "
        << "there\n";
    return;
  }
  for (const PlotResult& p : plots) {
    if (!p.note.empty())
      err << "azt " << verb << ": note: " << p.note << "\n";
  }
}

}  // namespace cli
}  // namespace azt
