// azt calibrate CAMPAIGN.yaml --out calib.yaml [--json F] [--imu_id S]
// IMU-to-GAP1 misalignment and gyro scale factors from a calibration
// campaign (estimator/batch/calibration.h), written as a calibration file
// (io/calibration_file.h) that campaigns use with `calibration: FILE`.
#include <gflags/gflags.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "apps/azt/command.h"
#include "apps/azt/common_flags.h"
#include "apps/azt/process_flags.h"
#include "estimator/batch/calibration.h"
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

std::string UtcNow() {
  const std::time_t t =
      std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Calibration parameters at the file edge: delta and epsilon in mgon,
// scale in ppm (the covariance's units).
double EdgeScale(const std::string& name) {
  return name.rfind("gyro_scale", 0) == 0 ? 1e6 : RadToMgon(1.0);
}

CalibrationFile ToFile(const batch::CalibrationResult& r,
                       const std::string& campaign_name,
                       const std::string& campaign_file) {
  CalibrationFile f;
  f.azt_version = AZT_VERSION_STRING;
  f.date_utc = UtcNow();
  f.source_campaign_name = campaign_name;
  f.source_campaign_file = campaign_file;
  f.imu_id = FLAGS_imu_id;
  if (r.delta_estimated) {
    f.delta_gon = WrapGon0To400(RadToGon(r.delta_rad));
    f.delta_sigma_mgon = RadToMgon(r.delta_sigma_rad);
  }
  if (r.epsilon_estimated) {
    f.epsilon_mgon = RadToMgon(r.epsilon_rad);
    f.epsilon_sigma_mgon = RadToMgon(r.epsilon_sigma_rad);
  }
  for (int i = 0; i < 3; ++i) {
    if (r.scale_estimated[i]) {
      f.scale_ppm[i] = r.scale(i) * 1e6;
      f.scale_sigma_ppm[i] = r.scale_sigma(i) * 1e6;
    }
  }
  const int n = static_cast<int>(r.parameters.size());
  f.covariance.resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      f.covariance(i, j) = r.covariance(i, j) * EdgeScale(r.parameters[i]) *
                           EdgeScale(r.parameters[j]);
  if (r.batch.global_test.dof > 0) f.variance_factor = r.batch.variance_factor;
  return f;
}

int RunCalibrate(const std::vector<std::string>& positional) {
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
  const CalibrationFile file = ToFile(
      r, data.name,
      std::filesystem::absolute(positional[0]).lexically_normal().string());

  std::ostringstream out;
  char line[320];
  out << "azt calibrate: " << data.name << " (" << data.sets.size()
      << " set(s), batch adjustment, " << r.batch.num_residuals
      << " residuals)\n\n";
  if (r.delta_estimated) {
    std::snprintf(line, sizeof(line),
                  "  delta   (IMU-to-GAP1 offset)  %12.5f gon   sigma %8.3f "
                  "mgon\n",
                  *file.delta_gon, file.delta_sigma_mgon);
    out << line;
  }
  if (r.epsilon_estimated) {
    std::snprintf(line, sizeof(line),
                  "  epsilon (edge tilt)           %12.3f mgon  sigma %8.3f "
                  "mgon\n",
                  *file.epsilon_mgon, file.epsilon_sigma_mgon);
  } else {
    std::snprintf(line, sizeof(line),
                  "  epsilon (edge tilt)           not determined (fixed at "
                  "%.3f mgon)\n",
                  RadToMgon(r.epsilon_rad));
  }
  out << line;
  for (int i = 0; i < 3; ++i) {
    if (r.scale_estimated[i]) {
      std::snprintf(line, sizeof(line),
                    "  gyro scale %c                  %12.2f ppm   sigma %8.2f "
                    "ppm\n",
                    "xyz"[i], *file.scale_ppm[i], file.scale_sigma_ppm[i]);
    } else {
      std::snprintf(line, sizeof(line),
                    "  gyro scale %c                  not determined (fixed "
                    "at 0 ppm)\n",
                    "xyz"[i]);
    }
    out << line;
  }
  const Eigen::MatrixXd corr = r.Correlation();
  if (!r.parameters.empty()) {
    out << "\ncorrelation matrix:\n" << std::string(15, ' ');
    for (const auto& p : r.parameters) {
      std::snprintf(line, sizeof(line), " %12s", p.c_str());
      out << line;
    }
    out << "\n";
    for (std::size_t i = 0; i < r.parameters.size(); ++i) {
      std::snprintf(line, sizeof(line), "  %-12s ", r.parameters[i].c_str());
      out << line;
      for (std::size_t j = 0; j < r.parameters.size(); ++j) {
        std::snprintf(line, sizeof(line), " %12.3f",
                      corr(static_cast<int>(i), static_cast<int>(j)));
        out << line;
      }
      out << "\n";
    }
  }
  std::snprintf(line, sizeof(line),
                "\nvariance factor %.3f, global test %s (statistic %.1f, "
                "quantile %.1f), %zu outlier(s) removed\n",
                r.batch.variance_factor,
                r.batch.global_test.passed ? "passed" : "FAILED",
                r.batch.global_test.statistic, r.batch.global_test.quantile,
                r.batch.outliers.size());
  out << line;
  std::snprintf(line, sizeof(line),
                "largest rotation between static periods: x %.1f, y %.1f, "
                "z %.1f gon\n",
                RadToGon(r.max_ride_rotation_rad(0)),
                RadToGon(r.max_ride_rotation_rad(1)),
                RadToGon(r.max_ride_rotation_rad(2)));
  out << line;
  out << "poses with AC readings: " << r.poses.size() << "\n";
  for (const auto& p : r.poses) {
    std::snprintf(line, sizeof(line),
                  "  %-8s period %2d: %d readings, tilt %.3f gon, V %.3f..%.3f "
                  "gon\n",
                  p.set.c_str(), p.period + 1, p.readings, RadToGon(p.tilt_rad),
                  RadToGon(p.zenith_min_rad), RadToGon(p.zenith_max_rad));
    out << line;
  }
  for (const std::string& m : r.messages) out << "note: " << m << "\n";
  out << "\ncalibration written to " << FLAGS_out << "\n";

  // JSON (docs/results.md style: units in key names).
  nlohmann::json j;
  j["campaign"] = data.name;
  j["calibration_file"] = FLAGS_out;
  auto opt = [](bool has, double v) {
    return has ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  j["imu_to_gap1_offset_gon"] =
      opt(r.delta_estimated, file.delta_gon.value_or(0));
  j["imu_to_gap1_offset_sigma_mgon"] =
      opt(r.delta_estimated, file.delta_sigma_mgon);
  j["imu_to_gap1_tilt_mgon"] =
      opt(r.epsilon_estimated, file.epsilon_mgon.value_or(0));
  j["imu_to_gap1_tilt_sigma_mgon"] =
      opt(r.epsilon_estimated, file.epsilon_sigma_mgon);
  nlohmann::json scale = nlohmann::json::array(),
                 scale_sigma = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) {
    scale.push_back(opt(r.scale_estimated[i], file.scale_ppm[i].value_or(0)));
    scale_sigma.push_back(opt(r.scale_estimated[i], file.scale_sigma_ppm[i]));
  }
  j["gyro_scale_ppm"] = scale;
  j["gyro_scale_sigma_ppm"] = scale_sigma;
  j["estimated"] = {
      {"delta", r.delta_estimated},
      {"epsilon", r.epsilon_estimated},
      {"gyro_scale",
       {r.scale_estimated[0], r.scale_estimated[1], r.scale_estimated[2]}}};
  nlohmann::json cm = nlohmann::json::array(), km = nlohmann::json::array();
  for (int i = 0; i < corr.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array(), krow = row;
    for (int k = 0; k < corr.cols(); ++k) {
      row.push_back(corr(i, k));
      krow.push_back(file.covariance(i, k));
    }
    cm.push_back(row);
    km.push_back(krow);
  }
  j["correlation"] = {{"parameters", r.parameters}, {"matrix", cm}};
  j["covariance"] = {
      {"parameters", r.parameters}, {"units", file.Units()}, {"matrix", km}};
  j["variance_factor"] = r.batch.variance_factor;
  j["global_test"] = {{"statistic", r.batch.global_test.statistic},
                      {"quantile", r.batch.global_test.quantile},
                      {"passed", r.batch.global_test.passed}};
  j["max_ride_rotation_gon"] = {RadToGon(r.max_ride_rotation_rad(0)),
                                RadToGon(r.max_ride_rotation_rad(1)),
                                RadToGon(r.max_ride_rotation_rad(2))};
  j["messages"] = r.messages;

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
  std::cout << out.str();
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
