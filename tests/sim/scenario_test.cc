#include "sim/scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "io/errors.h"
#include "models/angle.h"
#include "tests/sim/sim_test_util.h"
#include "tests/test_util.h"

namespace azt {
namespace {

std::string Example(const std::string& name) {
  return std::string(AZT_SOURCE_DIR) + "/examples/scenarios/" + name;
}

TEST(Scenario, VerticalShaftExample) {
  const Scenario s = LoadScenario(Example("vertical_shaft.yaml"));
  EXPECT_EQ(s.name, "vertical shaft HIL");
  EXPECT_DOUBLE_EQ(s.rate_hz, 250.0);
  EXPECT_NEAR(RadToDeg(s.site.latitude_rad), 47.408, 1e-12);
  EXPECT_NEAR(RadToDeg(s.site.longitude_rad), 8.507, 1e-12);
  EXPECT_DOUBLE_EQ(s.site.height_m, 560.0);
  EXPECT_DOUBLE_EQ(s.imu.model.arw_deg_per_h_per_sqrt_hz, 0.55);
  EXPECT_DOUBLE_EQ(s.imu.model.bias_instability_deg_per_h, 0.025);
  EXPECT_DOUBLE_EQ(s.imu.model.bias_correlation_time_s, 1000.0);
  EXPECT_TRUE(s.imu.errors.white);
  EXPECT_TRUE(s.imu.errors.accel_bias);
  EXPECT_EQ(s.sets.count, 10);
  ASSERT_EQ(s.stations.size(), 2u);
  EXPECT_EQ(s.stations[0].name, "TOP");
  EXPECT_TRUE(s.stations[0].known);  // first station: the datum
  EXPECT_FALSE(s.stations[1].known);
  EXPECT_NEAR(RadToGon(s.stations[1].orientation_rad), 112.87654, 1e-12);
  ASSERT_EQ(s.static_periods.size(), 3u);
  EXPECT_EQ(s.static_periods[1].station, "BOTTOM");
  // 27 m down.
  EXPECT_DOUBLE_EQ(s.points[2].enu_m[2], -27.0);
  // Readings: 4, faces I, II, I, II, centred with 8 s spacing in [0, 70].
  const auto& r = s.static_periods[0].readings;
  ASSERT_EQ(r.size(), 4u);
  EXPECT_DOUBLE_EQ(r[0].time_s, 35.0 - 12.0);
  EXPECT_EQ(r[0].face, 1);
  EXPECT_EQ(r[1].face, 2);
  EXPECT_EQ(r[3].face, 2);
  EXPECT_NEAR(RadToGon(s.delta_rad), 100.4321, 1e-12);
  EXPECT_NEAR(RadToMgon(s.ac_sigma_rad), 0.5, 1e-12);
}

TEST(Scenario, AllExamplesLoad) {
  for (const char* name :
       {"vertical_shaft.yaml", "trolley.yaml", "handheld.yaml",
        "turning_table_level.yaml", "turning_table_tilted.yaml",
        "earth_rotation.yaml", "static_1h.yaml"}) {
    SCOPED_TRACE(name);
    const Scenario s = LoadScenario(Example(name));
    EXPECT_GE(s.static_periods.size(), 1u);
    EXPECT_FALSE(s.name.empty());
  }
  const Scenario e = LoadScenario(Example("earth_rotation.yaml"));
  ASSERT_EQ(e.static_periods.size(), 3u);
  EXPECT_TRUE(e.static_periods[1].readings.empty());  // tilted, no readings
  const Scenario h = LoadScenario(Example("static_1h.yaml"));
  EXPECT_DOUBLE_EQ(h.duration_s(), 3600.0);
}

TEST(Scenario, MapPointsKeepThePreviousValuesAndDefaults) {
  const std::string text = test::ScenarioText(
      "    - {t_s: 0, yaw_deg: 30, roll_deg: 1}\n"
      "    - {t_s: 10}\n"
      "    - {t_s: 20, north_m: 5}\n"
      "    - {t_s: 30}\n",
      "  - [0, 9]\n  - {interval: [21, 30], station: B, "
      "readings: {times_s: [22, 24.5], faces: [2]}}\n");
  const Scenario s = ParseScenario(text, "map.yaml");
  const auto third = text.begin() + static_cast<long>(text.find("{t_s: 20"));
  const int third_line =
      1 + static_cast<int>(std::count(text.begin(), third, '\n'));
  ASSERT_EQ(s.points.size(), 4u);
  EXPECT_DOUBLE_EQ(RadToDeg(s.points[1].attitude.yaw_rad), 30.0);
  EXPECT_DOUBLE_EQ(RadToDeg(s.points[3].attitude.roll_rad), 1.0);
  EXPECT_DOUBLE_EQ(s.points[3].enu_m[1], 5.0);
  EXPECT_EQ(s.points[2].line, third_line);  // 1-based line of that point
  const auto& r = s.static_periods[1].readings;
  ASSERT_EQ(r.size(), 2u);
  EXPECT_DOUBLE_EQ(r[1].time_s, 24.5);
  EXPECT_EQ(r[0].face, 2);
  EXPECT_EQ(r[1].face, 2);
  EXPECT_NEAR(RadToMgon(s.ac_sigma_rad), 0.5, 1e-12);  // default
  EXPECT_NEAR(RadToGon(s.zenith_rad), 100.0, 1e-12);   // default
  EXPECT_TRUE(s.stations[0].known);
  EXPECT_EQ(s.sets.count, 1);
  EXPECT_TRUE(s.sets.new_switch_on_per_set);
}

// Every YAML file bundled under examples/ (all of them scenarios) loads.
TEST(Scenario, EveryBundledYamlLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(
           std::string(AZT_SOURCE_DIR) + "/examples")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const Scenario s = LoadScenario(entry.path().string());
    EXPECT_FALSE(s.name.empty());
    EXPECT_GE(s.static_periods.size(), 1u);
    ++count;
  }
  EXPECT_GE(count, 11);
}

// The common YAML errors (io/yaml_check.h) with their exact line:col, as
// in campaign and calibration files.
TEST(Scenario, CommonYamlErrorsWithLineAndColumn) {
  const std::string base = test::ScenarioText(
      "    - [0, 0, 0, 0, 0, 0, 0]\n    - [10, 0, 0, 0, 0, 0, 0]\n",
      "  - [0, 8]\n");
  auto line_of = [&](const std::string& text, const std::string& what) {
    const std::size_t at = text.find(what);
    EXPECT_NE(at, std::string::npos) << what;
    return std::to_string(1 + std::count(text.begin(),
                                         text.begin() + static_cast<long>(at),
                                         '\n'));
  };
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = base;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  const std::string dup_top = base + "name: again\n";
  const std::string station_a = "  A: {orientation_gon: 37.12345}\n";
  struct Case {
    std::string text;
    std::string what;  // after "bad.yaml:"
  };
  const std::vector<Case> cases = {
      {replace("  accel_bias_mg: 0.05\n", "  accel_bias_mgg: 0.05\n"),
       line_of(base, "  accel_bias_mg:") +
           ":3: unknown key 'accel_bias_mgg' in imu; valid keys: "
           "arw_deg_per_h_per_sqrt_hz,"},
      {dup_top, line_of(dup_top, "name: again") +
                    ":1: key 'name' appears twice in the scenario (first at "
                    "line 1)"},
      {replace("  B: {", "  A: {orientation_gon: 1}\n  B: {"),
       line_of(base, "  B: {") +
           ":3: key 'A' appears twice in stations (first at line " +
           line_of(base, station_a) + ")"},
      {replace("tilt_mgon: 0.0}", "offset_gon: 0.0}"),
       line_of(base, "imu_to_gap1:") +
           ":37: key 'offset_gon' appears twice in imu_to_gap1 (first at "
           "line " +
           line_of(base, "imu_to_gap1:") + ")"},
      {replace("  bias_instability_deg_per_h: 0.025\n",
               "  bias_instability_deg_per_h: abc\n"),
       line_of(base, "  bias_instability_deg_per_h") +
           ":31: imu.bias_instability_deg_per_h: a number expected, got "
           "'abc'"},
      {replace("rate_hz: 250.000000\n", "rate_hz: 20000\n"),
       line_of(base, "rate_hz:") +
           ":10: rate_hz: a value in (0, 10000] Hz expected, got 20000"},
      {replace(station_a, "  A: {orientation_deg: 37.12345}\n"),
       line_of(base, station_a) +
           ":7: unknown key 'orientation_deg' in stations.A: wrong unit, "
           "orientation_gon (gon) expected"},
  };
  for (const Case& c : cases) {
    try {
      ParseScenario(c.text, "bad.yaml");
      ADD_FAILURE() << "no error for " << c.what;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("bad.yaml:" + c.what, 0), 0u)
          << e.what() << "\nexpected: " << c.what;
    }
  }
}

struct BadCase {
  const char* what;
  std::string text;
  int line;              // expected 1-based line
  const char* expected;  // substring of the message
};

TEST(Scenario, BadFilesGiveInputErrorWithLine) {
  const std::string good_points =
      "    - [0, 0, 0, 0, 0, 0, 0]\n"
      "    - [10, 0, 0, 0, 0, 0, 0]\n"
      "    - [20, 5, 0, 0, 0, 0, 90]\n"
      "    - [30, 5, 0, 0, 0, 0, 90]\n";
  const std::string good_periods = "  - [0, 8]\n  - [22, 30]\n";
  const std::string base = test::ScenarioText(good_points, good_periods);
  // The expected line is the line of the replaced text (1-based).
  int line = 0;
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = base;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    line = 1 + static_cast<int>(std::count(t.begin(), t.begin() + at, '\n'));
    return t.replace(at, from.size(), to);
  };
  auto at = [&](int) { return line; };
  const std::vector<BadCase> cases = {
      {"unknown key",
       replace("  accel_bias_mg: 0.05\n", "  accel_bias_mgg: 0.05\n"), at(0),
       "unknown key 'accel_bias_mgg'"},
      {"not a number",
       replace("  bias_instability_deg_per_h: 0.025\n",
               "  bias_instability_deg_per_h: abc\n"),
       at(0), "a number expected"},
      {"negative",
       replace("  arw_deg_per_h_per_sqrt_hz: 0.55\n",
               "  arw_deg_per_h_per_sqrt_hz: -1\n"),
       at(0), "imu.arw_deg_per_h_per_sqrt_hz: a value in [0, inf) expected"},
      {"missing rate", replace("rate_hz: 250.000000\n", ""), 1,
       "rate_hz"},  // the map
      {"static while moving", replace("  - [22, 30]\n", "  - [20, 30]\n"),
       at(0), "moves"},
      {"static inside the window", replace("  - [0, 8]\n", "  - [0, 9.5]\n"),
       at(0), "smoothing window"},
      {"time not increasing", replace("    - [20, 5,", "    - [5, 5,"), at(0),
       "greater than the previous"},
      {"short point",
       replace("    - [10, 0, 0, 0, 0, 0, 0]\n", "    - [10, 0, 0]\n"), at(0),
       "7 numbers"},
      {"station unknown",
       replace("  - [22, 30]\n", "  - {interval: [22, 30], station: Z}\n"),
       at(0), "not listed under stations"},
      {"reading outside",
       replace("  - [22, 30]\n",
               "  - {interval: [22, 30], station: A, "
               "readings: {times_s: [21]}}\n"),
       at(0), "outside its static period"},
      {"bad face",
       replace("  - [22, 30]\n",
               "  - {interval: [22, 30], station: A, "
               "readings: {faces: [3]}}\n"),
       at(0), "1 or 2 expected"},
      {"overlapping periods", replace("  - [22, 30]\n", "  - [5, 8]\n"), at(0),
       "time order"},
      {"bad switch", replace("white: false", "white: maybe"), at(0),
       "true or false"},
      {"bad yaml", replace("  - [22, 30]\n", "  - [22, 30\n"), 0,
       "YAML syntax error"},
      {"bad sets", base + "sets: {count: 0}\n",
       1 + static_cast<int>(std::count(base.begin(), base.end(), '\n')),
       "sets.count: a value in [1, 99] expected, got 0"},
      {"pitch 90",
       replace("    - [30, 5, 0, 0, 0, 0, 90]",
               "    - [30, 5, 0, 0, 0, 90, 90]"),
       at(0), "pitch"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.what);
    try {
      ParseScenario(c.text, "bad.yaml");
      ADD_FAILURE() << "no error for: " << c.what;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "bad.yaml");
      if (c.line > 0) {
        EXPECT_EQ(e.line(), c.line) << e.what();
      }
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(LoadScenario("/nonexistent/scenario.yaml"), InputError);
}

}  // namespace
}  // namespace azt
