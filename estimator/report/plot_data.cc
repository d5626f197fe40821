#include "estimator/report/plot_data.h"

#include <algorithm>
#include <cmath>

#include "models/angle.h"

namespace azt {

std::vector<const TransferResult*> TransfersOfDirection(
    const ProcessResult& r, const std::string& from, const std::string& to) {
  std::vector<const TransferResult*> out;
  for (const TransferResult& t : r.transfers) {
    if (t.from == from && t.to == to) out.push_back(&t);
  }
  return out;
}

DirectionResiduals ComputeDirectionResiduals(
    const std::vector<const TransferResult*>& transfers, double reference_rad) {
  const std::size_t n_all = transfers.size();
  DirectionResiduals d;
  d.flagged.assign(n_all, false);
  d.residual_mgon.assign(n_all, 0.0);
  d.w.assign(n_all, std::nan(""));
  std::vector<double> x_mgon(n_all);
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < n_all; ++i) {
    const TransferResult& t = *transfers[i];
    x_mgon[i] =
        RadToMgon(AngleDifferenceRad(t.orientation_offset_rad, reference_rad));
    d.flagged[i] = t.flagged;
    if (t.w_tested) d.w[i] = t.w;
    if (!t.flagged) {
      sum += x_mgon[i];
      ++n;
    }
  }
  const double mean_mgon = n > 0 ? sum / n : 0.0;
  double ss = 0.0;
  for (std::size_t i = 0; i < n_all; ++i) {
    d.residual_mgon[i] = x_mgon[i] - mean_mgon;
    if (!d.flagged[i]) ss += d.residual_mgon[i] * d.residual_mgon[i];
  }
  d.mean_rad = reference_rad + MgonToRad(mean_mgon);
  d.accepted = n;
  d.sd_mgon = n >= 2 ? std::sqrt(ss / (n - 1)) : 0.0;
  return d;
}

std::vector<LoopPath> LoopsByPath(const std::vector<LoopMisclosure>& loops) {
  std::vector<LoopPath> paths;
  for (const LoopMisclosure& l : loops) {
    std::string p;
    for (std::size_t i = 0; i < l.stations.size(); ++i) {
      p += (i ? "-" : "") + l.stations[i];
    }
    auto it = std::find_if(paths.begin(), paths.end(),
                           [&p](const LoopPath& x) { return x.path == p; });
    if (it == paths.end()) {
      paths.push_back({p, {}});
      it = paths.end() - 1;
    }
    it->loops.push_back(&l);
  }
  return paths;
}

MisclosureStats ComputeMisclosureStats(
    const std::vector<const LoopMisclosure*>& loops) {
  MisclosureStats s;
  s.count = static_cast<int>(loops.size());
  if (loops.empty()) return s;
  double sum = 0.0;
  for (const LoopMisclosure* l : loops) sum += l->misclosure_rad;
  s.mean_rad = sum / static_cast<double>(loops.size());
  if (loops.size() > 1) {
    double ss = 0.0;
    for (const LoopMisclosure* l : loops) {
      ss += (l->misclosure_rad - s.mean_rad) * (l->misclosure_rad - s.mean_rad);
    }
    s.sd_rad = std::sqrt(ss / static_cast<double>(loops.size() - 1));
  }
  return s;
}

double StandardNormalPdf(double z) {
  return std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi);
}

double NormalPdf(double x, double mean, double sd) {
  return StandardNormalPdf((x - mean) / sd) / sd;
}

ErrorHistogram MakeErrorHistogram(const std::vector<double>& errors_mgon,
                                  double mean_mgon, double sd_mgon,
                                  double sigma_predicted_mgon) {
  const std::vector<double>& e = errors_mgon;
  double lo = *std::min_element(e.begin(), e.end());
  double hi = *std::max_element(e.begin(), e.end());
  if (sd_mgon > 0.0) {
    lo = std::min(lo, mean_mgon - 3.5 * sd_mgon);
    hi = std::max(hi, mean_mgon + 3.5 * sd_mgon);
  }
  if (sigma_predicted_mgon > 0.0) {
    lo = std::min(lo, -3.5 * sigma_predicted_mgon);
    hi = std::max(hi, 3.5 * sigma_predicted_mgon);
  }
  if (!(hi > lo)) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double n = static_cast<double>(e.size());
  const int bins =
      std::max(5, std::min(50, static_cast<int>(std::lround(std::sqrt(n)))));
  ErrorHistogram h;
  h.low_mgon = lo;
  h.high_mgon = hi;
  h.bin_width_mgon = (hi - lo) / bins;
  h.counts.assign(static_cast<std::size_t>(bins), 0);
  for (double x : e) {
    const int b = static_cast<int>(std::floor((x - lo) / h.bin_width_mgon));
    ++h.counts[static_cast<std::size_t>(std::max(0, std::min(bins - 1, b)))];
  }
  return h;
}

double ExpectedCountPerBin(const ErrorHistogram& h, int n, double x,
                           double mean, double sd) {
  if (!(sd > 0.0)) return std::nan("");
  return n * h.bin_width_mgon * StandardNormalPdf((x - mean) / sd) / sd;
}

}  // namespace azt
