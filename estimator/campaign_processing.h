// From a campaign file to a ProcessResult: reads the campaign (io), every
// set's IMU log (axes remap, rate) and TPS files (text or GSI), applies
// tps_time_offset_s, preprocesses the log, detects the static periods (or
// takes the campaign's static_intervals, which override), ties each
// reading to the static period that contains it, and runs the Euler
// pipeline. A set whose files are bad (a reading outside every static
// period, a station not under `stations`, a broken row) fails with its
// reason (file and line) and the others go on; a bad campaign file itself
// throws InputError. The campaign's exclusions (io/campaign.h) are applied
// here: excluded sets are not loaded, a station's readings or single
// readings are dropped, a log span is cut out of the static periods; each
// is a kNote finding with the user's reason. When every reading of a set
// misses the rests by a near-constant offset, the message proposes the
// tps_time_offset_s that would place them (IMU time = TPS time + offset).
//
// Calibration file (docs/campaign.md `calibration: calib.yaml`, written by
// `azt calibrate`, io/calibration_file.h). Precedence, per parameter
// (delta, epsilon; the scale factors have no campaign key):
//  * the campaign writes a number (imu_to_gap1_offset_gon: 100.4321):
//    the campaign's value wins and is used fixed; a note says that the
//    file's value is not used;
//  * the campaign writes 'estimate', or leaves the key out (allowed for
//    imu_to_gap1_offset_gon only when a calibration file is given): the
//    file's value is used - in the batch adjustment as a weighted prior
//    with the file's covariance (estimated together with the campaign's
//    data), in euler1d / euler3d fixed at the file's value;
//  * a parameter the file leaves null (not determined) keeps the
//    campaign's treatment ('estimate', a number; an absent offset is then
//    an error).
// The file's gyro scale factors replace imu.gyro_scale_ppm: a weighted
// prior in the batch, and in the Euler methods the samples are corrected
// omega_c,i / (1 + s_i) before processing. The report's settings say
// which calibration was used and how.
#ifndef AZT_ESTIMATOR_CAMPAIGN_PROCESSING_H_
#define AZT_ESTIMATOR_CAMPAIGN_PROCESSING_H_

#include <optional>
#include <string>
#include <vector>

#include "estimator/batch/problem.h"
#include "estimator/frame.h"
#include "estimator/pipeline.h"
#include "estimator/plausibility.h"
#include "estimator/result.h"
#include "estimator/set_data.h"
#include "io/calibration_file.h"
#include "io/campaign.h"

namespace azt {

struct CampaignProcessOptions {
  // Method to use; nullopt: the campaign's processing.method, else batch.
  std::optional<Method> method;
  ProcessOptions process;  // its method is overridden as above
  // For Method::kBatch. Its bias_drift kAuto yields to the campaign's
  // processing.bias_drift when that is given.
  batch::BatchOptions batch;
};

// One set of the campaign read into SetData, or why it could not be.
struct LoadedSet {
  bool ok = false;
  std::string error;
  SetData data;
  PreprocessReport preprocess;
  std::vector<std::string> notes;  // e.g. rate warnings, sequence gaps
  // Found while loading: a truncated last log row (kWarning), what the
  // campaign's exclusions removed from this set (kNote), and the
  // plausibility findings of the inputs (estimator/plausibility.h), a
  // hand-given rest that moves.
  std::vector<Finding> findings;
};

struct LoadedCampaign {
  CampaignData data;               // sets left empty; see `sets`
  std::vector<LoadedSet> sets;     // in campaign order
  std::optional<Method> campaign_method;
  // The campaign's calibration file, when it names one, and what of it is
  // used after the precedence rules above: the batch prior (nullopt when
  // none of it is used), the scale factors for the Euler methods, and the
  // report's lines about it.
  std::optional<CalibrationFile> calibration;
  std::optional<batch::CalibrationPrior> calibration_prior;
  Eigen::Vector3d calibration_scale = Eigen::Vector3d::Zero();
  std::vector<std::pair<std::string, std::string>> calibration_settings;
  // processing.bias_drift of the campaign; nullopt when not given.
  std::optional<batch::BiasDrift> campaign_bias_drift;
  // processing.variance_components of the campaign.
  bool campaign_variance_components = false;
  // The campaign's exclusions, one kNote each with the user's reason
  // (check "excluded"); whole sets excluded are not in `sets`.
  std::vector<Finding> findings;
  // YAML line of the first station, for messages about the datum.
  int stations_line = 0;
  // The campaign's declared frame (estimator/frame.h): the known stations'
  // orientations in `data` are converted from it into geodetic, and
  // ProcessCampaignFile converts the results back.
  FrameInfo frame;
  // Reference targets with a network azimuth (CheckReferenceTargets).
  std::vector<ReferenceAzimuth> reference_azimuths;
};

// Reads the campaign and all its sets. Throws InputError for a bad
// campaign file; per-set failures go into LoadedSet::error.
LoadedCampaign LoadCampaignData(const std::string& campaign_path,
                                const ProcessOptions& options);
// The same for a campaign already read (LoadCampaign).
LoadedCampaign LoadCampaignData(const Campaign& campaign,
                                const ProcessOptions& options);

// Load + process; failures of loading and of processing alike appear in
// ProcessResult::sets / failed_sets in campaign order.
ProcessResult ProcessCampaignFile(const std::string& campaign_path,
                                  const CampaignProcessOptions& options);
// The same for a campaign already read (azt process reads it once).
ProcessResult ProcessCampaign(const Campaign& campaign,
                              const CampaignProcessOptions& options);

}  // namespace azt

#endif  // AZT_ESTIMATOR_CAMPAIGN_PROCESSING_H_
