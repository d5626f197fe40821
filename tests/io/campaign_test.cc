#include "io/campaign.h"

#include <gtest/gtest.h>

#include <fstream>

#include "io/errors.h"
#include "io/log_writer.h"
#include "tests/test_util.h"

namespace azt {
namespace {

// A folder with the data files a campaign names.
class CampaignTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::TempDir();
    KvhCsvWriter w(dir_ + "/set01_imu.csv", 250.0);
    w.Write(ImuSample());
    w.Commit();
    std::ofstream(dir_ + "/set01_tps.txt")
        << "TOP 1.0 10.0\nBOTTOM 5.0 20.0 100 1\n";
    std::ofstream(dir_ + "/top.gsi")
        << "*110001+0000000000000AC1 21.022+0000000003545100\n"
           "*110002+0000000000000AC1 21.022+0000000023545130 "
           "22.022+0000000029999870\n";
    std::ofstream(dir_ + "/calib.yaml") << "x: 1\n";
  }

  std::string Write(const std::string& text) {
    const std::string path = dir_ + "/campaign.yaml";
    std::ofstream(path) << text;
    return path;
  }

  InputError Error(const std::string& text) {
    const std::string path = Write(text);
    try {
      LoadCampaign(path);
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      return e;
    }
    ADD_FAILURE() << "no error for\n" << text;
    return InputError("", 0, "");
  }

  std::string dir_;
};

const char kGood[] = R"(name: elevator HIL
site: {latitude_deg: 47.408, longitude_deg: 8.507, height_m: 560}
imu:
  arw_deg_per_h_per_sqrt_hz: 0.55
  bias_instability_deg_per_h: 0.025
  bias_correlation_time_s: 1000
  rate_hz: 250
  rotation_format: rate
  axes: [x, -y, -z]
tps: {ac_sigma_mgon: 0.5}
imu_to_gap1_offset_gon: 100.4321
imu_to_gap1_tilt_mgon: estimate
calibration: calib.yaml
stations:
  TOP:    {orientation_gon: 37.12345, sigma_mgon: 0.0}
  BOTTOM: {}
  TS2:
sets:
  - {name: set01, imu: set01_imu.csv, tps: set01_tps.txt}
  - {name: set02, imu: set01_imu.csv, tps: [set01_tps.txt, {file: top.gsi, station: TOP, periods: [1, 3]}],
     tps_time_offset_s: 0.5,
     static_intervals: [[0, 68.5], [101.2, 170.0]]}
processing:
  method: euler3d
  static_intervals: auto
  bias_drift: auto
)";

TEST_F(CampaignTest, LoadsTheSpecSchema) {
  const Campaign c = LoadCampaign(Write(kGood));
  EXPECT_EQ(c.name, "elevator HIL");
  EXPECT_DOUBLE_EQ(c.latitude_deg, 47.408);
  EXPECT_DOUBLE_EQ(c.height_m, 560.0);
  EXPECT_DOUBLE_EQ(c.imu.arw_deg_per_h_per_sqrt_hz, 0.55);
  EXPECT_DOUBLE_EQ(c.imu.bias_correlation_time_s, 1000.0);
  EXPECT_DOUBLE_EQ(c.imu_rate_hz, 250.0);
  EXPECT_EQ(c.C_c_sensor,
            Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix());
  EXPECT_EQ(c.ImuOptions().nominal_rate_hz, 250.0);
  ASSERT_TRUE(c.imu_to_gap1_offset_gon.has_value());
  EXPECT_DOUBLE_EQ(*c.imu_to_gap1_offset_gon, 100.4321);
  EXPECT_FALSE(c.imu_to_gap1_tilt_mgon.has_value());  // 'estimate'
  ASSERT_TRUE(c.calibration_path.has_value());
  ASSERT_EQ(c.stations.size(), 3u);
  EXPECT_EQ(c.stations[0].name, "TOP");
  EXPECT_DOUBLE_EQ(*c.stations[0].orientation_gon, 37.12345);
  EXPECT_FALSE(c.stations[1].orientation_gon.has_value());
  EXPECT_FALSE(c.stations[2].orientation_gon.has_value());
  ASSERT_EQ(c.sets.size(), 2u);
  EXPECT_EQ(c.sets[0].imu_path, dir_ + "/set01_imu.csv");
  EXPECT_FALSE(c.sets[0].static_intervals.has_value());
  ASSERT_EQ(c.sets[1].tps.size(), 2u);
  EXPECT_TRUE(c.sets[1].tps[1].gsi);
  EXPECT_EQ(c.sets[1].tps[1].station, "TOP");
  ASSERT_EQ(c.sets[1].tps[1].readings.size(), 2u);
  EXPECT_EQ(c.sets[1].tps[1].readings[1].period, 3);
  EXPECT_EQ(c.sets[1].tps[0].readings.size(), 2u);
  EXPECT_DOUBLE_EQ(c.sets[1].tps_time_offset_s, 0.5);
  ASSERT_TRUE(c.sets[1].static_intervals.has_value());
  EXPECT_DOUBLE_EQ((*c.sets[1].static_intervals)[1].t0_s, 101.2);
  EXPECT_EQ(c.processing.method, Method::kEuler3d);
  EXPECT_TRUE(c.processing.static_intervals_auto);
  EXPECT_EQ(c.processing.bias_drift, "auto");
}

// Replaces the first occurrence of `from` in the good campaign.
std::string Edit(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST_F(CampaignTest, ErrorsNameLineAndWhatWasExpected) {
  struct Case {
    std::string text;
    int line;
    const char* says;
  };
  const Case cases[] = {
      {Edit("tps: {ac_sigma_mgon: 0.5}", "tps: {ac_sigma: 0.5}"), 10,
       "unknown key 'ac_sigma' in tps; valid keys: ac_sigma_mgon"},
      {Edit("  rate_hz: 250\n", "  rate_hz: fast\n"), 7,
       "imu.rate_hz: a number expected, got 'fast'"},
      {Edit("  rate_hz: 250\n", "  rate_hz: -1\n"), 7,
       "imu.rate_hz: a value in (0, inf) Hz"},
      {Edit("  arw_deg_per_h_per_sqrt_hz: 0.55\n", ""), 4,
       "missing required key 'arw_deg_per_h_per_sqrt_hz' in imu"},
      {Edit("  axes: [x, -y, -z]", "  axes: [y, x, z]"), 9, "left-handed"},
      {Edit("imu_to_gap1_offset_gon: 100.4321", "imu_to_gap1_offset_gon: soon"),
       11, "a number or 'estimate' expected"},
      {Edit("calibration: calib.yaml", "calibration: nope.yaml"), 13,
       "file 'nope.yaml' does not exist"},
      {Edit("imu: set01_imu.csv, tps: set01_tps.txt}",
            "imu: missing.csv, tps: set01_tps.txt}"),
       19, "set set01.imu: file 'missing.csv' does not exist"},
      {Edit("imu: set01_imu.csv, tps: set01_tps.txt}",
            "imu: set01_tps.txt, tps: set01_tps.txt}"),
       19, "not a KVH CSV or binary log"},
      {Edit("  BOTTOM: {}\n", ""), 18, "station 'BOTTOM' of"},
      {Edit("{file: top.gsi, station: TOP, periods: [1, 3]}", "top.gsi"), 20,
       "does not name its station"},
      {Edit("station: TOP, periods", "station: NORTH, periods"), 20,
       "station 'NORTH' of"},
      {Edit("[[0, 68.5], [101.2, 170.0]]", "[[0, 68.5], [60, 170.0]]"), 22,
       "must not overlap"},
      {Edit("  method: euler3d", "  method: kalman"), 24,
       "euler1d, euler3d or batch expected"},
      {Edit("  - {name: set01,", "  - {nam: set01,"), 19,
       "unknown key 'nam' in a set"},
      {Edit("BOTTOM: {}", "BOTTOM: {orientation_gon: 400}"), 16,
       "[0, 400) gon"},
      {Edit("name: elevator HIL\n", "name: elevator HIL\nname: again\n"), 2,
       "appears twice"},
      {Edit("latitude_deg: 47.408", "latitude_deg: [1, 2]"), 2,
       "site.latitude_deg: a number expected"},
      {Edit("tps: {ac_sigma_mgon: 0.5}", "tps: {ac_sigma_mgon: 0.5"), 11,
       "YAML syntax error"},
  };
  for (const Case& c : cases) {
    const InputError e = Error(c.text);
    EXPECT_EQ(e.line(), c.line) << c.says << ": " << e.what();
    EXPECT_NE(e.message().find(c.says), std::string::npos) << e.what();
  }
}

// The common YAML errors (io/yaml_check.h) with their exact file:line:col,
// `processing:` included.
TEST_F(CampaignTest, CommonYamlErrorsWithLineAndColumn) {
  struct Case {
    std::string text;
    std::string what;  // after "path:"
  };
  const Case cases[] = {
      {Edit("tps: {ac_sigma_mgon: 0.5}", "tps: {ac_sigma: 0.5}"),
       "10:7: unknown key 'ac_sigma' in tps; valid keys: ac_sigma_mgon"},
      {Edit("  bias_drift: auto\n", "  bias_drift: auto\n  outlier_alpha: 0.001\n"),
       "27:3: unknown key 'outlier_alpha' in processing; valid keys: method, "
       "static_intervals, bias_drift, variance_components"},
      {Edit("  bias_drift: auto\n", "  bias_drift: auto\n  method: batch\n"),
       "27:3: key 'method' appears twice in processing (first at line 24)"},
      {Edit("  TS2:\n", "  TS2:\n  TOP: {}\n"),
       "18:3: key 'TOP' appears twice in stations (first at line 15)"},
      {Edit("  rate_hz: 250\n", "  rate_hz: fast\n"),
       "7:12: imu.rate_hz: a number expected, got 'fast'"},
      {Edit("BOTTOM: {}", "BOTTOM: {orientation_gon: 400}"),
       "16:29: BOTTOM.orientation_gon: a value in [0, 400) gon expected, got "
       "400"},
      {Edit("sigma_mgon: 0.0}", "sigma_gon: 0.0}"),
       "15:39: unknown key 'sigma_gon' in station TOP: wrong unit, sigma_mgon "
       "(mgon) expected; valid keys: orientation_gon, sigma_mgon,"},
      {Edit("  - {name: set01,", "  - {name: set01, name: set00,"),
       "19:19: key 'name' appears twice in a set (first at line 19)"},
  };
  for (const Case& c : cases) {
    const std::string path = Write(c.text);
    try {
      LoadCampaign(path);
      ADD_FAILURE() << "no error for " << c.what;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path + ":" + c.what, 0), 0u)
          << e.what() << "\nexpected: " << c.what;
    }
  }
}

TEST_F(CampaignTest, GsiPeriodCountMismatchIsAnError) {
  const InputError e = Error(Edit("periods: [1, 3]", "periods: [1]"));
  EXPECT_EQ(e.line(), 20);
  EXPECT_NE(
      e.message().find("periods gives 1 entries but top.gsi holds 2 readings"),
      std::string::npos)
      << e.what();
}

TEST_F(CampaignTest, StationReferenceForTheNetworkExport) {
  const Campaign c = LoadCampaign(Write(
      Edit("  BOTTOM: {}\n",
           "  BOTTOM: {reference: {target: P12, hz_gon: 123.4567, sigma_mgon: "
           "0.15}}\n")));
  const StationSpec* bottom = c.FindStation("BOTTOM");
  ASSERT_NE(bottom, nullptr);
  ASSERT_TRUE(bottom->reference.has_value());
  EXPECT_EQ(bottom->reference->target, "P12");
  EXPECT_DOUBLE_EQ(bottom->reference->hz_gon, 123.4567);
  EXPECT_DOUBLE_EQ(bottom->reference->sigma_mgon, 0.15);
  EXPECT_EQ(bottom->reference->yaml_line, 16);
  EXPECT_FALSE(c.FindStation("TOP")->reference.has_value());
  // sigma_mgon is optional (0: the reading is taken as exact).
  const Campaign d = LoadCampaign(Write(Edit(
      "  BOTTOM: {}\n", "  BOTTOM: {reference: {target: P12, hz_gon: 0}}\n")));
  EXPECT_DOUBLE_EQ(d.FindStation("BOTTOM")->reference->sigma_mgon, 0.0);
  EXPECT_FALSE(d.FindStation("BOTTOM")->reference_azimuth_gon.has_value());
  // The network azimuth to the target, for the reference_target check.
  const Campaign a = LoadCampaign(Write(
      Edit("  BOTTOM: {}\n",
           "  BOTTOM: {reference: {target: P12, hz_gon: 1, azimuth_gon: "
           "236.5, azimuth_sigma_mgon: 0.3}}\n")));
  ASSERT_TRUE(a.FindStation("BOTTOM")->reference_azimuth_gon.has_value());
  EXPECT_DOUBLE_EQ(*a.FindStation("BOTTOM")->reference_azimuth_gon, 236.5);
  EXPECT_DOUBLE_EQ(a.FindStation("BOTTOM")->reference_azimuth_sigma_mgon, 0.3);
}

TEST_F(CampaignTest, StationReferenceErrorsNameTheLine) {
  struct Case {
    std::string reference;
    const char* says;
  };
  const Case cases[] = {
      {"{target: P12}", "missing required key 'hz_gon' in BOTTOM.reference"},
      {"{hz_gon: 1}", "missing required key 'target' in BOTTOM.reference"},
      {"{target: P12, hz_gon: 400}",
       "BOTTOM.reference.hz_gon: a value in [0, 400) gon"},
      {"{target: P12, hz_gon: -0.1}", "[0, 400) gon"},
      {"{target: P12, hz_gon: north}",
       "BOTTOM.reference.hz_gon: a number expected, got 'north'"},
      {"{target: P12, hz_gon: 1, sigma_mgon: -1}",
       "BOTTOM.reference.sigma_mgon: a value in [0, inf) mgon"},
      {"{target: P12, hz_gon: 1, hz_mgon: 1}",
       "unknown key 'hz_mgon' in BOTTOM.reference; valid keys: target, hz_gon, "
       "sigma_mgon"},
      {"{target: P12, hz_gon: 1, azimuth_gon: 400}",
       "BOTTOM.reference.azimuth_gon: a value in [0, 400) gon"},
      {"{target: P12, hz_gon: 1, azimuth_sigma_mgon: 0.3}",
       "azimuth_sigma_mgon: given without azimuth_gon"},
      {"{target: P12, hz_gon: 1, azimuth_gon: 1, azimuth_sigma_mgon: -1}",
       "BOTTOM.reference.azimuth_sigma_mgon: a value in [0, inf) mgon"},
      {"{target: BOTTOM, hz_gon: 1}", "a point other than the station itself"},
      {"{target: 'P 12', hz_gon: 1}", "without blanks"},
      {"P12", "{target: POINT, hz_gon: READING} expected"},
  };
  for (const Case& c : cases) {
    const InputError e = Error(
        Edit("  BOTTOM: {}\n", "  BOTTOM: {reference: " + c.reference + "}\n"));
    EXPECT_EQ(e.line(), 16) << c.says << ": " << e.what();
    EXPECT_NE(e.message().find(c.says), std::string::npos) << e.what();
  }
}

// Replaces the first occurrence of `from` in `text`.
std::string EditText(std::string text, const std::string& from,
                     const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST_F(CampaignTest, StationPositionsAndBiasDrift) {
  std::string text = Edit(
      "  TOP:    {orientation_gon: 37.12345, sigma_mgon: 0.0}\n",
      "  TOP:    {orientation_gon: 37.12345, position: {east_m: -500.5, "
      "up_m: 2}}\n");
  text = EditText(text, "  BOTTOM: {}\n",
              "  BOTTOM: {position: {latitude_deg: 47.5, longitude_deg: 8.6}}\n");
  text = EditText(text, "  bias_drift: auto\n", "  bias_drift: gauss_markov\n");
  const Campaign c = LoadCampaign(Write(text));
  const StationSpec* top = c.FindStation("TOP");
  ASSERT_TRUE(top && top->position);
  EXPECT_FALSE(top->position->geodetic);
  EXPECT_EQ(top->position->east_m, -500.5);
  EXPECT_EQ(top->position->north_m, 0.0);
  EXPECT_EQ(top->position->up_m, 2.0);
  const StationSpec* bottom = c.FindStation("BOTTOM");
  ASSERT_TRUE(bottom && bottom->position);
  EXPECT_TRUE(bottom->position->geodetic);
  EXPECT_EQ(bottom->position->latitude_deg, 47.5);
  EXPECT_EQ(bottom->position->longitude_deg, 8.6);
  EXPECT_EQ(bottom->position->height_m, 560.0);  // the site's by default
  EXPECT_FALSE(c.FindStation("TS2")->position);
  EXPECT_EQ(c.processing.bias_drift, "gauss_markov");
  EXPECT_FALSE(c.processing.variance_components);  // not given
}

TEST_F(CampaignTest, VarianceComponentsKey) {
  const Campaign on = LoadCampaign(Write(Edit(
      "  bias_drift: auto\n", "  bias_drift: auto\n  variance_components: true\n")));
  EXPECT_TRUE(on.processing.variance_components);
  const InputError e = Error(Edit(
      "  bias_drift: auto\n",
      "  bias_drift: auto\n  variance_components: yes please\n"));
  EXPECT_EQ(e.line(), 27) << e.what();
  EXPECT_NE(e.message().find("true or false expected"), std::string::npos)
      << e.what();
}

TEST_F(CampaignTest, BadStationPositionsAndBiasDriftNameTheLine) {
  struct Case {
    std::string text;
    int line;
    const char* says;
  };
  const Case cases[] = {
      {Edit("  BOTTOM: {}\n",
            "  BOTTOM: {position: {east_m: 1, latitude_deg: 47}}\n"),
       16, "either {latitude_deg, longitude_deg, height_m} or local offsets"},
      {Edit("  BOTTOM: {}\n", "  BOTTOM: {position: {}}\n"), 16,
       "either {latitude_deg"},
      {Edit("  BOTTOM: {}\n", "  BOTTOM: {position: {east: 1}}\n"), 16,
       "unknown key 'east' in BOTTOM.position"},
      {Edit("  BOTTOM: {}\n", "  BOTTOM: {position: {north_m: far}}\n"), 16,
       "BOTTOM.position.north_m: a number expected, got 'far'"},
      {Edit("  BOTTOM: {}\n", "  BOTTOM: {position: {latitude_deg: 47}}\n"),
       16, "missing required key 'longitude_deg' in BOTTOM.position"},
      {Edit("  BOTTOM: {}\n",
            "  BOTTOM: {position: {east_m: 3, height_m: 500}}\n"),
       16, "with local offsets give up_m"},
      {Edit("  BOTTOM: {}\n", "  BOTTOM: {position: [1, 2, 3]}\n"), 16,
       "BOTTOM.position: a mapping"},
      {Edit("  bias_drift: auto\n", "  bias_drift: random_walk\n"), 26,
       "auto, constant or gauss_markov expected"},
  };
  for (const Case& c : cases) {
    const InputError e = Error(c.text);
    EXPECT_EQ(e.line(), c.line) << c.says << ": " << e.what();
    EXPECT_NE(e.message().find(c.says), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace azt

namespace azt {
namespace {

TEST_F(CampaignTest, DecimalCommaIsNamed) {
  // In a flow mapping the comma splits the entry into two.
  InputError e = Error(Edit("{orientation_gon: 37.12345, sigma_mgon: 0.0}",
                            "{orientation_gon: 37,12345, sigma_mgon: 0.0}"));
  EXPECT_EQ(e.line(), 15);
  EXPECT_NE(e.message().find("a decimal comma?"), std::string::npos)
      << e.what();
  EXPECT_NE(e.message().find("write orientation_gon: 37.12345"),
            std::string::npos)
      << e.what();
  EXPECT_EQ(e.message().find("unknown key"), std::string::npos);
  // In a block mapping it stays in the value.
  e = Error(Edit("  rate_hz: 250\n", "  rate_hz: 250,5\n"));
  EXPECT_EQ(e.line(), 7);
  EXPECT_NE(e.message().find("a decimal comma"), std::string::npos)
      << e.what();
  EXPECT_NE(e.message().find("250.5"), std::string::npos);
}

TEST_F(CampaignTest, MethodGivenOrNot) {
  EXPECT_TRUE(LoadCampaign(Write(kGood)).processing.method_given);
  const Campaign c = LoadCampaign(Write(Edit("  method: euler3d\n", "")));
  EXPECT_FALSE(c.processing.method_given);
  EXPECT_EQ(c.processing.method, Method::kBatch);
}

// set01 and set02 share set01_tps.txt (TOP at 1.0 s line 1, BOTTOM at
// 5.0 s line 2); set02 also reads top.gsi.
TEST_F(CampaignTest, ExclusionsOfEveryKind) {
  std::ofstream(dir_ + "/set03_tps.txt") << "TOP 1.0 10,0\n";  // broken
  const std::string text =
      EditText(kGood, "processing:\n",
               "  - {name: set03, imu: missing.csv, tps: set03_tps.txt}\n"
               "processing:\n") +
      "exclude:\n"
      "  - {set: set03, reason: tripod knocked}\n"
      "  - {set: set01, station: BOTTOM, reason: prism fogged}\n"
      "  - {set: set02, reading: set01_tps.txt:2, reason: wrong target}\n"
      "  - {set: set01, station: TOP, time_s: 1.3, reason: double pointing}\n"
      "  - {set: set02, imu_time_s: [10, 20.5], reason: leaned on the rail}\n";
  const Campaign c = LoadCampaign(Write(text));
  ASSERT_EQ(c.sets.size(), 3u);
  EXPECT_TRUE(c.sets[2].excluded);  // its files are not even looked for
  EXPECT_FALSE(c.sets[0].excluded);
  ASSERT_EQ(c.exclusions.size(), 5u);
  EXPECT_EQ(c.exclusions[0].kind, ExclusionKind::kSet);
  EXPECT_EQ(c.exclusions[0].reason, "tripod knocked");
  EXPECT_EQ(c.exclusions[1].kind, ExclusionKind::kStation);
  EXPECT_EQ(c.exclusions[2].kind, ExclusionKind::kReading);
  EXPECT_EQ(c.exclusions[2].line, 2);
  // The line is skipped in set02 only.
  EXPECT_EQ(c.sets[1].tps[0].readings.size(), 1u);
  EXPECT_EQ(c.sets[0].tps[0].readings.size(), 2u);
  // By station and time: resolved to the reading's file and line.
  EXPECT_EQ(c.exclusions[3].kind, ExclusionKind::kReading);
  EXPECT_EQ(c.exclusions[3].line, 1);
  EXPECT_EQ(c.exclusions[3].file_as_written, "set01_tps.txt");
  EXPECT_EQ(c.exclusions[4].kind, ExclusionKind::kImuSpan);
  EXPECT_EQ(c.exclusions[4].t0_s, 10.0);
  EXPECT_EQ(c.exclusions[4].t1_s, 20.5);
  EXPECT_NE(c.exclusions[4].Describe().find("10.000 .. 20.500"),
            std::string::npos);
}

TEST_F(CampaignTest, ExclusionMistakesNameTheLine) {
  struct Case {
    std::string entry;
    const char* says;
  };
  const Case cases[] = {
      {"{set: set09, reason: x}", "no set 'set09'"},
      {"{set: set01}", "missing required key 'reason'"},
      {"{set: set01, station: MIDDLE, reason: x}", "'MIDDLE' is not listed"},
      {"{reading: other.txt:3, reason: x}", "not a TPS file of any set"},
      {"{reading: set01_tps.txt:2, reason: x}", "several sets (set01, set02)"},
      {"{reading: set01_tps.txt, reason: x}", "FILE:LINE expected"},
      {"{set: set01, reading: set01_tps.txt:9, reason: x}", "only 2 lines"},
      {"{set: set01, station: TOP, time_s: 3.0, reason: x}",
       "0 readings of station TOP"},
      {"{set: set01, time_s: 1.0, reason: x}", "needs set and station"},
      {"{set: set01, imu_time_s: [5, 1], reason: x}", "after t0_s"},
      {"{reason: x}", "set, reading (FILE:LINE) expected"},
      {"{set: set01, reason: x, why: y}", "unknown key 'why'"},
  };
  for (const Case& c : cases) {
    const std::string text = std::string(kGood) + "exclude:\n  - " + c.entry +
                             "\n";
    const std::string path = Write(text);
    try {
      LoadCampaign(path);
      ADD_FAILURE() << "no error for " << c.entry;
    } catch (const InputError& e) {
      EXPECT_NE(e.message().find(c.says), std::string::npos)
          << c.entry << ": " << e.what();
      EXPECT_GE(e.line(), 1) << e.what();
    }
  }
}

// Declared frames (issue 15, item 1): the keys, grid positions, and what a
// frame asks of every station, each mistake with its line.
TEST_F(CampaignTest, FramesAndGridPositions) {
  std::string text = Edit(
      "  TOP:    {orientation_gon: 37.12345, sigma_mgon: 0.0}\n",
      "  TOP:    {orientation_gon: 37.12345, position: {east_m: 10}}\n");
  text = EditText(text, "  BOTTOM: {}\n",
                  "  BOTTOM: {position: {easting_m: 463000.5, northing_m: "
                  "5251000.25, height_m: 420}}\n");
  text = EditText(text, "  TS2:\n",
                  "  TS2: {position: {latitude_deg: 47.4, longitude_deg: "
                  "8.5}}\nframe: {type: grid, projection: {utm_zone: 32}}\n");
  const Campaign c = LoadCampaign(Write(text));
  EXPECT_EQ(c.frame.type, FrameSpec::Type::kGrid);
  EXPECT_TRUE(c.frame.projection);
  EXPECT_EQ(c.frame.utm_zone, 32);
  EXPECT_EQ(c.frame.central_meridian_deg, 9.0);
  EXPECT_EQ(c.frame.scale, 0.9996);
  EXPECT_EQ(c.frame.false_easting_m, 500000.0);
  EXPECT_EQ(c.frame.false_northing_m, 0.0);
  const StationSpec* b = c.FindStation("BOTTOM");
  ASSERT_TRUE(b && b->position);
  EXPECT_TRUE(b->position->grid);
  EXPECT_EQ(b->position->easting_m, 463000.5);
  EXPECT_EQ(b->position->northing_m, 5251000.25);
  EXPECT_EQ(b->position->height_m, 420.0);
  // Transverse Mercator by its parameters; astronomic with eta; geodetic.
  const std::string tm = EditText(text, "projection: {utm_zone: 32}",
                                  "projection: {central_meridian_deg: 7.5, "
                                  "scale: 1.0, false_easting_m: 600000}");
  const Campaign t = LoadCampaign(Write(tm));
  EXPECT_EQ(t.frame.utm_zone, 0);
  EXPECT_EQ(t.frame.central_meridian_deg, 7.5);
  EXPECT_EQ(t.frame.false_easting_m, 600000.0);
  std::string astro = Edit(
      "  TOP:    {orientation_gon: 37.12345, sigma_mgon: 0.0}\n",
      "  TOP:    {orientation_gon: 37.12345, deflection_eta_arcsec: 4.5, "
      "position: {east_m: 1}}\n");
  astro = EditText(astro, "  BOTTOM: {}\n",
                   "  BOTTOM: {deflection_eta_arcsec: -2, position: {up_m: "
                   "-20}}\n");
  astro = EditText(astro, "  TS2:\n",
                   "  TS2: {deflection_eta_arcsec: 0, position: {up_m: 0}}\n"
                   "frame: {type: astronomic}\n");
  const Campaign a = LoadCampaign(Write(astro));
  EXPECT_EQ(a.frame.type, FrameSpec::Type::kAstronomic);
  EXPECT_EQ(*a.FindStation("TOP")->deflection_eta_arcsec, 4.5);
  EXPECT_EQ(*a.FindStation("BOTTOM")->deflection_eta_arcsec, -2.0);
  EXPECT_EQ(LoadCampaign(Write(kGood)).frame.type, FrameSpec::Type::kNone);
}

TEST_F(CampaignTest, FrameMistakesNameTheLine) {
  const std::string positions = EditText(
      EditText(Edit("  BOTTOM: {}\n", "  BOTTOM: {position: {up_m: -9}}\n"),
               "  TOP:    {orientation_gon: 37.12345, sigma_mgon: 0.0}\n",
               "  TOP:    {orientation_gon: 37.12345, position: {up_m: "
               "0}}\n"),
      "  TS2:\n", "  TS2: {position: {up_m: 1}}\n");
  auto with = [&](const std::string& frame) {
    return EditText(positions, "sets:\n", frame + "\nsets:\n");
  };
  struct Case {
    std::string text;
    int line;
    const char* says;
  };
  const Case cases[] = {
      // A declared frame without the positions: refused at the station.
      {Edit("  TS2:\n", "  TS2:\nframe: {type: geodetic}\n"), 15,
       "the declared frame 'geodetic' needs the station's position"},
      {with("frame: {type: mercator}"), 18,
       "grid, geodetic or astronomic expected"},
      {with("frame: {type: geodetic, projection: {utm_zone: 32}}"), 18,
       "frame.projection: only with type grid"},
      {with("frame: {type: grid, projection: {utm_zone: 61}}"), 18,
       "utm_zone: a value in [1, 60]"},
      {with("frame: {type: grid, projection: {utm_zone: 32, scale: 1}}"), 18,
       "not with utm_zone"},
      {with("frame: {type: grid, projection: {scale: 1}}"), 18,
       "missing required key 'central_meridian_deg'"},
      {with("frame: {type: grid}"), 15,
       "frame grid without a projection needs grid_convergence_gon"},
      {with("frame: {type: astronomic}"), 15,
       "frame astronomic needs deflection_eta_arcsec"},
      {EditText(with("frame: {type: geodetic}"), "  TS2: {position",
                "  TS2: {grid_convergence_gon: 0.1, position"),
       17, "grid_convergence_gon: only with frame {type: grid} without"},
      {EditText(with("frame: {type: geodetic}"), "  TS2: {position: {up_m: 1}}",
                "  TS2: {position: {easting_m: 1, northing_m: 2}}"),
       17, "easting_m/northing_m need a grid frame with a projection"},
      {EditText(positions, "  TS2: {position: {up_m: 1}}",
                "  TS2: {deflection_eta_arcsec: 3, position: {up_m: 1}}"),
       17, "deflection_eta_arcsec: only with frame {type: astronomic}"},
  };
  for (const Case& c : cases) {
    const InputError e = Error(c.text);
    EXPECT_EQ(e.line(), c.line) << c.says << ": " << e.what();
    EXPECT_NE(e.message().find(c.says), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace azt
