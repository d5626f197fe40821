// The processing pipeline of a campaign (paper 2.3) with the Euler
// baseline: every set on its own (estimator/euler/transfer.h), then the station
// orientations from a joint least-squares combination of all transfers
// with the known stations as datum, the closed-loop misclosures and the
// per-direction summary (paper Figs. 5 and 7).
//
// Joint combination: each transfer k from A to B is an observation
//   x_B - x_A = do_k,  with the covariance C of all transfers,
// block diagonal by set (transfers of one set share their alignment bias
// and the readings of a common occupation, transfer.h; weighting them as
// independent would make a station seen from two rides of a set look
// better than it is), x the station orientations; a known station with sigma 0 is fixed, one
// with sigma > 0 enters as a parameter with the pseudo-observation
// x = o_known (sigma). Linearised around the orientations carried along
// the transfers from the datum (so the 400 gon wrap never enters the
// normal equations); station sigmas from the inverse normal matrix. A
// station not connected by transfers to any datum stays undetermined.
#ifndef AZT_ESTIMATOR_PIPELINE_H_
#define AZT_ESTIMATOR_PIPELINE_H_

#include <string>
#include <utility>
#include <vector>

#include "estimator/euler/transfer.h"
#include "estimator/motion_detection.h"
#include "estimator/preprocess.h"
#include "estimator/result.h"
#include "estimator/set_data.h"

namespace azt {

struct ProcessOptions {
  Method method = Method::kEuler3d;
  PreprocessOptions preprocess;
  MotionDetectionOptions motion;
  double min_alignment_s = 10.0;
};

// Processes campaign data whose static periods and reading ties are set
// (SetData). A set that fails is reported with its reason in
// SetResult::error and ProcessResult::failed_sets; the others go on.
// Method::kBatch throws std::invalid_argument (the Euler pipeline does not
// implement it).
ProcessResult ProcessCampaignData(const CampaignData& data,
                                  const ProcessOptions& options);

// The joint combination above, over the given transfers: a least-squares
// adjustment of the station orientations with the transfers' covariance
// `covariance_rad2` (all transfers, rad^2; transfers of one set are
// correlated, transfer.h), or, when it is empty, their own sigmas as if
// independent.
// What the combination's w-tests need (estimator/combination_tests.h):
// the transfers used (indices into `transfers`), their residuals
// v = A dx - l (rad), their covariance C and the residuals' cofactor
// Q_vv = C - A Q_xx A^T (rad^2).
struct CombinationDetail {
  std::vector<std::size_t> used;
  Eigen::VectorXd v_rad;
  Eigen::MatrixXd C_rad2;
  Eigen::MatrixXd Qvv_rad2;
};

std::vector<StationResult> CombineStations(
    const std::vector<StationPrior>& stations,
    const std::vector<TransferResult>& transfers,
    const Eigen::MatrixXd& covariance_rad2 = Eigen::MatrixXd(),
    CombinationDetail* detail = nullptr);

// Mean and SD of the orientation offsets per direction (from, to), in the
// order of first appearance.
std::vector<DirectionSummary> SummarizeByDirection(
    const std::vector<TransferResult>& transfers);

// The report's settings every method shares: latitude, ARW and sigma_AC of
// the campaign, appended to `settings` (name, value).
void AddCampaignNoiseSettings(
    const CampaignData& data,
    std::vector<std::pair<std::string, std::string>>* settings);

}  // namespace azt

#endif  // AZT_ESTIMATOR_PIPELINE_H_
