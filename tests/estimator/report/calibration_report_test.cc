// The calibration file, report text and JSON of `azt calibrate`
// (estimator/report/calibration_report.h) from a calibration result made by hand.
#include "estimator/report/calibration_report.h"

#include <gtest/gtest.h>

#include <string>

#include "models/angle.h"

namespace azt {
namespace {

// delta and scale z estimated; epsilon and scale x, y not.
batch::CalibrationResult Result() {
  batch::CalibrationResult r;
  r.delta_estimated = true;
  r.delta_rad = GonToRad(-300.0 + 0.1234);  // wraps to 100.1234 gon
  r.delta_sigma_rad = MgonToRad(0.5);
  r.epsilon_rad = MgonToRad(1.5);
  r.scale_estimated = {false, false, true};
  r.scale = Eigen::Vector3d(0.0, 0.0, 20e-6);
  r.scale_sigma = Eigen::Vector3d(0.0, 0.0, 2e-6);
  r.parameters = {"delta", "gyro_scale_z"};
  r.covariance.resize(2, 2);
  const double sd = MgonToRad(0.5), ss = 2e-6;
  r.covariance << sd * sd, 0.5 * sd * ss, 0.5 * sd * ss, ss * ss;
  r.batch.variance_factor = 1.1;
  r.batch.global_test.dof = 10;
  r.batch.global_test.passed = true;
  r.max_ride_rotation_rad = Eigen::Vector3d(0.1, 0.2, GonToRad(200.0));
  r.poses.push_back({"set01", 1, 4, GonToRad(0.5), GonToRad(99.0),
                     GonToRad(101.0)});
  r.messages = {"epsilon not determined"};
  return r;
}

CalibrationFile Source() {
  CalibrationFile header;
  header.azt_version = "0.1.0";
  header.date_utc = "2026-12-17T12:00:00Z";
  header.source_campaign_name = "cal";
  header.source_campaign_file = "/data/cal.yaml";
  header.imu_id = "KVH-1";
  return header;
}

TEST(CalibrationReport, FileInTheFilesUnits) {
  const CalibrationFile f = MakeCalibrationFile(Result(), Source());
  EXPECT_EQ(f.azt_version, "0.1.0");
  EXPECT_EQ(f.imu_id, "KVH-1");
  EXPECT_EQ(f.source_campaign_file, "/data/cal.yaml");
  ASSERT_TRUE(f.delta_gon.has_value());
  EXPECT_NEAR(*f.delta_gon, 100.1234, 1e-9);
  EXPECT_NEAR(f.delta_sigma_mgon, 0.5, 1e-12);
  EXPECT_FALSE(f.epsilon_mgon.has_value());
  EXPECT_FALSE(f.scale_ppm[0].has_value());
  ASSERT_TRUE(f.scale_ppm[2].has_value());
  EXPECT_NEAR(*f.scale_ppm[2], 20.0, 1e-9);
  EXPECT_NEAR(f.scale_sigma_ppm[2], 2.0, 1e-9);
  // Covariance in mgon^2, mgon ppm, ppm^2.
  EXPECT_NEAR(f.covariance(0, 0), 0.25, 1e-12);
  EXPECT_NEAR(f.covariance(0, 1), 0.5, 1e-12);
  EXPECT_NEAR(f.covariance(1, 1), 4.0, 1e-12);
  ASSERT_TRUE(f.variance_factor.has_value());
  EXPECT_DOUBLE_EQ(*f.variance_factor, 1.1);
  // Without redundancy no variance factor is written.
  batch::CalibrationResult r0 = Result();
  r0.batch.global_test.dof = 0;
  EXPECT_FALSE(MakeCalibrationFile(r0, Source()).variance_factor.has_value());
}

TEST(CalibrationReport, TextSaysWhatIsDeterminedAndWhatNot) {
  const batch::CalibrationResult r = Result();
  const CalibrationFile f = MakeCalibrationFile(r, Source());
  const std::string t = CalibrationReportText(r, f, "cal", 3, "out/calib.yaml");
  EXPECT_EQ(t.rfind("azt calibrate: cal (3 set(s), batch adjustment, ", 0), 0u)
      << t;
  EXPECT_NE(t.find("  delta   (IMU-to-GAP1 offset)     100.12340 gon   sigma "
                   "   0.500 mgon\n"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("  epsilon (edge tilt)           not determined (fixed at "
                   "1.500 mgon)\n"),
            std::string::npos);
  EXPECT_NE(t.find("  gyro scale x                  not determined (fixed at "
                   "0 ppm)\n"),
            std::string::npos);
  EXPECT_NE(t.find("  gyro scale z                         20.00 ppm   sigma "
                   "    2.00 ppm\n"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("correlation matrix:"), std::string::npos);
  EXPECT_NE(t.find("        0.500"), std::string::npos);  // rho = 0.5
  EXPECT_NE(t.find("global test passed"), std::string::npos);
  EXPECT_NE(t.find("z 200.0 gon"), std::string::npos);
  EXPECT_NE(t.find("  set01    period  2: 4 readings, tilt 0.500 gon, V "
                   "99.000..101.000 gon\n"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("note: epsilon not determined\n"), std::string::npos);
  EXPECT_EQ(t.substr(t.size() - 39), "\ncalibration written to out/calib.yaml\n");
}

TEST(CalibrationReport, JsonNullsWhatIsNotEstimated) {
  const batch::CalibrationResult r = Result();
  const CalibrationFile f = MakeCalibrationFile(r, Source());
  const nlohmann::json j = CalibrationReportJson(r, f, "cal", "c.yaml");
  EXPECT_EQ(j["campaign"], "cal");
  EXPECT_EQ(j["calibration_file"], "c.yaml");
  EXPECT_NEAR(j["imu_to_gap1_offset_gon"].get<double>(), 100.1234, 1e-9);
  EXPECT_TRUE(j["imu_to_gap1_tilt_mgon"].is_null());
  EXPECT_TRUE(j["imu_to_gap1_tilt_sigma_mgon"].is_null());
  EXPECT_TRUE(j["gyro_scale_ppm"][0].is_null());
  EXPECT_NEAR(j["gyro_scale_ppm"][2].get<double>(), 20.0, 1e-9);
  EXPECT_EQ(j["estimated"]["epsilon"], false);
  EXPECT_EQ(j["estimated"]["gyro_scale"], nlohmann::json({false, false, true}));
  EXPECT_NEAR(j["correlation"]["matrix"][0][1].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(j["covariance"]["matrix"][1][1].get<double>(), 4.0, 1e-12);
  EXPECT_EQ(j["covariance"]["parameters"],
            nlohmann::json({"delta", "gyro_scale_z"}));
  EXPECT_EQ(j["global_test"]["passed"], true);
  EXPECT_EQ(j["messages"].size(), 1u);
}

}  // namespace
}  // namespace azt
