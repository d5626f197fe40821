// Variance component estimation of the joint adjustment (adjustment.h,
// BatchOptions::variance_components).
//
// Groups: the AC readings of each station, and the IMU rows (gyro
// intervals, levelling, each set's bias prior and drift chain: everything
// weighted by the IMU's noise model). Foerstner's estimator of a group's
// variance factor at the current weights is
//   f_g' = Omega_g / r_g,  Omega_g = sum of its squared whitened residuals,
//                          r_g = sum of its redundancy numbers,
// and the weights are divided by it until every f_g' is within the
// tolerance of 1 (the iteration converges to Helmert's / the REML
// solution). The AC groups' r_g are the readings' redundancy numbers; the
// IMU group's is the exact total less theirs, r_imu = n - u - sum r_AC,
// which also holds the campaign priors (scale, calibration file, weighted
// datum: a handful of rows among thousands, kept at factor 1). The sigma
// of an estimated factor is f sqrt(2 / r_g) (the variance of a chi^2 over
// r_g degrees of freedom). A group with r_g < 1 is not estimated (f = 1).
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "estimator/batch/adjustment.h"

namespace azt {
namespace batch {
namespace detail {
namespace {

struct GroupSums {
  int n = 0;
  double omega = 0.0;
  double r = 0.0;
};

// Omega_g and r_g of every AC station and of the IMU rows at the weights
// the adjustment used.
void SumGroups(const Adjustment& adj, std::map<std::string, GroupSums>* ac,
               GroupSums* imu) {
  ac->clear();
  double r_ac = 0.0;
  for (std::size_t k = 0; k < adj.diagnostics.size(); ++k) {
    GroupSums& g = (*ac)[adj.diagnostics[k].station];
    const double v = adj.ac_v[k];
    ++g.n;
    g.omega += v * v;
    g.r += adj.diagnostics[k].redundancy;
    r_ac += adj.diagnostics[k].redundancy;
  }
  *imu = GroupSums();
  for (const ResidualRow& row : adj.imu_rows) {
    ++imu->n;
    imu->omega += row.v * row.v;
  }
  imu->r = std::max(
      0.0, static_cast<double>(adj.num_residuals - adj.num_parameters) - r_ac);
}

// One update of the factors in *spec; returns the largest |ratio - 1|.
double UpdateFactors(const Adjustment& adj, Spec* spec) {
  std::map<std::string, GroupSums> ac;
  GroupSums imu;
  SumGroups(adj, &ac, &imu);
  double worst = 0.0;
  for (const auto& [station, g] : ac) {
    if (g.r < 1.0) continue;
    const double ratio = g.omega / g.r;
    const double f = spec->ac_variance_factor.count(station)
                         ? spec->ac_variance_factor.at(station)
                         : 1.0;
    spec->ac_variance_factor[station] = f * ratio;
    worst = std::max(worst, std::fabs(ratio - 1.0));
  }
  if (imu.r >= 1.0) {
    const double ratio = imu.omega / imu.r;
    spec->imu_variance_factor *= ratio;
    worst = std::max(worst, std::fabs(ratio - 1.0));
  }
  return worst;
}

void ReportComponents(const Adjustment& adj, const Spec& spec,
                      BatchResult* res) {
  std::map<std::string, GroupSums> ac;
  GroupSums imu;
  SumGroups(adj, &ac, &imu);
  res->variance_components.clear();
  auto add = [&](const std::string& group, const std::string& station,
                 const GroupSums& g, double factor) {
    VarianceComponent vc;
    vc.group = group;
    vc.station = station;
    vc.residuals = g.n;
    vc.redundancy = g.r;
    vc.estimated = g.r >= 1.0;
    vc.factor = vc.estimated ? factor : 1.0;
    vc.sigma = vc.estimated ? factor * std::sqrt(2.0 / g.r) : 0.0;
    res->variance_components.push_back(vc);
  };
  for (const auto& [station, g] : ac) {
    const auto it = spec.ac_variance_factor.find(station);
    add("ac", station, g,
        it == spec.ac_variance_factor.end() ? 1.0 : it->second);
  }
  add("imu", "", imu, spec.imu_variance_factor);
}

}  // namespace

void EstimateVarianceComponents(const CampaignData& c, const BatchOptions& opt,
                                Spec* joint, std::unique_ptr<Adjustment>* adj,
                                BatchResult* res) {
  res->variance_components_converged = false;
  int it = 0;
  for (; it < opt.variance_component_iterations; ++it) {
    Spec next = *joint;
    const double worst = UpdateFactors(**adj, &next);
    if (worst < opt.variance_component_tolerance) {
      res->variance_components_converged = true;
      break;
    }
    *joint = next;
    std::vector<std::string> messages;
    SolveWithPolicy(c, opt, *joint, adj, &messages);
    for (const std::string& m : messages)
      if (std::find(res->messages.begin(), res->messages.end(), m) ==
          res->messages.end())
        res->messages.push_back(m);
  }
  res->variance_component_iterations = it;
  ReportComponents(**adj, *joint, res);
  std::ostringstream m;
  m << "variance components (Foerstner, iterated): " << it
    << " re-adjustment(s), "
    << (res->variance_components_converged ? "converged"
                                           : "NOT converged")
    << " (tolerance " << opt.variance_component_tolerance << ")";
  res->messages.push_back(m.str());
}

}  // namespace detail
}  // namespace batch
}  // namespace azt
