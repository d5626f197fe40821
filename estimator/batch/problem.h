// Ceres batch adjustment of an azimuth-transfer campaign (issue 5).
//
// DESIGN (why it is built this way)
//
// States. The attitude q_n_b (NED, forward-right-down body) is
//  * ONE quaternion per static period: at rest the attitude does not change
//    relative to the earth, so the whole period is a single state and the
//    angle random walk accumulated while aligning never enters a transfer
//    (this is the gain over integrating through the alignments); a rest
//    whose start holds a settle fitted by the motion detection begins at
//    the settle's start and has a settle block theta_b besides: attitude
//    C_n_b_rest Exp(theta_b exp(-(t - t0) / tau)) (settle.h);
//  * a quaternion at knots during motion, on a grid of `knot_spacing_s`
//    (default 0.1 s), with the samples between two knots pre-integrated
//    exactly on SO(3) (preintegration.h).
// Accuracy of the knot grid: the pre-integration is exact for the
// rectangle-rule samples, and the navigation-frame term Exp(omega_in_n dt)
// is exact too: at a fixed site n rotates about a fixed axis, and where the
// platform moves omega_in_n is held at its interval mean, whose rotation
// multiplies C_n_b from the left and so never commutes with the body's
// (gyro_factor.h, platform_track.h); the grid therefore introduces no
// modelling error at all. Had the earth rate been applied in the body frame over the
// interval, the commutation error would be ~ omega_ie dt |d attitude| / 2 =
// 7.3e-5 rad/s * 0.1 s * 0.3 rad / 2 = 1.1e-6 rad per knot at the fastest
// turns of the paper (~3 rad/s) - which is why it is not done that way. The
// only approximation left is the first-order bias/scale update, re-integrated
// when |J dtheta| > 1e-6 rad (error < 1e-12 rad). Cost: 4 parameters
// (3 tangent) per knot and 3 residuals per knot interval; at 0.1 s spacing a
// 30 s ride has 300 knots instead of 7500 at 250 Hz, and the 0.1 s interval
// is also the shortest over which ARW weighting is valid for real KVH data
// (docs/conventions.md). Between static periods the chain of knots carries the ride;
// within a static period the gyro data are chunked into `static_chunk_s`
// (1 s) residuals whose both ends are the same state, so they observe
// bias + earth rate directly.
//
// Per set (switch-on): gyro bias b_c (3, rad/s, case frame), with the prior
// sigma = D0 / sqrt(3) of the uniform switch-on bound D0 when given.
// Gauss-Markov bias drift (BatchOptions::bias_drift; default: on when the
// IMU model has BI > 0 and a correlation time tau_c, else constant; the
// campaign's `processing: bias_drift: auto | constant | gauss_markov`):
// b_c is then the switch-on offset b0 and the gyro residuals use the bias
// b0 + x_j of their segment j, the x_j a first-order GM process
// (bias_drift_factor.h: r = ((b_{j+1} - b0) - phi (b_j - b0)) / sigma_d,
// phi = exp(-dt / tau_c), sigma_d^2 = sigma_GM^2 (1 - phi^2), sigma_GM =
// BI 0.664 / 0.6166 as in the simulator; stationary start b_1 - b0 ~
// N(0, sigma_GM^2)). Segments: the pre-integrated intervals of one static
// period or one ride, grouped into pieces of at most L seconds. Holding the
// bias at its mid-segment value over L misses
//   var(int_{-L/2}^{L/2} (x(t) - x(0)) dt) = sigma_GM^2 L^3 / (6 tau_c)
// (x a random walk of diffusion 2 sigma_GM^2 / tau_c for L << tau_c),
// against the ARW variance N^2 L of the same interval: the ratio
// sigma_GM^2 L^2 / (6 tau_c N^2) stays <= 1 % for
// L <= N sqrt(0.06 tau_c) / sigma_GM; with L <= tau_c / 30 the segment
// means follow the point process to O((L / tau_c)^2). Hence
//   L = clamp(min(tau_c / 30, N sqrt(0.06 tau_c) / sigma_GM), 1 s, 10 s)
// (BI 0.5 deg/h, tau_c 300 s: 4.3 s; KVH 1750, BI 0.025, tau_c 1000 s:
// 10 s). Cost: 3 parameters and 3 residuals per segment against 3 and 3
// per 0.1 s knot: below 3 % more of either. The segment biases are
// eliminated with their set's knot chain in covariance.h (group = set).
// Without the model (flicker bias, or `constant`) the bias is one constant
// per set: with BI 0.025 deg/h and a ~300 s set the drift is below the
// ARW-determined bias sigma (bound below; the Monte Carlo of
// tests/estimator/batch_drift_oracle_test.cc shows both models agree on
// the KVH 1750 model).
// Positions (BatchOptions::use_positions, platform_track.h): each rest sits
// at its station's position (campaign `stations: J: {position: ...}`,
// SetData::static_positions, else the site); rides are linear in time
// between the rests; the gyro residuals use omega_in_n = omega_ie_n(phi) +
// omega_en_n of each interval, so the heading at the next rest includes
// the meridian convergence dlambda sin(phi) (500 m east-west at 47 deg:
// 5.3 mgon) and every station orientation refers to the local north of its
// own station (as in the simulator). Without positions: the fixed site.
// Per campaign: gyro scale factors s (3, prior from the IMU model; fixed at
// 0 with a message when the model gives none), the IMU-to-GAP1 offset delta
// and tilt eps (fixed unless the campaign says 'estimate'; eps is fixed at 0
// with a message where the data cannot see it, e.g. level poses at
// V = 100 gon), and one orientation per station (known: fixed or weighted
// datum; a station without readings is not estimated and reported).
//
// Residuals: gyro_factor.h (ARW-weighted over >= 0.1 s), static_accel_factor.h
// (levelling), ac_factor.h (docs/conventions.md autocollimation, sigma_AC), prior_factor.h.
// Derivatives by ceres::AutoDiffCostFunction; attitude on So3LeftManifold.
//
// Observability: the Jacobi-scaled normal matrix is factorised with a rank
// check (covariance.h); an undetermined calibration parameter (eps, scale)
// is fixed with a message and the adjustment repeated, an undetermined
// delta or station is refused with an InputError naming it. delta
// 'estimate' with no known station is refused before solving: then delta
// and all orientations share one null direction (o_j + c, delta + c).
//
// ACCURACY BOUND of the gyro part (issue 5; vertical shaft, KVH 1750 ARW
// N = 0.55 deg/h/sqrt(Hz) = 2.666e-6 rad/sqrt(s), 70 s alignments, 30 s
// rides, top-bottom-top): the transfer is the integral of the vertical rate
// over the ride minus bias * T_ride. The ride's own white noise gives
//   sigma_ride = N sqrt(T_ride) = 2.666e-6 * sqrt(30) = 1.46e-5 rad
//              = 0.93 mgon,
// the bias comes from all static periods of the set (each determines it to
// N / sqrt(T_static); combined over 3 x 70 s = 210 s):
//   sigma_b T_ride = N / sqrt(210 s) * 30 s = 5.5e-6 rad = 0.35 mgon,
// so sigma_gyro = sqrt(0.93^2 + 0.35^2) = 0.99 mgon ~ 1 mgon (0.97 mgon if
// a single 140 s of statics gave the bias: 0.43 mgon). The AC readings add
// sigma_AC sqrt(1/n_A + 1/n_B) (0.5 mgon, n = 4 each: 0.35 mgon).
#ifndef AZT_ESTIMATOR_BATCH_PROBLEM_H_
#define AZT_ESTIMATOR_BATCH_PROBLEM_H_

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "estimator/batch/model_tests.h"
#include "estimator/rest_check.h"
#include "estimator/result.h"
#include "estimator/set_data.h"
#include "models/rotation.h"

namespace azt {
namespace batch {

enum class ScaleMode {
  kAuto,   // estimate with the IMU model's prior when given, else fix at 0
  kFixed,  // fix at 0
  kFree,   // estimate without prior (refused when the data cannot see it)
};

// Prior knowledge of the calibration parameters from a file written by
// `azt calibrate` (io/calibration_file.h): the parameters given are
// estimated with this joint weighted prior (full covariance), the others
// keep the campaign's treatment. Order of `covariance`: the given ones of
// delta, epsilon (rad), scale x, y, z (dimensionless, case axes).
struct CalibrationPrior {
  std::optional<double> delta_rad;
  std::optional<double> epsilon_rad;
  std::array<std::optional<double>, 3> scale;
  Eigen::MatrixXd covariance;
  int size() const {
    int n = (delta_rad ? 1 : 0) + (epsilon_rad ? 1 : 0);
    for (const auto& s : scale) n += s ? 1 : 0;
    return n;
  }
};

// Gyro bias model of a set (see DESIGN above and bias_drift_factor.h).
enum class BiasDrift {
  kAuto,         // Gauss-Markov when the IMU model has BI > 0 and tau_c > 0
  kConstant,     // one constant bias per set
  kGaussMarkov,  // Gauss-Markov drift; refused without BI and tau_c
};
// "auto", "constant", "gauss_markov"; false for anything else.
bool ParseBiasDrift(const std::string& text, BiasDrift* out);
const char* BiasDriftName(BiasDrift b);

struct BatchOptions {
  double knot_spacing_s = 0.1;  // motion knots; >= 0.1 s (ARW weighting)
  double static_chunk_s = 1.0;  // gyro residual length within static periods
  BiasDrift bias_drift = BiasDrift::kAuto;
  // Length of the bias segments of the Gauss-Markov model; 0: automatic
  // (BiasDriftSegmentS).
  double bias_drift_spacing_s = 0.0;
  // Platform positions (stations' positions, platform_track.h): earth rate
  // at the current latitude and transport rate during rides. false: every
  // rest at the campaign site, no transport rate (the fixed-site model).
  bool use_positions = true;
  // Accelerometer noise and bias floor when the IMU model has none
  // (KVH 1750 data sheet order of magnitude).
  double default_accel_noise_mg_per_sqrt_hz = 0.12;
  double default_accel_bias_mg = 0.1;
  ScaleMode scale_mode = ScaleMode::kAuto;
  // Weighted prior on delta / eps around the campaign's value; 0 = fixed
  // (ignored when the campaign says 'estimate').
  double delta_prior_sigma_rad = 0.0;
  double epsilon_prior_sigma_rad = 0.0;
  // Case axes whose scale factor stays at its initial value while the
  // others are estimated (azt calibrate: an axis without large rotations).
  std::array<bool, 3> scale_axis_fixed = {false, false, false};
  // Calibration file prior; when set it replaces the delta / epsilon /
  // scale handling above for the parameters it gives.
  std::optional<CalibrationPrior> calibration_prior;
  double alpha_global = 0.05;      // global test
  double alpha0_snooping = 0.001;  // w-test, two-sided
  double beta_snooping = 0.80;     // power for the MDB
  bool data_snooping = true;       // iterative gross-error detection
  int max_outliers = 10;
  // false: a removed reading is taken out of the linearised adjustment by
  // an exact rank-one update (problem.cc, RemoveReadingLinear) unless it
  // moves a parameter by more than 1e-4 rad; true: every removal re-solves
  // the whole adjustment.
  bool snooping_full_resolve = false;
  double huber_ac_k = 0.0;  // > 0: Huber loss on AC residuals (units of sigma)
  bool per_ride_transfers = true;
  // The per-ride adjustment solved on a second thread beside the joint
  // one (where the machine has two hardware threads); the same results
  // either way, two adjustments in memory at once.
  bool per_ride_beside_joint = true;
  // Each set's heading track in SetEstimate (the joint solution
  // integrated over all samples); computed while the per-ride adjustment
  // still runs on the other core.
  bool heading_tracks = false;
  double reintegrate_threshold_rad = 1e-6;
  double rank_tolerance = 1e-11;
  int max_iterations = 100;
  // Threads of the Ceres solve. More than 1 is faster but not
  // reproducible: Ceres sums cost and gradient over its threads in the
  // order they finish, so results change in the last bits from run to run
  // (docs/performance.md).
  int num_threads = 1;
  // Threads of the covariance's Jacobian evaluation (each residual block
  // alone: the same bits on any number); 0: one per hardware thread.
  int covariance_threads = 0;
  // Knot chain (docs/rests.md): rest edges whose 1 s chunks still turn
  // are moved into the ride before the solve (estimator/rest_check.h,
  // MoveTurningEdges; alpha for the whole campaign).
  bool knot_chain = true;
  double knot_chain_alpha = 1e-3;
  // Settle model (docs/rests.md, "The settle in the batch"; settle.h):
  // where the detection fitted a first-order settle at a rest's start,
  // the rest begins at the settle's start with the decay modelled.
  bool settle_model = true;
  // Variance component estimation (campaign `processing:
  // variance_components: true`; docs/results.md): the variance factors of
  // the AC readings per station and of the IMU rows estimated by
  // Foerstner's iterated estimator, f_g <- f_g Omega_g / r_g, until every
  // ratio is within `variance_component_tolerance` of 1; the reported
  // sigmas then carry them.
  bool variance_components = false;
  int variance_component_iterations = 10;
  double variance_component_tolerance = 0.01;
};

// One estimated variance component: the factor of the a-priori variances
// of a group of observations, with its sigma f sqrt(2 / r_g).
struct VarianceComponent {
  std::string group;    // "ac" (one station's readings) or "imu"
  std::string station;  // "ac": the station
  int residuals = 0;
  double redundancy = 0.0;  // r_g at the final weights
  double factor = 1.0;      // 1: a-priori (not estimated)
  double sigma = 0.0;
  bool estimated = false;   // false: r_g < 1, left at 1
};

struct StationEstimate {
  std::string name;
  bool estimated = false;  // false: fixed datum or no readings
  bool known = false;
  int readings = 0;
  double orientation_rad = 0.0;
  double sigma_rad = 0.0;  // 0 for a fixed datum
  // With the AC readings of some stations rescaled on their own
  // (model_tests.h, per-group rescaling); 0 otherwise.
  double sigma_rescaled_rad = 0.0;
};

// A per-ride transfer is the process result's own type (estimator/result.h):
// the batch fills set, stations, periods, offset and sigmas, the report the
// rest (BatchToProcessResult).
using TransferEstimate = TransferResult;

// Diagnostics of one AC reading in the joint adjustment.
struct AcDiagnostic {
  std::string set;
  int set_index = -1;
  int observation = -1;  // index into SetData::ac
  std::string station;
  double time_s = 0.0;      // of the reading (AcObservation::time_s)
  std::string source_file;  // where the reading came from
  int source_line = 0;
  double residual_rad = 0.0;  // Hz + o - A_pred
  double sigma_rad = 0.0;
  double redundancy = 0.0;  // r_i = 1 - (A (A^T P A)^-1 A^T P)_ii
  double w = 0.0;           // normalized residual v / (sigma sqrt(r))
  double mdb_rad = 0.0;     // minimal detectable bias delta0 sigma / sqrt(r)
};

struct Outlier {
  std::string set;
  int set_index = -1;
  int observation = -1;
  int period = -1;  // static period of the reading (SetData::static_periods)
  std::string station;
  double time_s = 0.0;  // of the reading (AcObservation::time_s)
  std::string source_file;  // where the reading came from
  int source_line = 0;
  double w = 0.0;
  double residual_rad = 0.0;
  int iteration = 0;  // data-snooping round that removed it (1-based)
};

struct GlobalTest {
  double statistic = 0.0;  // Omega = v^T P v
  double dof = 0.0;
  double quantile = 0.0;  // chi^2_{dof, 1 - alpha}
  double alpha = 0.05;
  bool passed = false;
};

// Covariance of named parameters, SI units named in `units` (rad, rad/s, 1).
struct CovarianceReport {
  std::vector<std::string> parameters;
  std::vector<std::string> units;
  Eigen::MatrixXd matrix;
  Eigen::MatrixXd Correlation() const;
};

struct SetEstimate {
  std::string name;
  Eigen::Vector3d bias_c_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_sigma_c_rad_s = Eigen::Vector3d::Zero();
  // Gauss-Markov model: bias_c_rad_s is the switch-on offset b0 (the
  // process mean); the bias of each segment (b0 + x), at its mid time.
  std::vector<double> bias_drift_t_s;
  std::vector<Eigen::Vector3d> bias_drift_c_rad_s;
  std::vector<EulerZyx> static_attitudes;  // per static period
  std::vector<double> static_heading_sigma_rad;
  // With BatchOptions::heading_tracks: the heading (rad, continuous) from
  // the first static period on, eq. (1) integrated from its adjusted
  // attitude with the adjusted bias (scale factors left out), at every
  // round(rate / 10)-th sample (~10 Hz); empty otherwise. The report's
  // heading plot and each transfer's heading change.
  std::vector<double> track_time_s;
  std::vector<double> track_heading_rad;
};

// The heading track of set s from its estimate e, as SetEstimate holds it
// (above), into *time_s and *heading_rad; both empty where s has no static
// period or e no attitude.
void HeadingTrackOf(const SetData& s, const SetEstimate& e, double latitude_rad,
                    std::vector<double>* time_s,
                    std::vector<double>* heading_rad);

struct BatchResult {
  std::vector<StationEstimate> stations;    // joint adjustment
  std::vector<TransferResult> transfers;    // per-ride (per-occupation solve)
  std::vector<SetEstimate> sets;            // joint adjustment
  double delta_rad = 0.0, delta_sigma_rad = 0.0;
  double epsilon_rad = 0.0, epsilon_sigma_rad = 0.0;
  bool delta_estimated = false, epsilon_estimated = false;
  Eigen::Vector3d scale = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale_sigma = Eigen::Vector3d::Zero();
  bool scale_estimated = false;
  std::array<bool, 3> scale_axis_estimated = {false, false, false};
  double variance_factor = 0.0;  // a-posteriori s0^2 = Omega / dof
  GlobalTest global_test;
  std::vector<Outlier> outliers;         // removed by data snooping, in order
  std::vector<AcDiagnostic> ac;          // final joint adjustment
  CovarianceReport covariance;           // joint: stations, calibration, biases
  CovarianceReport transfer_covariance;  // per-ride transfers, full
  std::vector<std::string> messages;     // parameters fixed, stations skipped
  int num_residuals = 0;
  int num_parameters = 0;  // tangent, variable
  double solve_time_s = 0.0;
  // Model tests (model_tests.h): the group tests with the global test in
  // one family, the snooping stop rule, the occupations left without any
  // reading, the w-test's critical value and the readings given.
  GroupTestSummary group_tests;
  SnoopingStop snooping_stop;
  std::vector<LostOccupation> lost_occupations;
  // Left out before the adjustment (model_tests.h): model rejected.
  std::vector<InconsistentOccupation> inconsistent_occupations;
  double w_critical = 0.0;
  int ac_readings = 0;
  // Rest edges moved into the ride by the knot chain (set, rest, span);
  // the adjustment used the rests shortened by them (ApplyKnotMoves).
  std::vector<KnotMove> knots;
  // Rests whose settle was modelled (BatchOptions::settle_model): where
  // they begin now, tau and the estimated settle angle (ApplySettles).
  std::vector<RestSettle> settles;
  // Variance components (BatchOptions::variance_components): empty when
  // not asked; the iterations done and whether the ratios converged.
  std::vector<VarianceComponent> variance_components;
  int variance_component_iterations = 0;
  bool variance_components_converged = false;
};

// Whether the Gauss-Markov bias model applies to this campaign and options;
// throws InputError for kGaussMarkov without BI and tau_c.
bool UsesBiasDrift(const CampaignData& campaign, const BatchOptions& options);
// Bias segment length (s): the option when > 0, else
//   clamp(min(tau_c / 30, N sqrt(0.06 tau_c) / sigma_GM), 1 s, 10 s)
// (DESIGN: held-bias modelling error <= 1 % of the ARW variance).
double BiasDriftSegmentS(const ImuErrorModel& imu, const BatchOptions& options);

// Runs the joint adjustment (with data snooping when enabled) and the
// per-ride transfers. Throws InputError (file = campaign name) for input
// the adjustment cannot use or parameters it cannot determine.
BatchResult RunBatch(const CampaignData& campaign, const BatchOptions& options);
// The same on *campaign itself, which keeps the rests as the adjustment
// used them: the knot chain's moves and the settles' planned begins
// applied (ApplySettles adds the estimated tau and angle). Saves RunBatch's
// copy of the samples.
BatchResult RunBatchOnRestsMoved(CampaignData* campaign,
                                 const BatchOptions& options);

}  // namespace batch
}  // namespace azt

#endif  // AZT_ESTIMATOR_BATCH_PROBLEM_H_
