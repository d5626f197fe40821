// What the processing of a campaign gives out: per set the static periods
// with their mean rates and specific force, the alignment, the transfers
// (each from its own ride), closed-loop misclosures; over the campaign the
// station orientations from the joint combination of all transfers and the
// per-direction summary of the paper's Figs. 5 and 7. Filled by the Euler
// baseline (estimator/pipeline.h) and by the batch adjustment alike.
//
// Radians and SI inside; gon/mgon only when printing (estimator/report.h,
// apps/azt/cmd_process.cc).
#ifndef AZT_ESTIMATOR_RESULT_H_
#define AZT_ESTIMATOR_RESULT_H_

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "io/method.h"

namespace azt {

namespace batch {
struct BatchResult;
}  // namespace batch

// One static period as processed, with the statistics the paper's
// alignment uses (docs/campaign.md: static means at rest, readings or not).
struct StaticPeriodReport {
  double t0_s = 0.0;
  double t1_s = 0.0;
  std::size_t samples = 0;
  Eigen::Vector3d mean_omega_ib_c_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_f_ib_c_m_s2 = Eigen::Vector3d::Zero();
  int readings = 0;
  std::vector<std::string> stations;  // occupied in this period
};

// The once-per-set alignment on the first static period (paper 2.3.2).
struct AlignmentReport {
  int period = 0;                 // index of the static period used
  double duration_s = 0.0;
  // Gyro bias in the case frame: 1D only z is used (earth rate included);
  // 3D after removing C_b_n omega_ie_n.
  Eigen::Vector3d gyro_bias_c_rad_s = Eigen::Vector3d::Zero();
  double roll_rad = 0.0;          // 3D only
  double pitch_rad = 0.0;         // 3D only
  double heading_rad = 0.0;       // 3D only
  // "external azimuth (station X)" or "gyrocompassing"; "" for 1D.
  std::string heading_source;
};

// One transfer between two consecutive occupations (static periods with
// readings) of a set, estimated from its own ride: the set's first
// occupation is its only datum.
struct TransferResult {
  std::string set;
  std::string from;
  std::string to;
  int from_period = -1;
  int to_period = -1;
  double t_from_s = 0.0;  // mean epoch of the readings at `from`
  double t_to_s = 0.0;    // mean epoch of the readings at `to`
  int readings_from = 0;
  int readings_to = 0;
  double heading_change_rad = 0.0;      // integrated, t_from -> t_to
  double orientation_offset_rad = 0.0;  // o_to - o_from, (-pi, pi]
  double sigma_rad = 0.0;               // a priori, see transfer.h
  // The Euler methods' w-test of this transfer in the station combination
  // (estimator/combination_tests.h): w_i = (P v)_i / sqrt((P Q_vv P)_ii);
  // tested false where the transfer's redundancy is too small (a station
  // reached by this transfer alone); flagged: |w| beyond the critical
  // value, removed from the combination.
  double w = 0.0;
  bool w_tested = false;
  bool flagged = false;
  // > 0: the sigma rescaled per residual group (batch, the AC readings of
  // one station off, estimator/batch/model_tests.h); 0: sigma_rad times
  // ProcessResult::sigma_scale. RescaledSigmaRad gives the one to use.
  double sigma_rescaled_rad = 0.0;
};

// Station orientation from the joint combination of all transfers.
struct StationResult {
  std::string name;
  bool known = false;            // given in the campaign (datum)
  bool determined = true;        // false: not connected to any datum
  double orientation_rad = 0.0;  // [0, 2 pi)
  double sigma_rad = 0.0;        // 0 for a fixed datum
  double sigma_rescaled_rad = 0.0;  // as TransferResult::sigma_rescaled_rad
};

// Sum of the orientation offsets of consecutive transfers of a set that
// return to their starting station (A -> B -> A): zero without error.
struct LoopMisclosure {
  std::string set;
  std::vector<std::string> stations;  // A, B, ..., A
  double misclosure_rad = 0.0;
  double sigma_rad = 0.0;
  // w = misclosure / sigma, flagged beyond the critical value (Euler
  // methods, estimator/combination_tests.h).
  double w = 0.0;
  bool flagged = false;
};

// Per transfer direction (from, to): the paper's Figs. 5 and 7.
struct DirectionSummary {
  std::string from;
  std::string to;
  int count = 0;
  double mean_rad = 0.0;
  double sd_rad = 0.0;  // empirical, n - 1; 0 for a single transfer
};

// What a model or plausibility test found. Every method tests its own
// model on every data set; a finding is how a test speaks:
//  * kNote: information (e.g. what was excluded, a span moved into a ride);
//  * kWarning: the result stands, but something deserves a look (e.g. the
//    noise level differs from the campaign's and the sigmas were rescaled);
//  * kModelRejected: the results were computed but a model test rejected
//    them (rotation inside a rest, a gross error left after data snooping,
//    an inconsistent set, a failed plausibility check). `azt process` then
//    writes everything, marked as rejected, and exits with status 3.
enum class FindingSeverity { kNote, kWarning, kModelRejected };

// "note" | "warning" | "model rejected".
const char* FindingSeverityName(FindingSeverity severity);

struct Finding {
  FindingSeverity severity = FindingSeverity::kWarning;
  // A short stable identifier of the test, e.g. "rest_motion",
  // "global_test", "snooping_stop", "gyro_units", "face_reduction".
  std::string check;
  std::string set;      // the set it concerns; "" for the whole campaign
  std::string station;  // the station it concerns, or ""
  // Where in the user's files or time: "set02_tps.txt:7", "t = 68.5 ..
  // 71.5 s (set02_imu.csv)"; "" when the finding is about a whole set.
  std::string where;
  // What was found, in the user's terms, with the likely cause and fix.
  std::string message;
};

// Names one total-station reading as the user finds it in their files:
// "set01_tps.gsi:7, t = 123.45 s" (file:line when known, and the time on
// the IMU time scale).
std::string ReadingPlace(const std::string& source_file, int source_line,
                         double time_s);

struct PreprocessReport {
  std::size_t outliers = 0;         // samples replaced by interpolation
  std::string filter;               // "" when no low-pass filter ran
};

struct SetResult {
  std::string name;
  bool ok = false;
  std::string error;  // why the set failed (file:line: message)
  double rate_hz = 0.0;
  std::size_t samples = 0;
  PreprocessReport preprocess;
  std::vector<StaticPeriodReport> static_periods;
  AlignmentReport alignment;
  std::vector<TransferResult> transfers;
  std::vector<LoopMisclosure> loops;
  // Joint a-priori covariance of `transfers` (rad^2, transfer.h); empty
  // when the set failed or for the batch (which has its own).
  Eigen::MatrixXd transfer_covariance_rad2;
  // The integrated heading, decimated to about 10 Hz, for plots (paper
  // Fig. 5, left); continuous (not wrapped), rad.
  std::vector<double> track_time_s;
  std::vector<double> track_heading_rad;
  // Model and plausibility tests of this set (see Finding).
  std::vector<Finding> findings;
};

struct ProcessResult {
  Method method = Method::kEuler3d;
  std::vector<SetResult> sets;
  std::vector<TransferResult> transfers;   // all sets, in order
  std::vector<StationResult> stations;     // joint combination
  std::vector<LoopMisclosure> loops;       // all sets
  std::vector<DirectionSummary> summary;   // per direction
  std::vector<std::string> failed_sets;
  // Settings as used, for the report ("name: value").
  std::vector<std::pair<std::string, std::string>> settings;
  // Method::kBatch: the adjustment itself (statistics, covariance, w-tests)
  // behind the shared fields above; null for the Euler methods.
  std::shared_ptr<const batch::BatchResult> batch;
  // Model and plausibility tests of the campaign as a whole (see Finding);
  // those of single sets are in SetResult::findings.
  std::vector<Finding> findings;
  // Factor the model tests rescaled the sigmas by (the a-posteriori s0,
  // when the noise level was found off; docs/model-tests.md); 1 when not.
  // The sigmas above stay a priori; reports give both.
  double sigma_scale = 1.0;
  // The frame of every orientation, transfer and azimuth above
  // (estimator/frame.h FrameInfo::Description); "" when not set.
  std::string frame;
  // True when some sigmas were rescaled per residual group instead
  // (sigma_rescaled_rad of stations and transfers).
  bool sigma_rescaled_per_group = false;

  bool AllSetsOk() const { return failed_sets.empty(); }
  // All findings: those of the sets in set order, then the campaign's.
  std::vector<Finding> AllFindings() const;
  // True when any finding is kModelRejected (exit status 3).
  bool ModelRejected() const;
};

// The rescaled sigma of a station or transfer: its own per-group value
// when set, else sigma_rad * result.sigma_scale.
inline double RescaledSigmaRad(const ProcessResult& result, double sigma_rad,
                               double sigma_rescaled_rad) {
  return sigma_rescaled_rad > 0.0 ? sigma_rescaled_rad
                                  : sigma_rad * result.sigma_scale;
}

}  // namespace azt

#endif  // AZT_ESTIMATOR_RESULT_H_
