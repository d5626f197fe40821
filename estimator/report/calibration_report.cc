#include "estimator/report/calibration_report.h"

#include <cstdio>
#include <sstream>
#include <utility>

#include "models/angle.h"

namespace azt {
namespace {

// Calibration parameters at the file edge: delta and epsilon in mgon,
// scale in ppm (the covariance's units).
double EdgeScale(const std::string& name) {
  return name.rfind("gyro_scale", 0) == 0 ? 1e6 : RadToMgon(1.0);
}

// The estimated parameters with their sigma, one line each.
void WriteParameters(const batch::CalibrationResult& r,
                     const CalibrationFile& f, std::ostream& out) {
  char line[320];
  if (r.delta_estimated) {
    std::snprintf(line, sizeof(line),
                  "  delta   (IMU-to-GAP1 offset)  %12.5f gon   sigma %8.3f "
                  "mgon\n",
                  *f.delta_gon, f.delta_sigma_mgon);
    out << line;
  }
  if (r.epsilon_estimated) {
    std::snprintf(line, sizeof(line),
                  "  epsilon (edge tilt)           %12.3f mgon  sigma %8.3f "
                  "mgon\n",
                  *f.epsilon_mgon, f.epsilon_sigma_mgon);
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
                    "xyz"[i], *f.scale_ppm[i], f.scale_sigma_ppm[i]);
    } else {
      std::snprintf(line, sizeof(line),
                    "  gyro scale %c                  not determined (fixed "
                    "at 0 ppm)\n",
                    "xyz"[i]);
    }
    out << line;
  }
}

// The correlation matrix, the global test, the rotations, the poses and the
// notes.
void WriteAdjustment(const batch::CalibrationResult& r, std::ostream& out) {
  char line[320];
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
}

}  // namespace

CalibrationFile MakeCalibrationFile(const batch::CalibrationResult& r,
                                    CalibrationFile header) {
  CalibrationFile f = std::move(header);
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

std::string CalibrationReportText(const batch::CalibrationResult& r,
                                  const CalibrationFile& file,
                                  const std::string& campaign_name,
                                  std::size_t sets,
                                  const std::string& calibration_path) {
  std::ostringstream out;
  out << "azt calibrate: " << campaign_name << " (" << sets
      << " set(s), batch adjustment, " << r.batch.num_residuals
      << " residuals)\n\n";
  WriteParameters(r, file, out);
  WriteAdjustment(r, out);
  out << "\ncalibration written to " << calibration_path << "\n";
  return out.str();
}

nlohmann::json CalibrationReportJson(const batch::CalibrationResult& r,
                                     const CalibrationFile& file,
                                     const std::string& campaign_name,
                                     const std::string& calibration_path) {
  const Eigen::MatrixXd corr = r.Correlation();
  nlohmann::json j;
  j["campaign"] = campaign_name;
  j["calibration_file"] = calibration_path;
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
  return j;
}

}  // namespace azt
