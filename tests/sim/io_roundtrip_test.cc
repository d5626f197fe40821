// The simulator's files go through the project's own readers (io/): what
// azt simulate writes is what azt process will read.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "io/kvh_csv.h"
#include "io/tps_text.h"
#include "models/angle.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "tests/test_util.h"

namespace azt {
namespace {

TEST(SimulatorIo, KvhCsvAndTpsTextReadBackAsSimulated) {
  const Scenario s = LoadScenario(std::string(AZT_SOURCE_DIR) +
                                  "/examples/scenarios/vertical_shaft.yaml");
  SimulationOptions opt;
  opt.out_dir = test::TempDir() + "/io";
  opt.sets = 1;
  opt.keep_samples = true;
  const SimulationResult r = Simulate(s, opt);
  const SimulatedSet& set = r.sets[0];

  const ImuLog log = ReadKvhCsv(opt.out_dir + "/" + set.imu_file);
  ASSERT_EQ(log.samples.size(), set.samples.size());
  EXPECT_DOUBLE_EQ(log.nominal_rate_hz, 250.0);
  EXPECT_NEAR(log.measured_rate_hz, 250.0, 1e-6);
  EXPECT_EQ(log.sequence_gaps, 0);
  EXPECT_EQ(log.missing_samples, 0);
  EXPECT_EQ(log.bad_status_samples, 0);
  // Written with 9 decimals in deg/s and g: half a unit of the last digit.
  const double gyro_tol_rad_s = DegToRad(0.5e-9) * 1.01;
  const double accel_tol_m_s2 = 0.5e-9 * 9.80665 * 1.01;
  for (std::size_t k = 0; k < log.samples.size(); k += 97) {
    const ImuSample& a = log.samples[k];
    const ImuSample& b = set.samples[k];
    ASSERT_NEAR(a.time_s, b.time_s, 0.5e-6);
    for (int i = 0; i < 3; ++i) {
      ASSERT_NEAR(a.omega_ib_c_rad_s[i], b.omega_ib_c_rad_s[i], gyro_tol_rad_s);
      ASSERT_NEAR(a.f_ib_c_m_s2[i], b.f_ib_c_m_s2[i], accel_tol_m_s2);
    }
  }

  const std::vector<TpsReading> tps =
      ReadTpsText(opt.out_dir + "/" + set.tps_file);
  ASSERT_EQ(tps.size(), set.readings.size());
  for (std::size_t k = 0; k < tps.size(); ++k) {
    EXPECT_EQ(tps[k].station, set.readings[k].station);
    EXPECT_EQ(tps[k].face, set.readings[k].face);
    EXPECT_NEAR(tps[k].time_s, set.readings[k].time_s, 0.5e-3);
    // Face II reduced back to face I; 6 decimals of a gon.
    EXPECT_NEAR(
        RadToGon(AngleDifferenceRad(tps[k].hz_rad, set.readings[k].hz_rad)),
        0.0, 0.5e-6 * 1.01);
    EXPECT_NEAR(tps[k].v_rad, set.readings[k].v_rad, GonToRad(0.5e-6));
  }
  std::filesystem::remove_all(opt.out_dir);
}

}  // namespace
}  // namespace azt
