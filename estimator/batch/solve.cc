// One adjustment from build to diagnostics (adjustment.h): the Ceres solve
// with re-integration, the covariance and the determinability check, the
// residual rows for the group tests, the AC readings' w-tests, and the
// observability policy with the user's terms of an undetermined block.
#include <ceres/cost_function.h>
#include <ceres/solver.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "estimator/batch/adjustment.h"
#include "estimator/stats/baarda.h"
#include "estimator/stats/chi_square.h"
#include "models/angle.h"
#include "models/imu_noise.h"

namespace azt {
namespace batch {
namespace detail {

double Adjustment::SigmaOf(const double* v, int k) const {
  const int b = params.IndexOf(v);
  if (b < 0) return 0.0;
  const int off = cov.SelectedOffset(b);
  if (off < 0) return 0.0;
  const Eigen::MatrixXd& Q = cov.selected_covariance();
  return std::sqrt(std::max(0.0, Q(off + k, off + k)));
}

void SetWTest(double v, double delta0, double sigma_rad, AcDiagnostic* d) {
  d->residual_rad = v * sigma_rad;
  if (d->redundancy > 1e-9) {
    d->w = v / std::sqrt(d->redundancy);
    d->mdb_rad = delta0 * sigma_rad / std::sqrt(d->redundancy);
  } else {
    d->w = 0.0;
    d->mdb_rad = std::numeric_limits<double>::infinity();
  }
}

namespace {

// BatchOptions::covariance_threads, 0 resolved to the hardware threads.
int CovarianceThreads(const BatchOptions& opt) {
  if (opt.covariance_threads > 0) return opt.covariance_threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Solves, and re-integrates where bias / scale moved beyond the linear
// range of the pre-integration (up to 4 rounds).
void SolveAndReintegrate(const CampaignData& c, const BatchOptions& opt,
                         ceres::Problem* problem, Adjustment* adj) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = opt.max_iterations;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.num_threads = opt.num_threads;
  so.logging_type = ceres::SILENT;
  for (int round = 0; round < 4; ++round) {
    ceres::Solver::Summary summary;
    ceres::Solve(so, problem, &summary);
    if (!summary.IsSolutionUsable()) {
      Refuse(c, "the batch adjustment did not converge: " + summary.message);
    }
    bool again = false;
    const Eigen::Vector3d sc(adj->scale[0], adj->scale[1], adj->scale[2]);
    for (auto& sbp : adj->sets) {
      for (std::size_t k = 0; k < sbp->pre.size(); ++k) {
        const double* bk = sbp->BiasOf(k);
        const Eigen::Vector3d b(bk[0], bk[1], bk[2]);
        PreintegratedRotation& pre = sbp->pre[k];
        if (pre.Correction(b, sc).norm() > opt.reintegrate_threshold_rad) {
          pre = Preintegrate(sbp->data->samples, pre.begin, pre.end,
                             sbp->data->rate_hz, b, sc);
          again = true;
        }
      }
    }
    if (!again) break;
  }
}

// Sigma beyond which a block of this kind is undetermined (attitudes are
// not checked: infinity).
double MeaningfulSigma(ParameterKind kind) {
  switch (kind) {
    case ParameterKind::kAttitude:
      return std::numeric_limits<double>::infinity();
    case ParameterKind::kGyroScale:
      return kMeaningfulScaleSigma;
    case ParameterKind::kGyroBias:
    case ParameterKind::kBiasDrift:
      return kMeaningfulBiasSigmaRadPerS;
    case ParameterKind::kDelta:
    case ParameterKind::kEpsilon:
    case ParameterKind::kStation:
    case ParameterKind::kOccupation:
    case ParameterKind::kSettle:
      return kMeaningfulAngleSigmaRad;
    case ParameterKind::kSettleTau:
      return kMeaningfulSettleTauSigmaS;
  }
  return kMeaningfulAngleSigmaRad;
}

// Determinability: Jacobi scaling hides a column that is independent but
// tiny (eps at level poses: dA/d eps ~ tilt ~ 1e-9). A sigma beyond any
// physical meaning marks such a parameter as undetermined too.
void CheckDeterminability(const Adjustment& adj) {
  const Eigen::MatrixXd& Qs = adj.cov.selected_covariance();
  for (int b = 0; b < adj.params.size(); ++b) {
    const ParameterBlockInfo& blk = adj.params.info(b);
    const ParameterKind kind = adj.params.tag(b).kind;
    const int off = adj.cov.SelectedOffset(b);
    if (off < 0 || kind == ParameterKind::kAttitude) continue;
    const double bound = MeaningfulSigma(kind);
    for (int k = 0; k < blk.tangent_size; ++k) {
      const double sigma = std::sqrt(std::max(0.0, Qs(off + k, off + k)));
      if (!(sigma < bound)) {
        std::ostringstream m;
        m << "the data cannot determine " << blk.name
          << " (a-posteriori sigma " << sigma << " exceeds " << bound << ")";
        throw RankDeficiency{b, m.str()};
      }
    }
  }
}

// First row of each residual block: residual_ids order, each block's size.
std::map<ceres::ResidualBlockId, int> RowsOf(const ceres::Problem& problem,
                                             const Adjustment& adj) {
  std::map<ceres::ResidualBlockId, int> row_of;
  int row = 0;
  for (auto id : adj.residual_ids) {
    row_of[id] = row;
    row += problem.GetCostFunctionForResidualBlock(id)->num_residuals();
  }
  return row_of;
}

// The non-AC rows, tagged with their set, and each set's tangent
// parameters, for the group tests.
void CollectImuRows(const CampaignData& c, const ceres::Problem& problem,
                    const std::map<ceres::ResidualBlockId, int>& row_of,
                    Adjustment* adj) {
  std::set<ceres::ResidualBlockId> ac_ids;
  for (const AcRef& ref : adj->ac) ac_ids.insert(ref.id);
  adj->imu_rows.clear();
  adj->set_parameters.assign(c.sets.size(), 0);
  for (const auto& b : adj->params.infos()) {
    if (b.group >= 0 && b.group < static_cast<int>(c.sets.size()))
      adj->set_parameters[b.group] += b.tangent_size;
  }
  std::vector<double*> pbs;
  for (auto id : adj->residual_ids) {
    if (ac_ids.count(id)) continue;
    problem.GetParameterBlocksForResidualBlock(id, &pbs);
    int set = -1;
    for (double* pb : pbs) {
      const int b = adj->params.IndexOf(pb);
      if (b >= 0 && adj->params.info(b).group >= 0)
        set = adj->params.info(b).group;
    }
    const int row = row_of.at(id);
    const int nr = problem.GetCostFunctionForResidualBlock(id)->num_residuals();
    for (int k = 0; k < nr; ++k) {
      ResidualRow rr;
      rr.kind = ResidualGroupKind::kImuSet;
      rr.set = set;
      rr.v = adj->cov.residuals()[row + k];
      adj->imu_rows.push_back(rr);
    }
  }
}

// Each AC reading's redundancy, w and MDB, with its whitened Jacobian row
// and residual kept for RemoveReadingLinear.
void AcDiagnostics(const CampaignData& c, const BatchOptions& opt,
                   const std::map<ceres::ResidualBlockId, int>& row_of,
                   Adjustment* adj) {
  const double delta0 =
      BaardaNonCentrality(opt.alpha0_snooping, opt.beta_snooping);
  const Eigen::MatrixXd& Q = adj->cov.selected_covariance();
  const auto& J = adj->cov.jacobian();
  adj->diagnostics.clear();
  adj->ac_rows.clear();
  adj->ac_v.clear();
  for (const AcRef& ref : adj->ac) {
    const int row = row_of.at(ref.id);
    std::vector<std::pair<int, double>> a;  // selected index, value
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(J, row);
         it; ++it) {
      const int blk = adj->cov.ColumnBlock(static_cast<int>(it.col()));
      const int off = adj->cov.SelectedOffset(blk);
      CHECK_GE(off, 0) << "AC residual touches a non-selected block";
      a.emplace_back(
          off + adj->cov.ColumnOffsetInBlock(static_cast<int>(it.col())),
          it.value());
    }
    double q = 0.0;
    for (const auto& [i, ai] : a)
      for (const auto& [j, aj] : a) q += ai * Q(i, j) * aj;
    AcDiagnostic d;
    d.set = c.sets[ref.set].name;
    d.set_index = ref.set;
    d.observation = ref.index;
    d.station = ref.station;
    const AcObservation& obs = c.sets[ref.set].ac[ref.index];
    d.time_s = obs.time_s;
    d.source_file = obs.source_file;
    d.source_line = obs.source_line;
    d.sigma_rad = adj->AcSigmaRad(c, ref.station);
    const double v = adj->cov.residuals()[row];
    d.redundancy = std::max(0.0, 1.0 - q);
    SetWTest(v, delta0, d.sigma_rad, &d);
    adj->diagnostics.push_back(d);
    adj->ac_rows.push_back(std::move(a));
    adj->ac_v.push_back(v);
  }
}

// "t = a .. b s (file)" of a rest.
std::string Span(const SetData& s, const StaticPeriod& p) {
  std::ostringstream m;
  m << "t = " << p.t0_s << " .. " << p.t1_s << " s (" << s.imu_file << ")";
  return m.str();
}

// The readings of a rest, by station, with the first one's file:line.
std::string ReadingsOf(const SetData& s, int period) {
  std::map<std::string, int> count;
  std::string first;
  for (const AcObservation& a : s.ac) {
    if (a.period != period) continue;
    ++count[a.station];
    if (first.empty())
      first = a.source_file + ":" + std::to_string(a.source_line);
  }
  if (count.empty()) return std::string("no readings");
  std::string r;
  for (const auto& [st, n] : count)
    r += (r.empty() ? "" : ", ") + std::to_string(n) + " reading(s) of " + st;
  return r + " from " + first;
}

// An attitude state of a set in the user's terms: its rest or its ride.
std::string DescribeAttitude(const SetBlocks& sb, int state) {
  const SetData& s = *sb.data;
  const std::string& set = s.name;
  if (s.ac.empty()) {
    // Nothing ties the set's heading to a station: every attitude of
    // the set floats with it.
    return "the heading of set " + set + " (" + s.imu_file +
           "): the set has no TPS readings left. Likely cause: all its "
           "readings excluded (campaign exclude: by station or reading) "
           "or its TPS file empty; exclude the whole set ({set: " + set +
           ", reason: ...}) or give its readings";
  }
  const int P = static_cast<int>(sb.period_state.size());
  for (int p = 0; p < P; ++p) {
    if (sb.period_state[p] == state) {
      return "the attitude of set " + set + " in rest " +
             std::to_string(p + 1) + ", " + Span(s, s.static_periods[p]) +
             ", " + ReadingsOf(s, p) +
             ". Likely cause: readings in this rest that contradict each "
             "other or the rest's own gyro and accelerometer data (face-II "
             "readings not reduced, readings of two stations, angles in "
             "degrees, a gyro in the wrong unit or with a flipped axis) "
             "or a rest too short to level; check these readings and the "
             "rest's static interval";
    }
    if (p + 1 < P && sb.period_state[p] < state &&
        state < sb.period_state[p + 1]) {
      return "the attitude of set " + set + " during the ride from rest " +
             std::to_string(p + 1) + " (" + Span(s, s.static_periods[p]) +
             ") to rest " + std::to_string(p + 2) + " (" +
             Span(s, s.static_periods[p + 1]) +
             "). Likely cause: a gap or broken samples in the IMU log "
             "during the ride, or static intervals that cut the ride; "
             "check the log and static_intervals";
    }
  }
  return "an attitude of set " + set;
}

// A station's orientation in the user's terms: the sets that read it.
std::string DescribeStation(const CampaignData& c,
                            const std::string& station) {
  std::string sets;
  for (const SetData& s : c.sets)
    for (const AcObservation& a : s.ac)
      if (a.station == station) {
        if (sets.find(s.name) == std::string::npos)
          sets += (sets.empty() ? "" : ", ") + s.name;
      }
  return "the orientation of station " + station + " (read in " +
         (sets.empty() ? std::string("no set") : "sets " + sets) +
         "). Likely cause: no transfer connects it to a known station; give "
         "its orientation_gon, or readings of it in a set that also reads "
         "a known station";
}

// A parameter block named in the user's terms: which set, which rest
// (time span, IMU file, the readings in it) or ride, which station, with
// the likely cause of its being undetermined (estimator errors must never
// name only 'attitude_set02#0').
std::string DescribeBlock(const CampaignData& c, const Adjustment& adj,
                          int block) {
  const ParameterTag& tag = adj.params.tag(block);
  switch (tag.kind) {
    case ParameterKind::kAttitude:
      for (const auto& sbp : adj.sets)
        if (sbp->set_index == tag.set) return DescribeAttitude(*sbp, tag.index);
      break;
    case ParameterKind::kGyroBias:
    case ParameterKind::kBiasDrift:
      return "the gyro bias of set " + c.sets[tag.set].name +
             ". Likely cause: rests too short or too few to separate the bias "
             "from the earth rate; give longer rests, or "
             "processing.bias_drift: constant";
    case ParameterKind::kStation:
    case ParameterKind::kOccupation:
      return DescribeStation(c, tag.station);
    case ParameterKind::kDelta:
      return "the IMU-to-GAP1 offset delta. Likely cause: no known station is "
             "read; give a known station's orientation_gon, or "
             "imu_to_gap1_offset_gon as a number";
    case ParameterKind::kSettle:
    case ParameterKind::kSettleTau:
      return "the settle of rest " + std::to_string(tag.index + 1) +
             " of set " + c.sets[tag.set].name +
             " (docs/rests.md). Likely cause: the rest is too short after "
             "its settle; give it longer rests, or hand-given "
             "static_intervals";
    case ParameterKind::kEpsilon:
    case ParameterKind::kGyroScale:
      break;
  }
  return "'" + adj.params.info(block).name + "'";
}

}  // namespace

void Solve(const CampaignData& c, const BatchOptions& opt, const Spec& spec,
           Adjustment* adj) {
  UsesBiasDrift(c, opt);  // refuses a Gauss-Markov model without BI, tau_c
  const double arw =
      ArwDegPerHPerSqrtHzToRadPerSqrtS(c.imu.arw_deg_per_h_per_sqrt_hz);
  if (!(arw > 0.0)) Refuse(c, "imu.arw_deg_per_h_per_sqrt_hz must be > 0");
  if (!(c.ac_sigma_rad > 0.0)) Refuse(c, "tps.ac_sigma_mgon must be > 0");

  // Initial values and states.
  InitialCalibration(c, spec, adj);
  for (int si : spec.sets)
    adj->sets.push_back(BuildSetStates(c, opt, spec, *adj, si));
  InitialOrientations(c, spec, adj);

  // The problem.
  ceres::Problem::Options popt;
  popt.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(popt);
  adj->ac.clear();
  adj->residual_ids.clear();
  AddParameterBlocks(c, spec, &problem, adj);
  AddResidualBlocks(c, opt, spec, &problem, adj);
  SolveAndReintegrate(c, opt, &problem, adj);

  // Covariance and diagnostics.
  std::string error;
  int deficient = -1;
  adj->cov.set_num_threads(CovarianceThreads(opt));
  if (!adj->cov.Compute(&problem, adj->params.infos(), adj->residual_ids,
                        opt.rank_tolerance, &error, &deficient)) {
    throw RankDeficiency{deficient, error};
  }
  CheckDeterminability(*adj);
  adj->omega = 0.0;
  for (double r : adj->cov.residuals()) adj->omega += r * r;
  adj->num_residuals = static_cast<int>(adj->cov.residuals().size());
  adj->num_parameters = 0;
  for (const auto& b : adj->params.infos()) adj->num_parameters += b.tangent_size;
  const auto row_of = RowsOf(problem, *adj);
  CollectImuRows(c, problem, row_of, adj);
  AcDiagnostics(c, opt, row_of, adj);
}

void SolveWithPolicy(const CampaignData& c, const BatchOptions& opt,
                     Spec spec, std::unique_ptr<Adjustment>* out,
                     std::vector<std::string>* messages) {
  for (int attempt = 0; attempt < 4; ++attempt) {
    auto adj = std::make_unique<Adjustment>();
    try {
      Solve(c, opt, spec, adj.get());
      *out = std::move(adj);
      return;
    } catch (const RankDeficiency& e) {
      const bool known = e.block >= 0;
      const ParameterKind kind =
          known ? adj->params.tag(e.block).kind : ParameterKind::kAttitude;
      const std::string name = known ? adj->params.info(e.block).name
                                     : std::string("the adjustment");
      // delta undetermined while eps is free: with all readings at one
      // attitude dA/d(eps) is a fixed multiple of dA/d(delta), the two are
      // confounded; eps is the one the poses fail to see.
      if (known &&
          (kind == ParameterKind::kEpsilon || kind == ParameterKind::kDelta) &&
          spec.estimate_epsilon) {
        spec.estimate_epsilon = false;
        messages->push_back(
            "epsilon (IMU-to-GAP1 tilt) is not observable from these data "
            "(level poses); "
            "fixed at " +
            std::to_string(RadToMgon(spec.epsilon0_rad)) + " mgon");
        continue;
      }
      if (known && kind == ParameterKind::kGyroScale && spec.estimate_scale) {
        spec.estimate_scale = false;
        messages->push_back(
            "gyro scale factors are not observable from these data (no large "
            "rotations "
            "against known directions); fixed at their prior values");
        continue;
      }
      // The user's terms first; the numbers behind it without the
      // internal parameter name.
      std::string detail = e.what;
      for (std::size_t at = detail.find(name);
           !name.empty() && at != std::string::npos;
           at = detail.find(name, at + 2))
        detail.replace(at, name.size(), "it");
      const std::string what =
          known ? DescribeBlock(c, *adj, e.block) : "'" + name + "'";
      Refuse(c, "the batch adjustment cannot determine " + what + " (" +
                    detail + ")");
    }
  }
  Refuse(c, "the batch adjustment could not settle its observability");
}

}  // namespace detail
}  // namespace batch
}  // namespace azt
