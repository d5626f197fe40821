// The figures of azt process / allan / montecarlo --out DIR (issue 6,
// apps/azt/plots.h): the data files hold what the plots claim (sigma and
// flag columns, confidence bands, histogram counts), PNG and SVG appear when
// gnuplot is installed, and without gnuplot a note says so while the data
// files are still written.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/gnuplot.h"
#include "io/log_writer.h"
#include "models/earth.h"
#include "models/imu_noise.h"
#include "tests/test_util.h"

namespace azt {
namespace {

// Columns are printed with 9 significant digits.
constexpr double kPrintedRelTol = 1e-6;

using Row = std::vector<std::string>;
using Block = std::vector<Row>;

int RunAzt(const std::string& args) {
  const std::string cmd = std::string(AZT_BINARY) + " " + args;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

// The blocks of a gnuplot data file: '#' lines skipped, two blank lines
// end a block (gnuplot's `index`).
std::vector<Block> ReadBlocks(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<Block> blocks(1);
  std::string line;
  int blanks = 0;
  while (std::getline(in, line)) {
    if (line.empty()) {
      if (++blanks == 2 && !blocks.back().empty()) blocks.emplace_back();
      continue;
    }
    blanks = 0;
    if (line[0] == '#') continue;
    std::istringstream ss(line);
    Row row;
    std::string cell;
    while (ss >> cell) row.push_back(cell);
    blocks.back().push_back(row);
  }
  if (blocks.back().empty()) blocks.pop_back();
  return blocks;
}

double D(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

// PNG and SVG of a plot exist (when gnuplot is installed) and are images.
void ExpectImages(const std::string& dir, const std::string& name) {
  if (!GnuplotAvailable()) return;
  EXPECT_EQ(ReadAll(dir + "/" + name + ".png").substr(1, 3), "PNG") << name;
  EXPECT_NE(ReadAll(dir + "/" + name + ".svg").find("<svg"), std::string::npos)
      << name;
  EXPECT_FALSE(Exists(dir + "/" + name + ".gnuplot.log")) << name;
}

std::string Scenario(const std::string& name) {
  return std::string(AZT_SOURCE_DIR) + "/examples/scenarios/" + name;
}

// Adds add_gon to the Hz of the first reading of `station` in a TPS text
// file (docs/formats.md: station time_s hz_gon ...): a gross error.
void AddGrossError(const std::string& tps, const std::string& station,
                   double add_gon) {
  std::ifstream in(tps);
  std::ostringstream out;
  std::string line;
  bool done = false;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string st, t, hz, rest;
    if (!done && (ss >> st >> t >> hz) && st == station) {
      std::getline(ss, rest);
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%.6f", D(hz) + add_gon);
      line = st + " " + t + " " + buf + rest;
      done = true;
    }
    out << line << "\n";
  }
  ASSERT_TRUE(done) << "no reading of " << station << " in " << tps;
  std::ofstream(tps) << out.str();
}

// Offsets rows by (set, direction) -> flags, checking the sigma column
// against the JSON transfers.
std::map<std::string, int> CheckOffsets(const std::string& out,
                                        const nlohmann::json& j) {
  const std::vector<Block> blocks = ReadBlocks(out + "/offsets.dat");
  std::map<std::string, double> sigma_json;
  for (const auto& t : j["transfers"]) {
    sigma_json[t["set"].get<std::string>() + " " +
               t["from"].get<std::string>() + "->" +
               t["to"].get<std::string>()] = t["sigma_mgon"].get<double>();
  }
  std::map<std::string, int> flags;
  std::size_t rows = 0;
  for (const Block& b : blocks) {
    for (const Row& r : b) {
      // set_no x residual_mgon sigma_mgon w flags set direction
      EXPECT_EQ(r.size(), 8u);
      if (r.size() != 8u) continue;
      const std::string key = r[6] + " " + r[7];
      EXPECT_TRUE(sigma_json.count(key)) << key;
      EXPECT_NEAR(D(r[3]), sigma_json[key], kPrintedRelTol * sigma_json[key])
          << key;
      EXPECT_GT(D(r[3]), 0.0);
      flags[key] = std::atoi(r[5].c_str());
      ++rows;
    }
  }
  EXPECT_EQ(rows, j["transfers"].size());
  return flags;
}

// The vertical shaft turns the car from yaw 41.30 to 41.35 deg over a set
// (examples/scenarios/vertical_shaft.yaml): 0.05 deg = 0.0556 gon.
constexpr double kShaftHeadingChangeGon = 0.05 / 0.9;
// 1D over 276 s: the alignment bias error (ARW / sqrt(70 s)) over ~206 s
// and the ARW walk give ~5 mgon (1 sigma); 4 sigma.
constexpr double kEulerHeadingTolGon = 0.020;
// Batch: the bias from all three rests, ~3 mgon (1 sigma); 3.5 sigma.
constexpr double kBatchHeadingTolGon = 0.010;

TEST(PlotsCli, ProcessEulerHeadingOffsetsLoops) {
  const std::string dir = test::TempDir();
  ASSERT_EQ(RunAzt("simulate " + Scenario("vertical_shaft.yaml") + " --out " +
                   dir + "/sim --sets 3 --seed 11 > /dev/null"),
            0);
  const std::string out = dir + "/out";
  ASSERT_EQ(RunAzt("process " + dir +
                   "/sim/campaign.yaml --method euler1d "
                   "--json " +
                   dir + "/p.json --out " + out + " > /dev/null"),
            0);
  const nlohmann::json j = nlohmann::json::parse(ReadAll(dir + "/p.json"));
  // Fig. 5 left: one block per set, all overlaid, the ride down visible as
  // a heading change of the small turn in the car (0.12 deg = 0.133 gon).
  const std::vector<Block> heading = ReadBlocks(out + "/heading.dat");
  ASSERT_EQ(heading.size(), 3u);
  for (const Block& b : heading) {
    ASSERT_GT(b.size(), 2000u);  // 276 s at ~10 Hz
    EXPECT_EQ(b.front().size(), 2u);
    EXPECT_EQ(D(b.front()[0]), 0.0);
    EXPECT_NEAR(D(b.back()[0]), 276.0, 0.5);
    EXPECT_NEAR(D(b.back()[1]), kShaftHeadingChangeGon, kEulerHeadingTolGon);
  }
  const std::string gp = ReadAll(out + "/heading.gp");
  for (const char* set : {"'set01'", "'set02'", "'set03'"}) {
    EXPECT_NE(gp.find(set), std::string::npos) << "key names " << set;
  }
  // Fig. 5 right: sigma column = the transfers' sigma; a clean simulation
  // flags nothing.
  const std::map<std::string, int> flags = CheckOffsets(out, j);
  EXPECT_EQ(flags.size(), 6u);
  for (const auto& f : flags) EXPECT_EQ(f.second, 0) << f.first;
  EXPECT_NE(ReadAll(out + "/offsets.gp").find("with yerrorbars"),
            std::string::npos);
  // The key's direction means are signed as in the text report's summary
  // (BOTTOM -> TOP is about -75.75 gon, not 324.25).
  for (const nlohmann::json& d : j["summary"]) {
    char mean[64];
    std::snprintf(mean, sizeof(mean), "mean %.5f gon",
                  d["mean_gon"].get<double>());
    EXPECT_NE(ReadAll(out + "/offsets.gp").find(mean), std::string::npos)
        << mean;
  }
  // Fig. 7: one loop TOP-BOTTOM-TOP per set, misclosure within 4 sigma.
  const std::vector<Block> loops = ReadBlocks(out + "/loops.dat");
  ASSERT_EQ(loops.size(), 1u);
  ASSERT_EQ(loops[0].size(), 3u);
  for (const Row& r : loops[0]) {
    ASSERT_EQ(r.size(), 8u);
    EXPECT_EQ(r[7], "TOP-BOTTOM-TOP");
    EXPECT_LT(std::abs(D(r[2])), 4.0 * D(r[3]));
  }
  for (const char* name : {"heading", "offsets", "loops"}) {
    ExpectImages(out, name);
  }
}

// Three sets of the vertical shaft with a 100 mgon gross error in the first
// BOTTOM reading of set02.
void SimulateShaftWithGrossError(const std::string& dir) {
  ASSERT_EQ(RunAzt("simulate " + Scenario("vertical_shaft.yaml") + " --out " +
                   dir + "/sim --sets 3 --seed 12 > /dev/null"),
            0);
  AddGrossError(dir + "/sim/set02_tps.txt", "BOTTOM", 0.100);
}

// The Euler residual test flags both transfers of set02 (and only those).
TEST(PlotsCli, GrossErrorFlaggedByResidualTest) {
  const std::string dir = test::TempDir();
  SimulateShaftWithGrossError(dir);
  ASSERT_EQ(RunAzt("process " + dir +
                   "/sim/campaign.yaml --method euler1d "
                   "--json " +
                   dir + "/e.json --out " + dir + "/euler > /dev/null"),
            0);
  const std::map<std::string, int> euler = CheckOffsets(
      dir + "/euler", nlohmann::json::parse(ReadAll(dir + "/e.json")));
  for (const auto& f : euler) {
    const bool bad = f.first.rfind("set02 ", 0) == 0;
    EXPECT_EQ(f.second, bad ? 1 : 0) << f.first;
  }
  ExpectImages(dir + "/euler", "offsets");
}

// The batch adjustment's data snooping removes the reading, and the plot
// marks the transfers of that occupation with bit 2. (Minutes under the
// sanitizers: labelled long, tests/apps/CMakeLists.txt.)
TEST(PlotsCli, GrossErrorFlaggedByBatchDataSnooping) {
  const std::string dir = test::TempDir();
  SimulateShaftWithGrossError(dir);
  ASSERT_EQ(RunAzt("process " + dir +
                   "/sim/campaign.yaml --method batch "
                   "--json " +
                   dir + "/b.json --out " + dir + "/batch > /dev/null"),
            0);
  const nlohmann::json jb = nlohmann::json::parse(ReadAll(dir + "/b.json"));
  ASSERT_EQ(jb["outliers"].size(), 1u) << jb["outliers"].dump();
  EXPECT_EQ(jb["outliers"][0]["set"], "set02");
  const std::map<std::string, int> batch = CheckOffsets(dir + "/batch", jb);
  // The reading was at the second occupation (BOTTOM): both transfers of
  // set02 touch it; after its removal they agree with the other sets.
  for (const auto& f : batch) {
    const bool bad = f.first.rfind("set02 ", 0) == 0;
    EXPECT_EQ(f.second, bad ? 2 : 0) << f.first;
  }
  const std::string gp = ReadAll(dir + "/batch/offsets.gp");
  EXPECT_NE(gp.find("removed by data snooping"), std::string::npos);
  // The batch heading track (for the plot) is there too.
  const std::vector<Block> heading = ReadBlocks(dir + "/batch/heading.dat");
  EXPECT_EQ(heading.size(), 3u);
  for (const Block& b : heading) {
    ASSERT_FALSE(b.empty());
    EXPECT_NEAR(D(b.back()[1]), kShaftHeadingChangeGon, kBatchHeadingTolGon);
  }
  ExpectImages(dir + "/batch", "offsets");
  ExpectImages(dir + "/batch", "heading");
}

TEST(PlotsCli, WithoutGnuplotANoteAndTheDataFiles) {
  const std::string dir = test::TempDir();
  ASSERT_EQ(RunAzt("simulate " + Scenario("turning_table_level.yaml") +
                   " --out " + dir + "/sim --sets 1 > /dev/null"),
            0);
  // The shell finds azt by its path; gnuplot is not on the PATH.
  const std::string cmd = "PATH=/nonexistent " + std::string(AZT_BINARY) +
                          " process " + dir +
                          "/sim/campaign.yaml --method euler1d --out " + dir +
                          "/out > /dev/null 2> " + dir + "/err.txt";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const std::string err = ReadAll(dir + "/err.txt");
  EXPECT_NE(err.find("note: gnuplot not found"), std::string::npos) << err;
  EXPECT_NE(err.find("install gnuplot-nox"), std::string::npos) << err;
  for (const char* name : {"heading", "offsets"}) {
    EXPECT_FALSE(ReadBlocks(dir + "/out/" + name + ".dat").empty()) << name;
    EXPECT_TRUE(Exists(dir + "/out/" + name + ".gp")) << name;
    EXPECT_FALSE(Exists(dir + "/out/" + name + ".png")) << name;
    EXPECT_FALSE(Exists(dir + "/out/" + name + ".svg")) << name;
  }
}

// Bad input: exit 1 and no output folder, no plot.
TEST(PlotsCli, NoOutputOnBadInput) {
  const std::string dir = test::TempDir();
  EXPECT_EQ(RunAzt("process " + dir + "/missing.yaml --out " + dir +
                   "/out 2> /dev/null"),
            1);
  EXPECT_FALSE(Exists(dir + "/out/offsets.dat"));
  std::ofstream(dir + "/bad.csv") << "not an IMU log\n";
  EXPECT_EQ(
      RunAzt("allan " + dir + "/bad.csv --out " + dir + "/allan 2> /dev/null"),
      1);
  EXPECT_FALSE(Exists(dir + "/allan/allan.dat"));
}

// White rate noise of ARW 0.55 deg/h/sqrt(Hz) plus a rate random walk (so
// that the curve turns up and has an interior minimum), 100 Hz, 2000 s.
std::string WriteStaticLog(const std::string& dir) {
  const std::string csv = dir + "/static.csv";
  KvhCsvWriter writer(csv, 100.0);
  std::mt19937_64 rng(21);
  std::normal_distribution<double> g(0.0, 1.0);
  const double sigma = WhiteRateSigmaPerSampleRadPerS(0.55, 100.0);
  // RRW K = 2 deg/h/sqrt(h): rate step sigma K sqrt(dt); the curves of
  // white noise and random walk cross at tau = sqrt(3) N / K ~ 29 s.
  const double rrw_step = DegPerHToRadPerS(2.0) / 60.0 * std::sqrt(0.01);
  Eigen::Vector3d walk = Eigen::Vector3d::Zero();
  for (int i = 0; i < 200000; ++i) {
    ImuSample s;
    s.time_s = i / 100.0;
    s.sequence = static_cast<std::int16_t>(i % 128);
    walk += rrw_step * Eigen::Vector3d(g(rng), g(rng), g(rng));
    s.omega_ib_c_rad_s = walk + sigma * Eigen::Vector3d(g(rng), g(rng), g(rng));
    s.f_ib_c_m_s2 = Eigen::Vector3d(0, 0, kStandardGravityMPerS2);
    s.status = kKvhStatusValid;
    writer.Write(s);
  }
  writer.Commit();
  return csv;
}

// Fig. 3 and 4: the band columns bracket the curve, the read-outs are the
// JSON's, each axis plot draws the ARW and BI lines, the PSD file has the
// white level 2 ARW^2.
TEST(PlotsCli, AllanWithConfidenceBandReadOutsAndPsd) {
  const std::string dir = test::TempDir();
  const std::string csv = WriteStaticLog(dir);
  const std::string out = dir + "/out";
  ASSERT_EQ(RunAzt("allan " + csv + " --json " + dir + "/a.json --psd " + dir +
                   "/psd.csv --out " + out + " > /dev/null"),
            0);
  const nlohmann::json j = nlohmann::json::parse(ReadAll(dir + "/a.json"));
  const std::vector<Block> blocks = ReadBlocks(out + "/allan.dat");
  ASSERT_EQ(blocks.size(), 2u);
  const char* axes[3] = {"x", "y", "z"};
  ASSERT_EQ(blocks[0].size(), j["axes"]["x"]["tau_s"].size());
  for (std::size_t i = 0; i < blocks[0].size(); ++i) {
    const Row& r = blocks[0][i];
    ASSERT_EQ(r.size(), 13u);  // tau, then adev ci_low ci_high edf per axis
    for (int a = 0; a < 3; ++a) {
      const double adev = D(r[1 + 4 * a]);
      EXPECT_NEAR(adev, j["axes"][axes[a]]["adev_deg_per_h"][i].get<double>(),
                  kPrintedRelTol * adev);
      EXPECT_LT(D(r[2 + 4 * a]), adev);
      EXPECT_GT(D(r[3 + 4 * a]), adev);
      EXPECT_NEAR(D(r[4 + 4 * a]), j["axes"][axes[a]]["edf"][i].get<double>(),
                  kPrintedRelTol * D(r[4 + 4 * a]));
    }
  }
  ASSERT_EQ(blocks[1].size(), 3u);
  for (int a = 0; a < 3; ++a) {
    const Row& r = blocks[1][a];
    ASSERT_EQ(r.size(), 7u);
    const nlohmann::json& ja = j["axes"][axes[a]];
    EXPECT_EQ(D(r[1]), 1.0);  // ARW read at tau = 1 s
    EXPECT_NEAR(D(r[2]), ja["arw_deg_per_h_per_sqrt_hz"].get<double>(), 1e-6);
    EXPECT_NEAR(D(r[2]), 0.55, 0.05);
    EXPECT_NEAR(D(r[5]), ja["bias_instability_deg_per_h"].get<double>(), 1e-6);
    EXPECT_NEAR(D(r[5]) * 0.664, D(r[4]), 1e-6);
    EXPECT_EQ(r[6], "0");  // the random walk turns the curve up
    const std::string gp =
        ReadAll(out + "/allan_" + std::string(axes[a]) + ".gp");
    EXPECT_NE(gp.find("plot 'allan.dat'"), std::string::npos);
    EXPECT_NE(gp.find("arw / sqrt(x)"), std::string::npos);
    EXPECT_NE(gp.find("BI = σ_min / 0.664"), std::string::npos);
    EXPECT_NE(gp.find("filledcurves"), std::string::npos);
    ExpectImages(out, std::string("allan_") + axes[a]);
  }
  ExpectImages(out, "allan");
  // PSD: frequency, PSD and ASD per axis; in 0.1-1 Hz the white level
  // 2 ARW^2 within 15 % (the random walk adds below 0.1 Hz).
  const std::vector<Block> psd = ReadBlocks(out + "/psd.dat");
  ASSERT_EQ(psd.size(), 1u);
  double sum = 0.0;
  int n = 0;
  for (const Row& r : psd[0]) {
    ASSERT_EQ(r.size(), 7u);
    EXPECT_GT(D(r[0]), 0.0);  // the DC bin is left out (log axis)
    EXPECT_NEAR(D(r[4]), std::sqrt(D(r[1])), kPrintedRelTol * D(r[4]));
    if (D(r[0]) >= 0.1 && D(r[0]) <= 1.0) {
      sum += D(r[1]);
      ++n;
    }
  }
  ASSERT_GT(n, 10);
  EXPECT_NEAR(sum / n / (2.0 * 0.55 * 0.55), 1.0, 0.15);
  ExpectImages(out, "psd");
}

// Histogram counts add up to the transfers of all runs, the predicted
// curve peaks at n w / (sigma sqrt(2 pi)), the raw errors are the JSON's.
// (Minutes under the sanitizers: labelled long.)
TEST(PlotsCli, MonteCarloHistogramWithNormalCurves) {
  const std::string dir = test::TempDir();
  const std::string out = dir + "/out";
  constexpr int kRuns = 6;
  ASSERT_EQ(RunAzt("montecarlo " + Scenario("turning_table_level.yaml") +
                   " --runs " + std::to_string(kRuns) +
                   " --sets 2 --threads 2 --seed 3 --methods euler1d,euler3d "
                   "--json " +
                   dir + "/mc.json --out " + out + " > /dev/null"),
            0);
  const nlohmann::json j = nlohmann::json::parse(ReadAll(dir + "/mc.json"));
  for (const char* method : {"euler1d", "euler3d"}) {
    const nlohmann::json& jm = j["methods"][method];
    const int count = jm["error_mgon"]["count"].get<int>();
    EXPECT_EQ(count, kRuns * 2);  // one transfer per set, 2 sets per run
    const std::vector<Block> b =
        ReadBlocks(out + "/montecarlo_" + std::string(method) + ".dat");
    ASSERT_EQ(b.size(), 3u);
    int sum = 0;
    double width = 0.0;
    for (const Row& r : b[0]) {
      ASSERT_EQ(r.size(), 4u);  // center low high count
      sum += std::atoi(r[3].c_str());
      width = D(r[2]) - D(r[1]);
    }
    EXPECT_EQ(sum, count);
    const double sigma = jm["apriori_sigma_mgon"].get<double>();
    const double sd = jm["error_mgon"]["sd"].get<double>();
    double peak_pred = 0.0, peak_emp = 0.0;
    for (const Row& r : b[1]) {
      ASSERT_EQ(r.size(), 3u);
      peak_pred = std::max(peak_pred, D(r[1]));
      peak_emp = std::max(peak_emp, D(r[2]));
    }
    const double root_2pi = std::sqrt(2.0 * 3.14159265358979);
    // 241 curve points over >= 7 sigma: the grid misses the peak by < 0.1 %.
    EXPECT_NEAR(peak_pred, count * width / (sigma * root_2pi),
                1e-3 * peak_pred);
    EXPECT_NEAR(peak_emp, count * width / (sd * root_2pi), 1e-3 * peak_emp);
    ASSERT_EQ(b[2].size(), static_cast<std::size_t>(count));
    double mean = 0.0;
    for (const Row& r : b[2]) mean += D(r[0]) / count;
    EXPECT_NEAR(mean, jm["error_mgon"]["mean"].get<double>(), 1e-6);
    ExpectImages(out, std::string("montecarlo_") + method);
  }
}

}  // namespace
}  // namespace azt
