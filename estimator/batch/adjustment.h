// Internal to the batch adjustment (problem.h; not installed): what one
// adjustment solves for, its states and blocks, and the steps that build,
// solve and read it. The code is split by topic:
//   states.cc     a set's states: rests, the knot grid of the rides (with
//                 knots at the epochs of readings in a ride, the knot
//                 chain), dead-reckoned initial values, bias segments;
//   residuals.cc  initial calibration and orientations, the parameter
//                 blocks (with their kinds, parameters.h) and the residual
//                 blocks;
//   solve.cc      the solve with re-integration, the covariance and its
//                 determinability check, the AC diagnostics, the
//                 observability policy and the user's terms of a block;
//   snooping.cc   data snooping: the test loop, the exact removal of a
//                 reading from the linearised adjustment, group rescaling;
//   variance_components.cc  the iterated variance component estimation;
//   results.cc    BatchResult out of the joint adjustment, the model tests,
//                 the per-ride transfers (one per-occupation adjustment);
//   problem.cc    the public entry points: checks, the joint adjustment's
//                 spec, RunBatchOnRests and the knot chain of RunBatch.
#ifndef AZT_ESTIMATOR_BATCH_ADJUSTMENT_H_
#define AZT_ESTIMATOR_BATCH_ADJUSTMENT_H_

#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <deque>
#include <future>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "estimator/batch/covariance.h"
#include "estimator/batch/parameters.h"
#include "estimator/batch/preintegration.h"
#include "estimator/batch/problem.h"
#include "estimator/motion_detection.h"
#include "models/rotation.h"

namespace azt {
namespace batch {
namespace detail {

using Quat = std::array<double, 4>;  // x y z w

inline Quat ToArray(const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond n = q.normalized();
  return {n.x(), n.y(), n.z(), n.w()};
}
inline Eigen::Quaterniond ToQuat(const Quat& a) {
  return Eigen::Quaterniond(a[3], a[0], a[1], a[2]);
}

// What one adjustment solves for (joint campaign, or one set alone).
struct Spec {
  std::vector<int> sets;
  bool per_occupation =
      false;  // one orientation per static period with readings
  // per_occupation: the occupations (set, period) held fixed as the gauge
  // (at their known orientation, else their initial value); empty: the
  // first in (set, period) order.
  std::set<std::pair<int, int>> gauges;
  bool IsGauge(const std::pair<int, int>& occupation, bool first) const {
    return gauges.empty() ? first : gauges.count(occupation) > 0;
  }
  bool estimate_delta = false, estimate_epsilon = false;
  double delta0_rad = 0.0, epsilon0_rad = 0.0;
  double delta_prior_sigma_rad = 0.0, epsilon_prior_sigma_rad = 0.0;
  bool estimate_scale = false;
  Eigen::Vector3d scale0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale_prior_sigma = Eigen::Vector3d::Zero();  // 0: no prior
  std::array<bool, 3> scale_fixed = {false, false, false};  // per case axis
  const CalibrationPrior* prior = nullptr;  // calibration file, or none
  std::set<std::pair<int, int>> excluded;  // (set, ac index)
  bool Used(int set, int reading) const {
    return !excluded.count({set, reading});
  }
  // Variance components (variance_components.cc): factors of the
  // a-priori variances of the AC readings per station and of the IMU rows
  // (gyro intervals, levelling, bias prior and drift chain); 1: a-priori.
  double imu_variance_factor = 1.0;
  std::map<std::string, double> ac_variance_factor;
  // sigma multipliers: sqrt of the factors.
  double AcSigmaScale(const std::string& station) const {
    const auto it = ac_variance_factor.find(station);
    return it == ac_variance_factor.end() ? 1.0 : std::sqrt(it->second);
  }
  double ImuSigmaScale() const { return std::sqrt(imu_variance_factor); }
  // A field added here is compared in SameAdjustment.
};

// Whether two specs define the same adjustment (every field equal).
inline bool SameAdjustment(const Spec& a, const Spec& b) {
  return a.sets == b.sets && a.per_occupation == b.per_occupation &&
         a.gauges == b.gauges && a.estimate_delta == b.estimate_delta &&
         a.estimate_epsilon == b.estimate_epsilon &&
         a.delta0_rad == b.delta0_rad && a.epsilon0_rad == b.epsilon0_rad &&
         a.delta_prior_sigma_rad == b.delta_prior_sigma_rad &&
         a.epsilon_prior_sigma_rad == b.epsilon_prior_sigma_rad &&
         a.estimate_scale == b.estimate_scale && a.scale0 == b.scale0 &&
         a.scale_prior_sigma == b.scale_prior_sigma &&
         a.scale_fixed == b.scale_fixed && a.prior == b.prior &&
         a.excluded == b.excluded &&
         a.imu_variance_factor == b.imu_variance_factor &&
         a.ac_variance_factor == b.ac_variance_factor;
}

struct SetBlocks {
  int set_index = -1;
  const SetData* data = nullptr;
  std::vector<Quat> q;            // states
  std::vector<int> period_state;  // static period -> state
  // AC reading -> state: its rest's, or a knot at its epoch (knot chain).
  std::vector<int> ac_state;
  std::array<double, 3> bias{};
  std::deque<PreintegratedRotation> pre;
  std::vector<std::pair<int, int>> pre_states;  // from, to
  std::vector<Eigen::Vector3d> pre_omega_in_n;  // per pre: mean omega_in_n
  // Gauss-Markov drift: bias of each segment, its mid time, and the
  // segment of each pre interval (empty: the constant bias `bias`).
  std::deque<std::array<double, 3>> bias_nodes;
  std::vector<double> node_t_s;
  std::vector<int> pre_node;
  // Settle model (settle.h): per static period its settle block (-1:
  // none); each block's theta_b (rad, body), t0 (s) and tau (s), the last
  // estimated with theta (its start: the detection's fit).
  std::vector<int> period_settle;
  std::deque<std::array<double, 3>> settle_theta;
  std::vector<double> settle_t0_s;
  std::deque<double> settle_tau_s;
  double SettleG(int block, double t_s) const {
    return std::exp(-(t_s - settle_t0_s[block]) / settle_tau_s[block]);
  }
  double* BiasOf(std::size_t k) {
    return pre_node.empty() ? bias.data() : bias_nodes[pre_node[k]].data();
  }
};

struct AcRef {
  int set = -1, index = -1;
  ceres::ResidualBlockId id = nullptr;
  double* orientation = nullptr;
  std::string station;
};

struct Adjustment {
  std::vector<std::unique_ptr<SetBlocks>> sets;
  double delta = 0.0, epsilon = 0.0;
  std::array<double, 3> scale{};
  std::vector<int> scale_axes;  // estimated case axes, in tangent order
  std::unique_ptr<ceres::Manifold> scale_manifold;  // when some are fixed
  std::map<std::string, double> station_values;      // joint
  // Whether a station's value is initialised (known, or from a reading).
  std::map<std::string, bool> station_init;
  std::map<std::pair<int, int>, double> occupation;  // (set, period)
  std::vector<AcRef> ac;
  std::vector<ceres::ResidualBlockId> residual_ids;  // covariance row order
  std::vector<std::string> messages;
  // The AC sigma multiplier of each station (Spec::AcSigmaScale) used.
  std::map<std::string, double> ac_sigma_scale;
  double AcSigmaRad(const CampaignData& c, const std::string& station) const {
    const auto it = ac_sigma_scale.find(station);
    return c.ac_sigma_rad * (it == ac_sigma_scale.end() ? 1.0 : it->second);
  }
  // Results.
  NormalMatrixCovariance cov;
  ParameterRegistry params;  // variable blocks, covariance column order
  double omega = 0.0;
  int num_residuals = 0, num_parameters = 0;
  std::vector<AcDiagnostic> diagnostics;
  // Per diagnostic: the whitened Jacobian row (selected index, value) and
  // the whitened residual, for removing the reading (RemoveReadingLinear).
  std::vector<std::vector<std::pair<int, double>>> ac_rows;
  std::vector<double> ac_v;
  // The non-AC residual rows (gyro, levelling, priors) with their set, and
  // the tangent parameters of each set, for the group tests
  // (model_tests.h).
  std::vector<ResidualRow> imu_rows;
  std::vector<int> set_parameters;
  // A-posteriori sigma of tangent component k of the block holding `v`;
  // 0 when the block is constant or not selected.
  double SigmaOf(const double* v, int k) const;
};

// Sigmas beyond which an estimate carries no information: an angle known to
// worse than 0.5 rad (32 gon), a scale factor to worse than 1 %, a bias to
// worse than 1e-3 rad/s (206 deg/h, beyond any FOG's switch-on range), a
// settle's time constant to worse than the longest one it may have
// (motion_detection.h).
constexpr double kMeaningfulAngleSigmaRad = 0.5;
constexpr double kMeaningfulScaleSigma = 0.01;
constexpr double kMeaningfulBiasSigmaRadPerS = 1e-3;
constexpr double kMeaningfulSettleTauSigmaS = kSettleMaxTauS;

// Thrown by Solve when the normal matrix is rank-deficient.
struct RankDeficiency {
  int block;  // index into Adjustment::params, -1 when unknown
  std::string what;
};

[[noreturn]] void Refuse(const CampaignData& c, const std::string& what);

// states.cc
const StationPrior* FindStation(const CampaignData& c,
                                const std::string& name);
double GyrocompassHeading(const SetData& s, const StaticPeriod& p);
Eigen::Vector3d MeanAccel(const SetData& s, const StaticPeriod& p);
// The states, pre-integrated intervals and bias segments of set `set`,
// initialised by levelling, a reading at an initialised station (else
// gyrocompassing) and dead reckoning.
std::unique_ptr<SetBlocks> BuildSetStates(const CampaignData& c,
                                          const BatchOptions& opt,
                                          const Spec& spec,
                                          const Adjustment& adj, int set);

// residuals.cc
// delta, epsilon, scale and the stations' initial values.
void InitialCalibration(const CampaignData& c, const Spec& spec,
                        Adjustment* adj);
// Occupations (a set alone) and the stations not yet initialised, from the
// initial attitudes.
void InitialOrientations(const CampaignData& c, const Spec& spec,
                         Adjustment* adj);
void AddParameterBlocks(const CampaignData& c, const Spec& spec,
                        ceres::Problem* problem, Adjustment* adj);
void AddResidualBlocks(const CampaignData& c, const BatchOptions& opt,
                       const Spec& spec, ceres::Problem* problem,
                       Adjustment* adj);

// solve.cc
// Builds, initialises and solves one adjustment; throws RankDeficiency.
void Solve(const CampaignData& c, const BatchOptions& opt, const Spec& spec,
           Adjustment* adj);
// Solve with the observability policy: eps and scale are fixed with a
// message where the data cannot determine them; anything else is refused.
void SolveWithPolicy(const CampaignData& c, const BatchOptions& opt,
                     Spec spec, std::unique_ptr<Adjustment>* out,
                     std::vector<std::string>* messages);
// w and MDB of a diagnostic from its whitened residual v and redundancy.
void SetWTest(double v, double delta0, double sigma_rad, AcDiagnostic* d);

// snooping.cc
// Iterative data snooping on the joint adjustment (solves it first):
// removes the worst reading while |w| exceeds its critical value k_crit,
// under the stop rule (model_tests.h); fills res->outliers,
// res->snooping_stop and joint->excluded.
std::unique_ptr<Adjustment> SolveWithSnooping(const CampaignData& c,
                                              const BatchOptions& opt,
                                              double k_crit, Spec* joint,
                                              BatchResult* res);
Eigen::MatrixXd CovarianceWithAcGroupsRescaled(
    const Adjustment& adj,
    const std::map<std::string, double>& variance_factor_by_station);

// variance_components.cc
// Iterated variance component estimation on the joint adjustment `*adj`
// (BatchOptions::variance_components): sets the factors in *joint,
// re-solves until they settle, replaces *adj by the final adjustment and
// fills res->variance_components.
void EstimateVarianceComponents(const CampaignData& c, const BatchOptions& opt,
                                Spec* joint, std::unique_ptr<Adjustment>* adj,
                                BatchResult* res);

// results.cc
// Calibration, stations, sets, covariance report, diagnostics and the
// global test of the joint adjustment.
void ExtractJointResults(const CampaignData& c, const BatchOptions& opt,
                         const Adjustment& adj, BatchResult* res);
// Group tests (and the per-group rescaled sigmas of the stations) and the
// occupations left without readings; returns the AC groups rescaled.
std::map<std::string, double> RunJointModelTests(const CampaignData& c,
                                                 const BatchOptions& opt,
                                                 const Spec& joint,
                                                 const Adjustment& adj,
                                                 BatchResult* res);
// The per-ride adjustment: all sets with one orientation per occupation
// (no station ties, one occupation held as the gauge) and the calibration
// treated as in the joint adjustment `joint`, solved; with the spec it
// solved and its observability messages.
struct PerRideSolve {
  Spec spec;
  std::unique_ptr<Adjustment> adjustment;
  std::vector<std::string> messages;
};
PerRideSolve SolvePerRide(const CampaignData& c, const BatchOptions& opt,
                          const Spec& joint);
// The per-ride transfers o_end - o_start and their full covariance
// (cross-set correlations through the shared calibration included) from
// the per-ride adjustment of the final joint spec. `early`, when valid,
// is that adjustment solved beforehand (on another thread) from the spec
// the joint adjustment started with: used when the two specs are the
// same, else solved again; either way the same bits.
void PerRideTransfers(const CampaignData& c, const BatchOptions& opt,
                      const Spec& joint,
                      const std::map<std::string, double>& per_group,
                      std::future<PerRideSolve>* early, BatchResult* res);
// SetEstimate's heading tracks of res->sets (the joint results): one set
// after another on this thread while `early` (when valid) is still being
// solved on the other core, the rest on two threads. The same bits on any
// threads.
void HeadingTracks(const CampaignData& c, std::future<PerRideSolve>* early,
                   BatchResult* res);

}  // namespace detail
}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_ADJUSTMENT_H_
