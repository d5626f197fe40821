// azt allan on files: the real KVH 1750 record of ../shared/data (issue 3,
// "Must show"), gaps, tau lists, the PSD file, exit codes of bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>

#include "io/log_writer.h"
#include "models/angle.h"
#include "models/imu_noise.h"
#include "tests/test_util.h"

namespace azt {
namespace {

// Expected ARW of the real record (an independent overlapping Allan
// computation, ../shared/data/README.md) and the tolerance the issue asks.
constexpr double kRealArw[3] = {0.71, 0.62, 0.69};
constexpr double kRealArwRelTol = 0.05;

int RunAzt(const std::string& args) {
  const std::string cmd = std::string(AZT_BINARY) + " " + args;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

// The jsonl record -> canonical KVH CSV (stamp s, seq, a m/s^2 z up,
// w deg/s; the case frame is the sensor frame).
std::string ConvertRealRecord(const std::string& jsonl,
                              const std::string& dir) {
  const std::string csv = dir + "/kvh1750_static_250hz.csv";
  KvhCsvWriter writer(csv, 250.0);
  std::ifstream in(jsonl);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const nlohmann::json j = nlohmann::json::parse(line);
    ImuSample s;
    s.time_s = j.at("stamp").get<double>();
    s.sequence = static_cast<std::int16_t>(j.at("seq").get<long>() % 128);
    s.omega_ib_c_rad_s = Eigen::Vector3d(DegToRad(j.at("wx").get<double>()),
                                         DegToRad(j.at("wy").get<double>()),
                                         DegToRad(j.at("wz").get<double>()));
    s.f_ib_c_m_s2 =
        Eigen::Vector3d(j.at("ax").get<double>(), j.at("ay").get<double>(),
                        j.at("az").get<double>());
    s.status = kKvhStatusValid;
    writer.Write(s);
  }
  writer.Commit();
  EXPECT_EQ(writer.samples_written(), 7500);
  return csv;
}

TEST(AllanCli, RealKvh1750RecordArwAtOneSecond) {
  AZT_SKIP_WITHOUT_SHARED_DATA(jsonl, "kvh1750_static_250hz.jsonl");
  const std::string dir = test::TempDir();
  const std::string csv = ConvertRealRecord(jsonl, dir);
  const std::string json = dir + "/allan.json", psd = dir + "/psd.csv";
  ASSERT_EQ(RunAzt("allan " + csv + " --json " + json + " --psd " + psd +
                   " --psd_segment 2048 > " + dir + "/out.txt"),
            0);
  const nlohmann::json j = ReadJson(json);
  EXPECT_EQ(j["samples"].get<long>(), 7500);
  EXPECT_NEAR(j["rate_hz"].get<double>(), 250.0, 0.05);
  EXPECT_EQ(j["bridged_samples"].get<long>(), 0);
  const char* names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const nlohmann::json& ax = j["axes"][names[a]];
    const double arw = ax["arw_deg_per_h_per_sqrt_hz"].get<double>();
    // The ARW is the Allan deviation read at tau = 1 s: the computed point
    // nearest 1 s (m = 250, tau = 0.99996 s) agrees to interpolation
    // between neighbours 4 ms apart.
    const auto tau = ax["tau_s"].get<std::vector<double>>();
    const auto adev = ax["adev_deg_per_h"].get<std::vector<double>>();
    ASSERT_EQ(tau.size(), adev.size());
    std::size_t nearest = 0;
    for (std::size_t i = 0; i < tau.size(); ++i) {
      if (std::fabs(tau[i] - 1.0) < std::fabs(tau[nearest] - 1.0)) nearest = i;
    }
    EXPECT_NEAR(tau[nearest], 1.0, 0.005);
    EXPECT_NEAR(arw / adev[nearest], 1.0, 0.005) << names[a];
    EXPECT_NEAR(arw / kRealArw[a], 1.0, kRealArwRelTol) << names[a];
    EXPECT_TRUE(ax.contains("bias_instability_deg_per_h"));
    const double fit = ax["arw_fit"]["arw_deg_per_h_per_sqrt_hz"].get<double>();
    std::printf(
        "%s: ARW %.4f deg/h/sqrt(Hz) at 1 s, -1/2 fit %.4f, PSD "
        "0.1-1 Hz %.4f, BI min/0.664 %.4f at %.1f s\n",
        names[a], arw, fit,
        j["psd"]["arw_from_psd_deg_per_h_per_sqrt_hz"][names[a]].get<double>(),
        ax["bias_instability_deg_per_h"].get<double>(),
        ax["bias_instability_tau_s"].get<double>());
  }
  std::ifstream p(psd);
  std::string header;
  std::getline(p, header);
  std::getline(p, header);
  EXPECT_EQ(header.rfind("frequency_hz,psd_x_deg2_per_h2_per_hz", 0), 0u);
}

// White noise at 100 Hz with 3 samples missing: the gap is bridged, counted
// and reported; a tau list gives exactly those taus (plus the 1-s bracket).
TEST(AllanCli, GapsAreBridgedAndCountedTauList) {
  const std::string dir = test::TempDir();
  const std::string csv = dir + "/gap.csv", json = dir + "/gap.json";
  {
    KvhCsvWriter writer(csv, 100.0);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> g(0.0, 1.0);
    const double sigma = WhiteRateSigmaPerSampleRadPerS(0.7, 100.0);
    for (int i = 0; i < 20000; ++i) {
      if (i >= 5000 && i < 5003) continue;  // lost
      ImuSample s;
      s.time_s = i / 100.0;
      s.sequence = static_cast<std::int16_t>(i % 128);
      s.omega_ib_c_rad_s =
          Eigen::Vector3d(sigma * g(rng), sigma * g(rng), sigma * g(rng));
      s.f_ib_c_m_s2 = Eigen::Vector3d(0, 0, kStandardGravityMPerS2);
      writer.Write(s);
    }
    writer.Commit();
  }
  ASSERT_EQ(RunAzt("allan " + csv + " --json " + json +
                   " --taus 0.1,1,2.5 > /dev/null"),
            0);
  const nlohmann::json j = ReadJson(json);
  EXPECT_EQ(j["samples"].get<long>(), 20000);
  EXPECT_EQ(j["bridged_samples"].get<long>(), 3);
  EXPECT_EQ(j["missing_samples"].get<long>(), 3);
  EXPECT_EQ(j["axes"]["y"]["tau_s"].get<std::vector<double>>(),
            (std::vector<double>{0.1, 1.0, 2.5}));
  for (const char* a : {"x", "y", "z"}) {
    // 200 s of white noise: edf ~300 at 1 s, 4 % sd -> 15 %.
    EXPECT_NEAR(j["axes"][a]["arw_deg_per_h_per_sqrt_hz"].get<double>() / 0.7,
                1.0, 0.15);
  }
}

// A log without a Sequence column: a time step of 4 intervals is a gap of
// 3 samples, bridged and counted like a counter gap.
TEST(AllanCli, TimeOnlyGapIsBridged) {
  const std::string dir = test::TempDir();
  const std::string csv = dir + "/timeonly.csv", json = dir + "/t.json";
  {
    std::ofstream f(csv);
    f << "KVH 1750 IMU\nData rate (Hz): 100\n"
      << "Time (s),Gyro X (deg/s),Gyro Y (deg/s),Gyro Z (deg/s),"
         "Accel X (g),Accel Y (g),Accel Z (g)\n";
    std::mt19937_64 rng(8);
    std::normal_distribution<double> g(0.0, 0.01);
    for (int i = 0; i < 3000; ++i) {
      if (i >= 1000 && i < 1003) continue;
      f << i * 0.01 << "," << g(rng) << "," << g(rng) << "," << g(rng)
        << ",0,0,1\n";
    }
  }
  ASSERT_EQ(RunAzt("allan " + csv + " --json " + json + " > /dev/null"), 0);
  const nlohmann::json j = ReadJson(json);
  EXPECT_EQ(j["samples"].get<long>(), 3000);
  EXPECT_EQ(j["bridged_samples"].get<long>(), 3);
  EXPECT_EQ(j["missing_samples"].get<long>(), 3);
}

// A log of more than a MiB is read in two parts on two threads (without
// --psd); with --psd in one pass. Gaps around the middle, one of them at
// the split: both give the same samples, the same bridging and the same
// deviations to 1e-12 relative.
TEST(AllanCli, TwoPartsEqualOnePass) {
  const std::string dir = test::TempDir();
  const std::string csv = dir + "/parts.csv";
  {
    KvhCsvWriter writer(csv, 100.0);
    std::mt19937_64 rng(9);
    std::normal_distribution<double> g(0.0, 1.0);
    const double sigma = WhiteRateSigmaPerSampleRadPerS(0.7, 100.0);
    for (int i = 0; i < 40000; ++i) {
      if (i % 7 == 0 && i > 19900 && i < 20100) continue;  // lost
      ImuSample s;
      s.time_s = i / 100.0;
      s.sequence = static_cast<std::int16_t>(i % 128);
      s.omega_ib_c_rad_s = Eigen::Vector3d(1e-4 + sigma * g(rng),
                                           sigma * g(rng), sigma * g(rng));
      s.f_ib_c_m_s2 = Eigen::Vector3d(0, 0, kStandardGravityMPerS2);
      writer.Write(s);
    }
    writer.Commit();
  }
  ASSERT_EQ(RunAzt("allan " + csv + " --json " + dir + "/two.json > /dev/null"),
            0);
  ASSERT_EQ(RunAzt("allan " + csv + " --json " + dir + "/one.json --psd " +
                   dir + "/psd.csv > /dev/null"),
            0);
  const nlohmann::json two = ReadJson(dir + "/two.json");
  const nlohmann::json one = ReadJson(dir + "/one.json");
  EXPECT_EQ(two["samples"].get<long>(), 40000);
  EXPECT_EQ(one["samples"].get<long>(), 40000);
  EXPECT_EQ(two["bridged_samples"].get<long>(), 29);
  EXPECT_EQ(one["bridged_samples"].get<long>(), 29);
  EXPECT_EQ(two["missing_samples"].get<long>(), 29);
  EXPECT_EQ(two["rate_hz"].get<double>(), one["rate_hz"].get<double>());
  for (const char* a : {"x", "y", "z"}) {
    const auto t = two["axes"][a]["adev_deg_per_h"].get<std::vector<double>>();
    const auto o = one["axes"][a]["adev_deg_per_h"].get<std::vector<double>>();
    ASSERT_EQ(t.size(), o.size());
    ASSERT_GT(t.size(), 10u);
    for (std::size_t i = 0; i < t.size(); ++i) {
      EXPECT_NEAR(t[i], o[i], 1e-12 * o[i]) << a << " " << i;
    }
  }
}

TEST(AllanCli, BadInputAndUsage) {
  const std::string dir = test::TempDir();
  const std::string json = dir + "/bad.json";
  EXPECT_EQ(
      RunAzt("allan " + dir + "/absent.csv --json " + json + " 2>/dev/null"),
      1);
  EXPECT_FALSE(Exists(json));
  EXPECT_EQ(RunAzt("allan 2>/dev/null"), 2);
  EXPECT_EQ(RunAzt("allan a.csv --taus 1,x 2>/dev/null"), 2);
  EXPECT_EQ(RunAzt("allan a.csv --taus 1,-2 2>/dev/null"), 2);
  EXPECT_EQ(
      RunAzt("allan a.csv --taus decade --points_per_decade 0 2>/dev/null"), 2);
  // A broken row: exit 1, the message names the line, no JSON left behind.
  const std::string csv = dir + "/broken.csv";
  {
    std::ofstream f(csv);
    f << "KVH 1750 IMU\nData rate (Hz): 100\n"
      << "Time (s),Sequence,Gyro X (deg/s),Gyro Y (deg/s),Gyro Z (deg/s),"
         "Accel X (g),Accel Y (g),Accel Z (g),Temperature (C),Status\n";
    for (int i = 0; i < 50; ++i) {
      f << i * 0.01 << "," << i << ",0.001,0.002,0.003,0,0,1,30,119\n";
    }
    f << "0.5,50,abc,0.002,0.003,0,0,1,30,119\n";
  }
  const std::string err = dir + "/err.txt";
  EXPECT_EQ(RunAzt("allan " + csv + " --json " + json + " 2> " + err), 1);
  EXPECT_FALSE(Exists(json));
  std::ifstream e(err);
  std::stringstream ss;
  ss << e.rdbuf();
  EXPECT_NE(ss.str().find("broken.csv:54"), std::string::npos) << ss.str();
  // Too short for one PSD segment: a usage error naming the option.
  const std::string tiny = dir + "/tiny.csv";
  {
    KvhCsvWriter writer(tiny, 100.0);
    for (int i = 0; i < 100; ++i) {
      ImuSample s;
      s.time_s = i / 100.0;
      writer.Write(s);
    }
    writer.Commit();
  }
  EXPECT_EQ(RunAzt("allan " + tiny + " --psd " + dir + "/p.csv 2>/dev/null"),
            2);
  EXPECT_FALSE(Exists(dir + "/p.csv"));
  EXPECT_EQ(RunAzt("allan " + tiny + " > /dev/null"), 0);
  // No tau of the list within [tau0, T/2] = [0.01, 0.5] s: usage error.
  EXPECT_EQ(RunAzt("allan " + tiny + " --taus 5,10 2>/dev/null"), 2);
}

}  // namespace
}  // namespace azt
