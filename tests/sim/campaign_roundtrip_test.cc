// campaign.yaml as azt simulate writes it is read by io/campaign.h
// (LoadCampaign, docs/campaign.md) as it is, with the simulated truth in it.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "io/campaign.h"
#include "io/errors.h"
#include "models/angle.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "tests/test_util.h"

namespace azt {
namespace {

Scenario Example(const std::string& name) {
  return LoadScenario(std::string(AZT_SOURCE_DIR) + "/examples/scenarios/" +
                      name);
}

TEST(CampaignRoundTrip, LoadCampaignReadsTheSimulatedCampaign) {
  const Scenario s = Example("vertical_shaft.yaml");
  SimulationOptions opt;
  opt.out_dir = test::TempDir() + "/campaign";
  opt.sets = 2;
  const SimulationResult r = Simulate(s, opt);
  const Campaign c = LoadCampaign(opt.out_dir + "/campaign.yaml");
  EXPECT_EQ(c.name, "vertical shaft HIL");
  EXPECT_DOUBLE_EQ(c.latitude_deg, 47.408);
  EXPECT_DOUBLE_EQ(c.longitude_deg, 8.507);
  EXPECT_DOUBLE_EQ(c.height_m, 560.0);
  EXPECT_DOUBLE_EQ(c.imu.arw_deg_per_h_per_sqrt_hz, 0.55);
  EXPECT_DOUBLE_EQ(c.imu.bias_instability_deg_per_h, 0.025);
  EXPECT_DOUBLE_EQ(c.imu.bias_correlation_time_s, 1000.0);
  EXPECT_DOUBLE_EQ(c.imu.bias_offset_deg_per_h, 2.0);
  EXPECT_DOUBLE_EQ(c.imu_rate_hz, 250.0);
  EXPECT_DOUBLE_EQ(c.ac_sigma_mgon, 0.5);
  ASSERT_TRUE(c.imu_to_gap1_offset_gon.has_value());
  EXPECT_DOUBLE_EQ(*c.imu_to_gap1_offset_gon, 100.4321);
  ASSERT_TRUE(c.imu_to_gap1_tilt_mgon.has_value());
  EXPECT_DOUBLE_EQ(*c.imu_to_gap1_tilt_mgon, 0.0);
  ASSERT_EQ(c.stations.size(), 2u);
  const StationSpec* top = c.FindStation("TOP");
  const StationSpec* bottom = c.FindStation("BOTTOM");
  ASSERT_NE(top, nullptr);
  ASSERT_NE(bottom, nullptr);
  ASSERT_TRUE(top->orientation_gon.has_value());
  EXPECT_DOUBLE_EQ(*top->orientation_gon, 37.12345);
  EXPECT_DOUBLE_EQ(top->sigma_mgon, 0.0);
  EXPECT_FALSE(bottom->orientation_gon.has_value());
  ASSERT_EQ(c.sets.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(c.sets[i].name, r.sets[i].name);
    EXPECT_TRUE(std::filesystem::exists(c.sets[i].imu_path));
    ASSERT_EQ(c.sets[i].tps.size(), 1u);
    ASSERT_EQ(c.sets[i].tps[0].readings.size(), r.sets[i].readings.size());
    for (std::size_t k = 0; k < r.sets[i].readings.size(); ++k) {
      EXPECT_NEAR(
          RadToGon(AngleDifferenceRad(c.sets[i].tps[0].readings[k].hz_rad,
                                      r.sets[i].readings[k].hz_rad)),
          0.0, 0.6e-6);  // 6 decimals of a gon in the file
    }
  }
  EXPECT_EQ(c.processing.method, Method::kBatch);
  EXPECT_TRUE(c.processing.static_intervals_auto);
  std::filesystem::remove_all(opt.out_dir);
}

TEST(CampaignRoundTrip, EveryExampleScenarioGivesALoadableCampaign) {
  for (const char* name :
       {"trolley.yaml", "handheld.yaml", "turning_table_level.yaml",
        "turning_table_tilted.yaml", "earth_rotation.yaml"}) {
    SCOPED_TRACE(name);
    Scenario s = Example(name);
    SimulationOptions opt;
    opt.out_dir = test::TempDir() + "/ex";
    opt.sets = 1;
    Simulate(s, opt);
    const Campaign c = LoadCampaign(opt.out_dir + "/campaign.yaml");
    // Closed loops: TS known, TS2 (the same set-up) unknown.
    ASSERT_EQ(c.stations.size(), 2u);
    EXPECT_TRUE(c.FindStation("TS")->orientation_gon.has_value());
    EXPECT_FALSE(c.FindStation("TS2")->orientation_gon.has_value());
    std::filesystem::remove_all(opt.out_dir);
  }
}

}  // namespace
}  // namespace azt
