// azt calibrate CAMPAIGN.yaml --out calib.yaml [--json F] [--imu_id S]
// IMU-to-GAP1 misalignment and gyro scale factors from a calibration
// campaign (estimator/batch/calibration.h), written as a calibration file
// (io/calibration_file.h) that campaigns use with `calibration: FILE`.
#include <gflags/gflags.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/azt/command.h"
#include "apps/azt/common_flags.h"
#include "apps/azt/process_flags.h"
#include "estimator/batch/calibration.h"
#include "estimator/report/calibration_report.h"
#include "estimator/campaign_processing.h"
#include "io/atomic_file.h"
#include "io/calibration_file.h"
#include "io/errors.h"
#include "models/angle.h"

#ifndef AZT_VERSION_STRING
#define AZT_VERSION_STRING "unknown"
#endif

DEFINE_string(imu_id, "",
              "calibrate: identification of the IMU (e.g. its serial "
              "number), written into the calibration file");
DECLARE_string(out);

namespace azt {
namespace cli {
namespace {

int RunCalibrate(const std::vector<std::string>& positional,
                 const Context& ctx) {
  if (positional.size() != 1) {
    throw UsageError{"'calibrate' takes one campaign file"};
  }
  if (FLAGS_out.empty()) {
    throw UsageError{"'calibrate' needs --out calib.yaml"};
  }
  {
    // --out names the file; a folder (cal/, or an existing directory) gets
    // calib.yaml inside it, the folder created when missing (just before
    // writing: bad input leaves nothing behind).
    std::error_code ec;
    const bool dir = FLAGS_out.back() == '/' ||
                     std::filesystem::is_directory(FLAGS_out, ec);
    if (dir) {
      FLAGS_out = (std::filesystem::path(FLAGS_out) / "calib.yaml")
                      .lexically_normal()
                      .string();
    }
  }
  const ProcessOptions po = ProcessOptionsFromFlags();
  LoadedCampaign loaded = LoadCampaignData(positional[0], po);
  CampaignData data = loaded.data;
  for (LoadedSet& s : loaded.sets) {
    if (!s.ok) {
      // A calibration from part of the data would silently differ from the
      // campaign's; every set must load.
      throw InputError(positional[0], 0,
                       "set " + s.data.name + " could not be read: " + s.error);
    }
    data.sets.push_back(std::move(s.data));
  }
  batch::CalibrationOptions options;
  const batch::CalibrationResult r = batch::RunCalibration(data, options);
  CalibrationFile header;
  header.azt_version = AZT_VERSION_STRING;
  header.date_utc = UtcNowIso8601();
  header.source_campaign_name = data.name;
  header.source_campaign_file =
      std::filesystem::absolute(positional[0]).lexically_normal().string();
  header.imu_id = FLAGS_imu_id;
  const CalibrationFile file = MakeCalibrationFile(r, header);
  // Everything is computed before the first file is written.
  const std::string report = CalibrationReportText(
      r, file, data.name, data.sets.size(), FLAGS_out);
  const nlohmann::json j = CalibrationReportJson(r, file, data.name, FLAGS_out);

  const std::filesystem::path out_folder =
      std::filesystem::path(FLAGS_out).parent_path();
  if (!out_folder.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out_folder, ec);
    if (ec) {
      throw InputError(out_folder.string(), 0,
                       "cannot create the folder: " + ec.message());
    }
  }
  WriteCalibrationFile(FLAGS_out, file);
  if (!FLAGS_json.empty()) WriteFileAtomically(FLAGS_json, j.dump(2) + "\n");
  ctx.out << report;
  return kExitOk;
}

}  // namespace

extern const Command kCalibrateCommand = {
    "calibrate",
    "calibrate CAMPAIGN.yaml --out calib.yaml [--json F] [--imu_id S]",
    "IMU-to-GAP1 misalignment and gyro scale factors",
    "Runs the batch adjustment of a calibration campaign with the\n"
    "IMU-to-GAP1 offset delta, the edge tilt epsilon and the three gyro\n"
    "scale factors estimated (whatever the campaign says for them) and\n"
    "writes them with sigma and covariance to a calibration file, which a\n"
    "campaign uses with 'calibration: calib.yaml'. Needs a station with a\n"
    "known orientation. delta comes from gyrocompassing (static periods at\n"
    "several headings), epsilon from poses tilted towards the line of sight\n"
    "(or V away from 100 gon), each scale factor from large rotations about\n"
    "its axis; what the data cannot determine is fixed with a note saying\n"
    "which pose or rotation is missing.",
    {"out", "json", "imu_id", "outlier_threshold_deg_s", "lowpass_hz",
     "velocity_threshold_m_s", "rotation_threshold_deg_s", "min_static_s",
     "min_alignment_s"},
    &RunCalibrate};

}  // namespace cli
}  // namespace azt
