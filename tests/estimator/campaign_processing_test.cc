// estimator/campaign_processing.h on its own: a small simulated campaign
// (the level turning table, two sets) written to files, then loaded and
// processed through LoadCampaignData / ProcessCampaignFile. The simulator
// is the oracle: its static intervals, readings and true transfers.
#include "estimator/campaign_processing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/errors.h"
#include "models/angle.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "tests/sim_campaign.h"
#include "tests/test_util.h"

namespace azt {
namespace {

// A simulated transfer lies within this many a-priori sigmas of the truth
// (a 4.4-sigma bound: 1e-5 two-sided per transfer).
constexpr double kTransferSigmas = 4.4;

struct SimulatedCampaign {
  std::string dir;
  std::string campaign_path;
  SimulationResult truth;
};

SimulatedCampaign SimulateTurningTable(const std::string& dir) {
  const Scenario s = test::ExampleScenario("turning_table_level.yaml");
  SimulationOptions opt;
  opt.out_dir = dir;
  opt.sets = 2;
  opt.seed = 11;
  SimulatedCampaign c;
  c.dir = dir;
  c.campaign_path = dir + "/campaign.yaml";
  c.truth = Simulate(s, opt);
  return c;
}

std::vector<std::string> ReadLines(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(f, line);) lines.push_back(line);
  return lines;
}

void WriteLines(const std::string& path, const std::vector<std::string>& l) {
  std::ofstream f(path);
  for (const std::string& line : l) f << line << "\n";
}

// 1-based line of the first reading (not a comment, not blank) of a TPS
// text file.
int FirstReadingLine(const std::vector<std::string>& lines) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::size_t k = lines[i].find_first_not_of(" \t");
    if (k != std::string::npos && lines[i][k] != '#')
      return static_cast<int>(i) + 1;
  }
  return 0;
}

// The line with its time field (the second) replaced.
std::string WithTime(const std::string& line, double time_s) {
  std::istringstream in(line);
  std::string station, time, rest;
  in >> station >> time;
  std::getline(in, rest);
  std::ostringstream out;
  out << station << " " << time_s << rest;
  return out.str();
}

class CampaignProcessing : public ::testing::Test {
 protected:
  void SetUp() override { sim_ = SimulateTurningTable(test::TempDir()); }
  void TearDown() override { std::filesystem::remove_all(sim_.dir); }
  std::string TpsPath(int set) const {
    return sim_.dir + "/" + sim_.truth.sets.at(set).tps_file;
  }
  void AppendToCampaign(const std::string& text) const {
    std::ofstream(sim_.campaign_path, std::ios::app) << text;
  }
  SimulatedCampaign sim_;
};

TEST_F(CampaignProcessing, LoadsEverySetAndTiesEachReadingToItsRest) {
  const LoadedCampaign loaded =
      LoadCampaignData(sim_.campaign_path, ProcessOptions());
  ASSERT_EQ(loaded.sets.size(), 2u);
  ASSERT_EQ(loaded.data.stations.size(), 2u);
  EXPECT_TRUE(loaded.findings.empty());
  for (std::size_t i = 0; i < loaded.sets.size(); ++i) {
    SCOPED_TRACE(i);
    const LoadedSet& s = loaded.sets[i];
    const SimulatedSet& truth = sim_.truth.sets[i];
    ASSERT_TRUE(s.ok) << s.error;
    EXPECT_EQ(s.data.name, truth.name);
    EXPECT_NEAR(s.data.rate_hz, 250.0, 1e-6);
    EXPECT_EQ(static_cast<long>(s.data.samples.size()), truth.num_samples);
    // The detected rests lie inside the scenario's static intervals (the
    // detection trims, never extends) and there is one per interval.
    ASSERT_EQ(s.data.static_periods.size(), truth.static_intervals_s.size());
    for (std::size_t q = 0; q < s.data.static_periods.size(); ++q) {
      EXPECT_GE(s.data.static_periods[q].t0_s,
                truth.static_intervals_s[q].first - 1e-6);
      EXPECT_LE(s.data.static_periods[q].t1_s,
                truth.static_intervals_s[q].second + 1e-6);
    }
    // Every reading is kept, tied to the rest that holds its epoch.
    ASSERT_EQ(s.data.ac.size(), truth.readings.size());
    for (const AcObservation& a : s.data.ac) {
      ASSERT_GE(a.period, 0);
      const StaticPeriod& p = s.data.static_periods.at(a.period);
      EXPECT_GE(a.time_s, p.t0_s);
      EXPECT_LE(a.time_s, p.t1_s);
      EXPECT_EQ(a.station, a.period == 0 ? "TS" : "TS2");
      EXPECT_NE(a.source_file.find(truth.tps_file), std::string::npos);
      EXPECT_GT(a.source_line, 0);
    }
  }
}

TEST_F(CampaignProcessing, ReadingOutsideEveryRestFailsItsSetAtFileAndLine) {
  std::vector<std::string> lines = ReadLines(TpsPath(0));
  const int line = FirstReadingLine(lines);
  ASSERT_GT(line, 0);
  // The middle of the 35 s turn (scenario time 122 .. 157 s).
  const double turn_s = sim_.truth.sets[0].time_origin_s + 140.0;
  lines[line - 1] = WithTime(lines[line - 1], turn_s);
  WriteLines(TpsPath(0), lines);
  const LoadedCampaign loaded =
      LoadCampaignData(sim_.campaign_path, ProcessOptions());
  ASSERT_EQ(loaded.sets.size(), 2u);
  EXPECT_FALSE(loaded.sets[0].ok);
  const std::string& e = loaded.sets[0].error;
  EXPECT_NE(e.find(sim_.truth.sets[0].tps_file + ":" + std::to_string(line)),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("lies outside every static period of set set01"),
            std::string::npos)
      << e;
  // The message counts the readings that miss.
  EXPECT_NE(e.find("1 of the set's " +
                   std::to_string(sim_.truth.sets[0].readings.size()) +
                   " readings miss the rests"),
            std::string::npos)
      << e;
  // The other set is untouched.
  EXPECT_TRUE(loaded.sets[1].ok) << loaded.sets[1].error;
}

TEST_F(CampaignProcessing, ReadingsOffByAnHourProposeTheClockOffset) {
  std::vector<std::string> lines = ReadLines(TpsPath(1));
  std::vector<std::string> shifted;
  for (const std::string& l : lines) {
    const std::size_t k = l.find_first_not_of(" \t");
    if (k == std::string::npos || l[k] == '#') {
      shifted.push_back(l);
      continue;
    }
    std::istringstream in(l);
    std::string station;
    double t_s = 0.0;
    in >> station >> t_s;
    shifted.push_back(WithTime(l, t_s + 3600.0));  // TPS clock one hour on
  }
  WriteLines(TpsPath(1), shifted);
  const LoadedCampaign loaded =
      LoadCampaignData(sim_.campaign_path, ProcessOptions());
  ASSERT_EQ(loaded.sets.size(), 2u);
  EXPECT_TRUE(loaded.sets[0].ok) << loaded.sets[0].error;
  ASSERT_FALSE(loaded.sets[1].ok);
  const std::string& e = loaded.sets[1].error;
  EXPECT_NE(e.find("lies outside every static period of set set02"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("all of them fall at rest with tps_time_offset_s: -3600.0"),
            std::string::npos)
      << e;
}

TEST_F(CampaignProcessing, ExclusionsAreAppliedAndNoted) {
  std::vector<std::string> lines = ReadLines(TpsPath(0));
  const int line = FirstReadingLine(lines);
  ASSERT_GT(line, 0);
  // The excluded line is not parsed at all: make it unreadable.
  lines[line - 1] = "TS not-a-number 12,5";
  WriteLines(TpsPath(0), lines);
  AppendToCampaign("exclude:\n  - {reading: " + sim_.truth.sets[0].tps_file +
                   ":" + std::to_string(line) + ", reason: test reading}\n" +
                   "  - {set: set02, reason: test set}\n");
  const LoadedCampaign loaded =
      LoadCampaignData(sim_.campaign_path, ProcessOptions());
  // set02 is not read; its exclusion is a campaign note.
  ASSERT_EQ(loaded.sets.size(), 1u);
  ASSERT_EQ(loaded.findings.size(), 1u);
  EXPECT_EQ(loaded.findings[0].check, "excluded");
  EXPECT_EQ(loaded.findings[0].severity, FindingSeverity::kNote);
  EXPECT_EQ(loaded.findings[0].set, "set02");
  EXPECT_NE(loaded.findings[0].message.find("test set"), std::string::npos);
  // set01 loads without the excluded reading and says so.
  const LoadedSet& s = loaded.sets[0];
  ASSERT_TRUE(s.ok) << s.error;
  EXPECT_EQ(s.data.ac.size(), sim_.truth.sets[0].readings.size() - 1);
  bool noted = false;
  for (const Finding& f : s.findings) {
    if (f.check != "excluded") continue;
    noted = true;
    EXPECT_EQ(f.where,
              sim_.truth.sets[0].tps_file + ":" + std::to_string(line));
    EXPECT_NE(f.message.find("test reading"), std::string::npos);
  }
  EXPECT_TRUE(noted);
}

TEST_F(CampaignProcessing, BrokenTpsRowIsACampaignErrorAtFileAndLine) {
  std::vector<std::string> lines = ReadLines(TpsPath(0));
  const int line = FirstReadingLine(lines);
  ASSERT_GT(line, 0);
  lines[line - 1] = "TS 35,20 62.56123";  // a decimal comma
  WriteLines(TpsPath(0), lines);
  CampaignProcessOptions options;
  options.method = Method::kEuler3d;
  try {
    ProcessCampaignFile(sim_.campaign_path, options);
    ADD_FAILURE() << "a broken TPS row was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(sim_.truth.sets[0].tps_file + ":" +
                                         std::to_string(line)),
              std::string::npos)
        << e.what();
  }
}

TEST_F(CampaignProcessing, FailedSetsKeepTheirPlaceInTheResult) {
  // set01's first reading in the turn: set01 fails with its file:line,
  // set02 is processed, and the result lists both in campaign order.
  std::vector<std::string> lines = ReadLines(TpsPath(0));
  const int line = FirstReadingLine(lines);
  lines[line - 1] =
      WithTime(lines[line - 1], sim_.truth.sets[0].time_origin_s + 140.0);
  WriteLines(TpsPath(0), lines);
  CampaignProcessOptions options;
  options.method = Method::kEuler3d;
  const ProcessResult r = ProcessCampaignFile(sim_.campaign_path, options);
  ASSERT_EQ(r.sets.size(), 2u);
  EXPECT_EQ(r.sets[0].name, "set01");
  EXPECT_FALSE(r.sets[0].ok);
  EXPECT_NE(r.sets[0].error.find(sim_.truth.sets[0].tps_file + ":" +
                                 std::to_string(line)),
            std::string::npos)
      << r.sets[0].error;
  ASSERT_EQ(r.failed_sets.size(), 1u);
  EXPECT_EQ(r.failed_sets[0], "set01");
  EXPECT_EQ(r.sets[1].name, "set02");
  EXPECT_TRUE(r.sets[1].ok) << r.sets[1].error;
  ASSERT_FALSE(r.transfers.empty());
  for (const TransferResult& t : r.transfers) EXPECT_EQ(t.set, "set02");
}

TEST_F(CampaignProcessing, EulerTransfersAgreeWithTheSimulatedTruth) {
  CampaignProcessOptions options;
  options.method = Method::kEuler3d;
  const ProcessResult r = ProcessCampaignFile(sim_.campaign_path, options);
  EXPECT_EQ(r.method, Method::kEuler3d);
  EXPECT_TRUE(r.AllSetsOk());
  EXPECT_FALSE(r.ModelRejected());
  ASSERT_EQ(r.transfers.size(), sim_.truth.transfers.size());
  for (std::size_t i = 0; i < r.transfers.size(); ++i) {
    const TransferResult& t = r.transfers[i];
    const TrueTransfer& truth = sim_.truth.transfers[i];
    SCOPED_TRACE(t.set + " " + t.from + " -> " + t.to);
    EXPECT_EQ(t.from, truth.from);
    EXPECT_EQ(t.to, truth.to);
    ASSERT_GT(t.sigma_rad, 0.0);
    EXPECT_LT(std::fabs(AngleDifferenceRad(t.orientation_offset_rad,
                                           truth.orientation_offset_rad)),
              kTransferSigmas * t.sigma_rad);
  }
  // The settings say where the method came from.
  bool source = false;
  for (const auto& kv : r.settings)
    if (kv.first == "method source" && kv.second == "command line")
      source = true;
  EXPECT_TRUE(source);
}

}  // namespace
}  // namespace azt
