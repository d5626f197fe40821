// Calibration file (io/calibration_file.h): write -> read round trip, null
// parameters, and every kind of bad file refused with file:line.
#include "io/calibration_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "io/errors.h"
#include "tests/test_util.h"

namespace azt {
namespace {

// Written with 10 significant digits: relative 5e-10 of each value.
constexpr double kWriteRelTol = 1e-9;

CalibrationFile Example() {
  CalibrationFile c;
  c.azt_version = "0.1.0";
  c.date_utc = "2026-12-13T14:00:00Z";
  c.source_campaign_name = "calibration";
  c.source_campaign_file = "/data/cal/campaign.yaml";
  c.imu_id = "KVH 1750 SN 4711";
  c.delta_gon = 100.43195123;
  c.delta_sigma_mgon = 84.1234;
  c.epsilon_mgon = 14.98765;
  c.epsilon_sigma_mgon = 1.91;
  c.scale_ppm = {101.25, -35.5, 57.125};
  c.scale_sigma_ppm = {8.8, 9.1, 1.1};
  const double s[5] = {84.1234, 1.91, 8.8, 9.1, 1.1};
  const double rho[5][5] = {{1, 0.1, -0.2, 0.05, 0.3},
                            {0.1, 1, 0, 0, 0.02},
                            {-0.2, 0, 1, 0.4, 0},
                            {0.05, 0, 0.4, 1, 0},
                            {0.3, 0.02, 0, 0, 1}};
  c.covariance.resize(5, 5);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) c.covariance(i, j) = rho[i][j] * s[i] * s[j];
  c.variance_factor = 1.0321;
  return c;
}

std::string WriteText(const std::string& name, const std::string& text) {
  const std::string path = test::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string Replace(std::string s, const std::string& a, const std::string& b) {
  const auto p = s.find(a);
  EXPECT_NE(p, std::string::npos) << a;
  if (p != std::string::npos) s.replace(p, a.size(), b);
  return s;
}

TEST(CalibrationFile, RoundTrip) {
  const CalibrationFile c = Example();
  const std::string path = test::TempDir() + "/calib.yaml";
  WriteCalibrationFile(path, c);
  const CalibrationFile r = LoadCalibrationFile(path);
  EXPECT_EQ(r.azt_version, c.azt_version);
  EXPECT_EQ(r.date_utc, c.date_utc);
  EXPECT_EQ(r.source_campaign_name, c.source_campaign_name);
  EXPECT_EQ(r.source_campaign_file, c.source_campaign_file);
  EXPECT_EQ(r.imu_id, c.imu_id);
  ASSERT_TRUE(r.delta_gon && r.epsilon_mgon);
  EXPECT_NEAR(*r.delta_gon, *c.delta_gon, kWriteRelTol * *c.delta_gon);
  EXPECT_NEAR(r.delta_sigma_mgon, c.delta_sigma_mgon, 1e-9 * 100);
  EXPECT_NEAR(*r.epsilon_mgon, *c.epsilon_mgon, kWriteRelTol * 15);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(r.scale_ppm[i]);
    EXPECT_NEAR(*r.scale_ppm[i], *c.scale_ppm[i], kWriteRelTol * 100);
    EXPECT_NEAR(r.scale_sigma_ppm[i], c.scale_sigma_ppm[i], kWriteRelTol * 10);
  }
  ASSERT_EQ(r.covariance.rows(), 5);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      EXPECT_NEAR(r.covariance(i, j), c.covariance(i, j),
                  kWriteRelTol * (std::abs(c.covariance(i, j)) + 1e-12));
  ASSERT_TRUE(r.variance_factor);
  EXPECT_NEAR(*r.variance_factor, 1.0321, 1e-9);
  // The text documents itself and is stable.
  const std::string text = FormatCalibrationFile(c);
  EXPECT_NE(text.find("# azt calibration"), std::string::npos);
  EXPECT_NE(text.find("format: azt-calibration/1"), std::string::npos);
  EXPECT_EQ(FormatCalibrationFile(r), text);
}

TEST(CalibrationFile, NullParametersAreNotDetermined) {
  CalibrationFile c = Example();
  c.epsilon_mgon.reset();
  c.scale_ppm[0].reset();
  c.scale_ppm[1].reset();
  // Keep delta and scale z: rows 0 and 4 of the example.
  Eigen::MatrixXd k(2, 2);
  k << c.covariance(0, 0), c.covariance(0, 4), c.covariance(4, 0),
      c.covariance(4, 4);
  c.covariance = k;
  const std::string path = test::TempDir() + "/calib.yaml";
  WriteCalibrationFile(path, c);
  const CalibrationFile r = LoadCalibrationFile(path);
  EXPECT_TRUE(r.delta_gon);
  EXPECT_FALSE(r.epsilon_mgon);
  EXPECT_FALSE(r.scale_ppm[0]);
  EXPECT_FALSE(r.scale_ppm[1]);
  EXPECT_TRUE(r.scale_ppm[2]);
  EXPECT_EQ(r.Parameters(),
            (std::vector<std::string>{"delta", "gyro_scale_z"}));
  EXPECT_EQ(r.covariance.rows(), 2);
}

// Each bad file: the line of the offending node and the expectation.
struct BadCase {
  std::string from, to;
  int line;
  std::string message;
};

TEST(CalibrationFile, BadFilesNameFileAndLine) {
  const std::string good = FormatCalibrationFile(Example());
  // Line numbers of the keys in the written text.
  auto line_of = [&](const std::string& key) {
    const auto p = good.find(key);
    return 1 +
           static_cast<int>(std::count(good.begin(), good.begin() + p, '\n'));
  };
  const std::vector<BadCase> cases = {
      {"format: azt-calibration/1", "format: azt-calibration/9",
       line_of("format:"), "format: 'azt-calibration/1' expected"},
      {"variance_factor:", "bogus: 1\nvariance_factor:",
       line_of("variance_factor:"), "unknown key 'bogus'"},
      {"imu_to_gap1_tilt_mgon: 14.98765", "imu_to_gap1_tilt_mgon: abc",
       line_of("imu_to_gap1_tilt_mgon:"),
       "imu_to_gap1_tilt_mgon: a number or null expected, got 'abc'"},
      {"imu_to_gap1_offset_sigma_mgon: 84.1234",
       "imu_to_gap1_offset_sigma_mgon: -1",
       line_of("imu_to_gap1_offset_sigma_mgon:"),
       "imu_to_gap1_offset_sigma_mgon: a value in (0, inf) mgon expected"},
      {"gyro_scale_ppm: [101.25, -35.5, 57.125]",
       "gyro_scale_ppm: [101.25, -35.5]", line_of("gyro_scale_ppm:"),
       "a list [x, y, z]"},
      {"units: [mgon, mgon, ppm, ppm, ppm]",
       "units: [mgon, mgon, ppm, ppm, mgon]", line_of("  units:"),
       "covariance.units"},
      // Diagonal disagrees with the sigma of delta.
      {"    - [7076.746", "    - [7000.746", line_of("    - [7076"),
       "expected to be its sigma squared"},
  };
  for (const BadCase& b : cases) {
    const std::string path = WriteText("bad.yaml", Replace(good, b.from, b.to));
    try {
      LoadCalibrationFile(path);
      ADD_FAILURE() << "accepted: " << b.to;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), b.line) << e.what();
      EXPECT_NE(e.message().find(b.message), std::string::npos) << e.what();
    }
  }
}

// The common YAML errors (io/yaml_check.h) with their exact position.
TEST(CalibrationFile, CommonYamlErrorsWithLineAndColumn) {
  const std::string good = FormatCalibrationFile(Example());
  auto line_of = [&](const std::string& key) {
    const auto p = good.find(key);
    return std::to_string(1 + std::count(good.begin(), good.begin() + p, '\n'));
  };
  const std::string path = test::TempDir() + "/common.yaml";
  struct Case {
    std::string from, to, what;
  };
  const std::vector<Case> cases = {
      {"variance_factor:", "bogus: 1\nvariance_factor:",
       line_of("variance_factor:") +
           ":1: unknown key 'bogus' in the calibration file; valid keys: "
           "format, azt_version,"},
      {"variance_factor:", "azt_version: \"0.2\"\nvariance_factor:",
       line_of("variance_factor:") +
           ":1: key 'azt_version' appears twice in the calibration file "
           "(first at line " +
           line_of("azt_version:") + ")"},
      {"imu_to_gap1_tilt_mgon: 14.98765", "imu_to_gap1_tilt_mgon: abc",
       line_of("imu_to_gap1_tilt_mgon:") +
           ":24: imu_to_gap1_tilt_mgon: a number or null expected, got "
           "'abc'"},
      {"imu_to_gap1_offset_sigma_mgon: 84.1234",
       "imu_to_gap1_offset_sigma_mgon: -1",
       line_of("imu_to_gap1_offset_sigma_mgon:") +
           ":32: imu_to_gap1_offset_sigma_mgon: a value in (0, inf) mgon "
           "expected, got -1"},
      {"imu_to_gap1_offset_sigma_mgon: 84.1234",
       "imu_to_gap1_offset_sigma_gon: 0.0841234",
       line_of("imu_to_gap1_offset_sigma_mgon:") +
           ":1: unknown key 'imu_to_gap1_offset_sigma_gon' in the "
           "calibration file: wrong unit, imu_to_gap1_offset_sigma_mgon "
           "(mgon) expected"},
  };
  for (const Case& c : cases) {
    std::ofstream(path) << Replace(good, c.from, c.to);
    try {
      LoadCalibrationFile(path);
      ADD_FAILURE() << "accepted: " << c.to;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path + ":" + c.what, 0), 0u)
          << e.what() << "\nexpected: " << c.what;
    }
  }
}

TEST(CalibrationFile, NonPositiveDefiniteCovarianceRefused) {
  CalibrationFile c = Example();
  // Correlation +0.99 between delta and scale x and -0.99 between delta
  // and scale y with +0.99 between x and y: not positive definite.
  const double sd = c.delta_sigma_mgon, sx = 8.8, sy = 9.1;
  c.covariance(0, 2) = c.covariance(2, 0) = 0.99 * sd * sx;
  c.covariance(0, 3) = c.covariance(3, 0) = -0.99 * sd * sy;
  c.covariance(2, 3) = c.covariance(3, 2) = 0.99 * sx * sy;
  const std::string path = WriteText("npd.yaml", FormatCalibrationFile(c));
  try {
    LoadCalibrationFile(path);
    ADD_FAILURE() << "non-PD covariance accepted";
  } catch (const InputError& e) {
    EXPECT_GT(e.line(), 0);
    EXPECT_NE(e.message().find("positive definite"), std::string::npos)
        << e.what();
  }
}

TEST(CalibrationFile, AsymmetricAndSyntaxErrors) {
  CalibrationFile c = Example();
  c.covariance(1, 0) += 0.5;
  const std::string path = WriteText("asym.yaml", FormatCalibrationFile(c));
  EXPECT_THROW(LoadCalibrationFile(path), InputError);
  const std::string syntax = WriteText("syntax.yaml", "format: [\n");
  try {
    LoadCalibrationFile(syntax);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_GT(e.line(), 0);
  }
  EXPECT_THROW(LoadCalibrationFile(test::TempDir() + "/missing.yaml"),
               InputError);
}

}  // namespace
}  // namespace azt
