#include "sim/simulator.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "io/errors.h"
#include "io/sha256.h"
#include "models/ac_observation.h"
#include "models/angle.h"
#include "models/conventions.h"
#include "models/earth.h"
#include "models/imu_noise.h"
#include "models/rotation.h"
#include "sim/scenario.h"
#include "tests/sim/sim_test_util.h"
#include "tests/test_util.h"

namespace azt {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string Example(const std::string& name) {
  return std::string(AZT_SOURCE_DIR) + "/examples/scenarios/" + name;
}

// A two-station level scenario: A (known) - ride - B, noise-free IMU, AC
// noise as given.
std::string TwoStationText(const std::string& extra = "",
                           const std::string& errors = test::kAllErrorsOff) {
  return test::ScenarioText(
      "    - [0, 0, 0, 0, 0, 0, 41.3]\n"
      "    - [20, 0, 0, 0, 0, 0, 41.3]\n"
      "    - [30, 3, 4, -5, 0, 0, 80.0]\n"
      "    - [50, 3, 4, -5, 0, 0, 80.0]\n"
      "    - [60, 0, 0, 0, 0, 0, 30.0]\n"
      "    - [80, 0, 0, 0, 0, 0, 30.0]\n",
      "  - {interval: [0, 18], station: A}\n"
      "  - {interval: [32, 48], station: B, readings: {count: 2}}\n"
      "  - {interval: [62, 80], station: A}\n",
      errors, extra);
}

TEST(Simulator, AcReadingsLevelReproduceHeadingPlusDelta) {
  const Scenario s =
      ParseScenario(TwoStationText("tps: {ac_sigma_mgon: 0}\n"), "two.yaml");
  SimulationOptions opt;
  opt.out_dir = test::TempDir() + "/ac";
  const SimulationResult r = Simulate(s, opt);
  ASSERT_EQ(r.sets.size(), 1u);
  const SimulatedSet& set = r.sets[0];
  ASSERT_EQ(set.readings.size(), 4u + 2u + 4u);
  const double headings_deg[3] = {41.3, 80.0, 30.0};
  int period = 0;
  for (const TpsReading& rd : set.readings) {
    period = rd.time_s < 20 ? 0 : rd.time_s < 55 ? 1 : 2;
    const double o = rd.station == "A" ? 37.12345 : 112.87654;
    // docs/conventions.md: Hz + o = heading + delta (platform level, V = 100 gon).
    const double lhs = WrapGon0To400(RadToGon(rd.hz_rad) + o);
    const double rhs = WrapGon0To400(DegToGon(headings_deg[period]) + 100.4321);
    EXPECT_NEAR(RadToMgon(GonToRad(WrapGonSymmetric(lhs - rhs))), 0.0,
                test::kAzimuthTolMgon)
        << rd.station << " " << rd.time_s;
    EXPECT_EQ(rd.station, period == 1 ? "B" : "A");
  }
  // The file holds the same readings, face II as Hz + 200 gon, 400 - V.
  std::istringstream in(ReadAll(opt.out_dir + "/set01_tps.txt"));
  std::string line;
  std::size_t k = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    std::string station;
    double t, hz, v;
    int face;
    row >> station >> t >> hz >> v >> face;
    ASSERT_LT(k, set.readings.size());
    const TpsReading& rd = set.readings[k++];
    EXPECT_EQ(station, rd.station);
    EXPECT_EQ(face, rd.face);
    const double hz_face1 = face == 2 ? hz - 200.0 : hz;
    // File resolution: 1e-6 gon.
    EXPECT_NEAR(WrapGonSymmetric(hz_face1 - RadToGon(rd.hz_rad)), 0.0, 1e-6);
    EXPECT_NEAR(face == 2 ? 400.0 - v : v, 100.0, 1e-9);
  }
  EXPECT_EQ(k, set.readings.size());
  // Faces alternate I, II by default.
  EXPECT_EQ(set.readings[0].face, 1);
  EXPECT_EQ(set.readings[1].face, 2);
}

TEST(Simulator, AcNoiseHasItsSigma) {
  // 390 readings in one long period, sigma 0.5 mgon (default).
  const Scenario s = ParseScenario(
      test::ScenarioText("    - [0, 0, 0, 0, 0, 0, 10]\n"
                         "    - [400, 0, 0, 0, 0, 0, 10]\n",
                         "  - {interval: [0, 400], station: A, readings: "
                         "{count: 390, spacing_s: 1}}\n"),
      "noise.yaml");
  SimulationOptions opt;
  opt.write_files = false;
  const SimulationResult r = Simulate(s, opt);
  double sum = 0, sum2 = 0;
  const double truth_gon = WrapGon0To400(10.0 / 0.9 + 100.4321 - 37.12345);
  for (const TpsReading& rd : r.sets[0].readings) {
    const double e =
        GonToMgon(WrapGonSymmetric(RadToGon(rd.hz_rad) - truth_gon));
    sum += e;
    sum2 += e * e;
  }
  const double n = static_cast<double>(r.sets[0].readings.size());
  const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_NEAR(sum / n, 0.0, 4.0 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.5, 4.0 * 0.5 / std::sqrt(2.0 * n));
}

TEST(Simulator, NoiseFreeStaticSamplesAreTheEarthRateExactly) {
  const Scenario s = ParseScenario(test::StaticLevelScenario(), "static.yaml");
  SimulationOptions opt;
  opt.out_dir = test::TempDir() + "/static";
  opt.keep_samples = true;
  const SimulationResult r = Simulate(s, opt);
  const auto& samples = r.sets[0].samples;
  ASSERT_EQ(samples.size(), 15001u);
  const Eigen::Matrix3d C_n_b = EulerToRotation(0.0, 0.0, DegToRad(41.3));
  const Eigen::Vector3d expected =
      CaseToBody() * (C_n_b.transpose() * EarthRateNed(s.site.latitude_rad));
  const Eigen::Vector3d g_n = NormalGravityNed(s.site.latitude_rad, 560.0);
  for (const ImuSample& x : samples) {
    ASSERT_EQ(x.omega_ib_c_rad_s, expected) << x.time_s;
    ASSERT_EQ(x.f_ib_c_m_s2[2], g_n[2]) << x.time_s;  // +1 g up
  }
  EXPECT_DOUBLE_EQ(samples[250].time_s, 1.0);
  EXPECT_EQ(samples[130].sequence, 2);
  // The CSV row carries the same values to 1e-9 deg/s and 1e-9 g.
  std::istringstream in(ReadAll(opt.out_dir + "/set01_imu.csv"));
  std::string line;
  for (int i = 0; i < 4; ++i) std::getline(in, line);
  EXPECT_EQ(line.rfind("Time (s),Sequence,Gyro X (deg/s)", 0), 0u) << line;
  std::getline(in, line);
  std::replace(line.begin(), line.end(), ',', ' ');
  std::istringstream row(line);
  double t, seq, gx, gy, gz, ax, ay, az;
  row >> t >> seq >> gx >> gy >> gz >> ax >> ay >> az;
  EXPECT_NEAR(gx, RadToDeg(expected[0]), 1e-9);
  EXPECT_NEAR(gy, RadToDeg(expected[1]), 1e-9);
  EXPECT_NEAR(gz, RadToDeg(expected[2]), 1e-9);
  EXPECT_NEAR(az, g_n[2] / kStandardGravityMPerS2, 1e-9);
}

TEST(Simulator, CampaignYamlFollowsSpec35) {
  const Scenario s = LoadScenario(Example("vertical_shaft.yaml"));
  SimulationOptions opt;
  opt.out_dir = test::TempDir() + "/campaign";
  opt.sets = 2;
  const SimulationResult r = Simulate(s, opt);
  const YAML::Node c = YAML::LoadFile(opt.out_dir + "/campaign.yaml");
  EXPECT_EQ(c["name"].as<std::string>(), "vertical shaft HIL");
  EXPECT_DOUBLE_EQ(c["site"]["latitude_deg"].as<double>(), 47.408);
  EXPECT_DOUBLE_EQ(c["site"]["longitude_deg"].as<double>(), 8.507);
  EXPECT_DOUBLE_EQ(c["site"]["height_m"].as<double>(), 560.0);
  const YAML::Node imu = c["imu"];
  EXPECT_DOUBLE_EQ(imu["arw_deg_per_h_per_sqrt_hz"].as<double>(), 0.55);
  EXPECT_DOUBLE_EQ(imu["bias_instability_deg_per_h"].as<double>(), 0.025);
  EXPECT_DOUBLE_EQ(imu["bias_correlation_time_s"].as<double>(), 1000.0);
  EXPECT_DOUBLE_EQ(imu["bias_offset_deg_per_h"].as<double>(), 2.0);
  EXPECT_DOUBLE_EQ(imu["accel_noise_mg_per_sqrt_hz"].as<double>(), 0.12);
  EXPECT_DOUBLE_EQ(imu["accel_bias_mg"].as<double>(), 0.05);
  EXPECT_DOUBLE_EQ(imu["rate_hz"].as<double>(), 250.0);
  EXPECT_DOUBLE_EQ(c["tps"]["ac_sigma_mgon"].as<double>(), 0.5);
  EXPECT_DOUBLE_EQ(c["imu_to_gap1_offset_gon"].as<double>(), 100.4321);
  EXPECT_DOUBLE_EQ(c["imu_to_gap1_tilt_mgon"].as<double>(), 0.0);
  const YAML::Node st = c["stations"];
  ASSERT_EQ(st.size(), 2u);
  EXPECT_DOUBLE_EQ(st["TOP"]["orientation_gon"].as<double>(), 37.12345);
  EXPECT_DOUBLE_EQ(st["TOP"]["sigma_mgon"].as<double>(), 0.0);  // fixed datum
  EXPECT_TRUE(st["BOTTOM"].IsMap());
  EXPECT_EQ(st["BOTTOM"].size(), 0u);  // unknown: {}
  const YAML::Node sets = c["sets"];
  ASSERT_EQ(sets.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const std::string name = "set0" + std::to_string(i + 1);
    EXPECT_EQ(sets[i]["name"].as<std::string>(), name);
    EXPECT_EQ(sets[i]["imu"].as<std::string>(), name + "_imu.csv");
    EXPECT_EQ(sets[i]["tps"].as<std::string>(), name + "_tps.txt");
    EXPECT_TRUE(fs::exists(opt.out_dir + "/" + name + "_imu.csv"));
    EXPECT_TRUE(fs::exists(opt.out_dir + "/" + name + "_tps.txt"));
  }
  EXPECT_EQ(c["processing"]["method"].as<std::string>(), "batch");
  EXPECT_EQ(c["processing"]["static_intervals"].as<std::string>(), "auto");
  EXPECT_EQ(ReadAll(opt.out_dir + "/campaign.yaml"), r.campaign_yaml);
  // Only the promised files, no temporary left behind.
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(opt.out_dir)) {
    files.insert(e.path().filename().string());
  }
  EXPECT_EQ(files, (std::set<std::string>{"campaign.yaml", "truth.json",
                                          "set01_imu.csv", "set01_tps.txt",
                                          "set02_imu.csv", "set02_tps.txt"}));
}

// Replaces the first occurrence of `from` in `text`.
std::string Replaced(std::string text, const std::string& from,
                     const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(Simulator, EstimateAndKnownOverrides) {
  std::string text = Replaced(
      TwoStationText(), "imu_to_gap1: {offset_gon: 100.4321, tilt_mgon: 0.0}",
      "imu_to_gap1: {offset_gon: 100.4321, estimate_offset: true, "
      "estimate_tilt: true}");
  text =
      Replaced(text, "  B: {orientation_gon: 112.87654}",
               "  B: {orientation_gon: 112.87654, known: true, sigma_mgon: 2}");
  const Scenario s = ParseScenario(text, "over.yaml");
  SimulationOptions opt;
  opt.write_files = false;
  const SimulationResult r = Simulate(s, opt);
  const YAML::Node c = YAML::Load(r.campaign_yaml);
  EXPECT_EQ(c["imu_to_gap1_offset_gon"].as<std::string>(), "estimate");
  EXPECT_EQ(c["imu_to_gap1_tilt_mgon"].as<std::string>(), "estimate");
  // known: given explicitly on B only, so A is no longer the default datum.
  EXPECT_EQ(c["stations"]["A"].size(), 0u);
  EXPECT_DOUBLE_EQ(c["stations"]["B"]["orientation_gon"].as<double>(),
                   112.87654);
  EXPECT_DOUBLE_EQ(c["stations"]["B"]["sigma_mgon"].as<double>(), 2.0);
}

TEST(Simulator, TruthJsonHoldsTheTruth) {
  const Scenario s = ParseScenario(
      TwoStationText(
          "sets: {count: 3, time_origin_s: 1000, time_step_s: 500}\n",
          "{bias_offset: true, white: true}"),
      "truth.yaml");
  SimulationOptions opt;
  opt.out_dir = test::TempDir() + "/truth";
  opt.seed = 99;
  const SimulationResult r = Simulate(s, opt);
  const nlohmann::json j =
      nlohmann::json::parse(ReadAll(opt.out_dir + "/truth.json"));
  EXPECT_EQ(j["seed"], 99);
  EXPECT_DOUBLE_EQ(j["stations"]["A"]["orientation_gon"].get<double>(),
                   37.12345);
  EXPECT_DOUBLE_EQ(j["stations"]["B"]["orientation_gon"].get<double>(),
                   112.87654);
  EXPECT_DOUBLE_EQ(j["imu_to_gap1_offset_gon"].get<double>(), 100.4321);
  EXPECT_DOUBLE_EQ(j["imu_to_gap1_tilt_mgon"].get<double>(), 0.0);
  // Two transfers per set (A->B, B->A), three sets.
  ASSERT_EQ(j["transfers"].size(), 6u);
  const auto& t0 = j["transfers"][0];
  EXPECT_EQ(t0["set"], 1);
  EXPECT_EQ(t0["from"], "A");
  EXPECT_EQ(t0["to"], "B");
  EXPECT_EQ(t0["from_period"], 1);
  EXPECT_EQ(t0["to_period"], 2);
  EXPECT_NEAR(t0["orientation_offset_gon"].get<double>(), 112.87654 - 37.12345,
              1e-9);
  EXPECT_NEAR(j["transfers"][1]["orientation_offset_gon"].get<double>(),
              -(112.87654 - 37.12345), 1e-9);
  EXPECT_EQ(j["transfers"][5]["set"], 3);
  ASSERT_EQ(j["sets"].size(), 3u);
  std::set<double> offsets;
  for (int i = 0; i < 3; ++i) {
    const auto& set = j["sets"][i];
    // Times of set i start at 1000 + 500 i.
    EXPECT_DOUBLE_EQ(set["static_intervals"][1][0].get<double>(),
                     1000 + 500 * i + 32.0);
    for (int k = 0; k < 3; ++k) {
      const double b = set["bias_offset_deg_per_h"][k].get<double>();
      EXPECT_LE(std::fabs(b), 2.0);
      EXPECT_NEAR(
          b, RadPerSToDegPerH(r.sets[i].drawn.gyro_bias_offset_rad_s[k]), 1e-9);
      offsets.insert(b);
    }
  }
  EXPECT_EQ(offsets.size(), 9u);  // a new switch-on per set and axis
  EXPECT_EQ(ReadAll(opt.out_dir + "/truth.json"), r.truth_json);
  // TPS reading times follow the set clock.
  EXPECT_GE(r.sets[2].readings.front().time_s, 2000.0);
}

TEST(Simulator, SameSeedSameBytesOtherSeedOtherNoise) {
  const Scenario s = LoadScenario(Example("trolley.yaml"));
  const std::string base = test::TempDir();
  auto run = [&](const std::string& dir, std::uint64_t seed) {
    SimulationOptions opt;
    opt.out_dir = base + "/" + dir;
    opt.seed = seed;
    opt.sets = 2;
    Simulate(s, opt);
    std::string all;
    for (const char* f : {"set01_imu.csv", "set02_imu.csv", "set01_tps.txt",
                          "set02_tps.txt", "campaign.yaml", "truth.json"}) {
      all += ReadAll(opt.out_dir + "/" + f);
    }
    return all;
  };
  const std::string a = run("a", 5), b = run("b", 5), c = run("c", 6);
  EXPECT_GT(a.size(), 1000000u);
  EXPECT_EQ(std::hash<std::string>{}(a), std::hash<std::string>{}(b));
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
  fs::remove_all(base);  // ~50 MB of logs
}

// The seeded files are byte for byte those of the simulator before issue 17
// (sets on two threads, the writer's own fixed-point formatter): the
// vertical shaft, seed 1234, 3 sets (CI size; the 10-set files were
// compared with the same result), SHA-256 of the files as written then.
TEST(Simulator, SeededFilesByteIdenticalToBeforeTheThreadedWriter) {
  const Scenario s = LoadScenario(Example("vertical_shaft.yaml"));
  SimulationOptions opt;
  opt.out_dir = test::TempDir() + "/shaft1234";
  opt.seed = 1234;
  opt.sets = 3;
  Simulate(s, opt);
  const std::pair<const char*, const char*> want[] = {
      {"campaign.yaml",
       "d4c31c3dddbfcfe4681d72286c0eaa8988fbc62f2ec50080eb7d0e0c27257450"},
      {"set01_imu.csv",
       "86a7ee9ee5d3c5c33eff537bceac7c4962738e9fc6e0b1f024efa01df9267add"},
      {"set01_tps.txt",
       "a504cd287c3e5a88dd8b463614153a813f63da199c144610c93ce599c21db294"},
      {"set02_imu.csv",
       "c2bef6ee696283ee2518c1d056b8b5d8ae6b8beae5ea284f18eb73dc62a4ec26"},
      {"set02_tps.txt",
       "ee29b8ef99a5b4b1c8d48c23f6c59da2e07c0f9bd231cc1306be5a38bbe061fd"},
      {"set03_imu.csv",
       "1b38f15562ef4004f02cbdff61ba7f036120021a7e04142579c77cb5febc3949"},
      {"set03_tps.txt",
       "7c3d8b4fef95e5797096155234a017b53de6ee65eeacf512ec6de586b8093ff9"},
      {"truth.json",
       "58a25f57df951ef8df194c2bec3a8fba9952e71ca46735e520935679bba49bb9"}};
  for (const auto& [name, sha256] : want) {
    EXPECT_EQ(Sha256Hex(ReadAll(opt.out_dir + "/" + name)), sha256) << name;
  }
  fs::remove_all(opt.out_dir);
}

TEST(Simulator, TiltedTurningTableClosesTheLoopInTheReadings) {
  // Noise free: after 360 deg the tilted platform has the same attitude, so
  // TS2 (the same set-up) reads what TS read, and the true transfer is 0.
  Scenario s = LoadScenario(Example("turning_table_tilted.yaml"));
  s.imu.errors =
      ImuErrorSwitches{false, false, false, false, false, false, false, false};
  s.ac_sigma_rad = 0.0;
  SimulationOptions opt;
  opt.write_files = false;
  opt.sets = 1;
  const SimulationResult r = Simulate(s, opt);
  const auto& rd = r.sets[0].readings;
  ASSERT_EQ(rd.size(), 12u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(RadToMgon(AngleDifferenceRad(rd[k].hz_rad, rd[k + 6].hz_rad)),
                0.0, test::kAzimuthTolMgon);
  }
  ASSERT_EQ(r.transfers.size(), 1u);
  EXPECT_EQ(r.transfers[0].from, "TS");
  EXPECT_EQ(r.transfers[0].to, "TS2");
  EXPECT_EQ(r.transfers[0].orientation_offset_rad, 0.0);
  // The readings come from the GAP1 model at the TRUE tilted attitude.
  double a_rad = 0.0;
  ASSERT_TRUE(AutocollimationAzimuth(
      EulerToRotation(DegToRad(-6.5), DegToRad(-4.2), DegToRad(20.0)),
      s.delta_rad, s.epsilon_rad, s.zenith_rad, &a_rad));
  EXPECT_NEAR(
      RadToMgon(AngleDifferenceRad(rd[0].hz_rad, a_rad - GonToRad(251.23456))),
      0.0, test::kAzimuthTolMgon);
}

TEST(Simulator, BadOutputFolderIsAnInputError) {
  const Scenario s = ParseScenario(test::StaticLevelScenario(), "static.yaml");
  const std::string file = test::TempDir() + "/plain_file";
  std::ofstream(file) << "x";
  SimulationOptions opt;
  opt.out_dir = file + "/sub";
  EXPECT_THROW(Simulate(s, opt), InputError);
  opt.out_dir = test::TempDir() + "/ok";
  opt.sets = 0;
  EXPECT_THROW(Simulate(s, opt), InputError);
}

}  // namespace
}  // namespace azt
