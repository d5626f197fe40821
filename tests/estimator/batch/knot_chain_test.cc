// The batch's knot chain (docs/rests.md, estimator/rest_check.h): rest
// edges that still turn are moved into the ride, a reading in a moved span
// is tied to the attitude at its own epoch; on clean rests nothing moves.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimator/batch/problem.h"
#include "estimator/campaign_processing.h"
#include "estimator/motion_detection.h"
#include "estimator/rest_check.h"
#include "models/angle.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "tests/sim_campaign.h"
#include "tests/test_util.h"

namespace azt {
namespace {

SimulationResult SimulateSets(const Scenario& s, int sets,
                              std::uint64_t seed) {
  SimulationOptions o;
  o.write_files = false;
  o.keep_samples = true;
  o.sets = sets;
  o.seed = seed;
  return Simulate(s, o);
}

MotionDetectionOptions Motion(const Scenario& s) {
  return MotionOptionsForImu(MotionDetectionOptions(), s.imu.model);
}

// The settling shaft with the scenario's own static periods as hand-given
// rests: rests 2 and 3 start at the end of the ride and hold the settle.
TEST(KnotChain, MovesTheSettleOutOfHandGivenRests) {
  const Scenario s = test::ExampleScenario("vertical_shaft_settle.yaml");
  SimulationResult r = SimulateSets(s, 2, 41);
  CampaignData c = test::SimulationToCampaign(s, &r);
  const CampaignData given = c;
  const std::vector<KnotMove> moves = MoveTurningEdges(&c, Motion(s), {});
  ASSERT_EQ(moves.size(), 4u);  // rests 2 and 3 of both sets
  for (const KnotMove& k : moves) {
    SCOPED_TRACE(k.set + " rest " + std::to_string(k.period + 1));
    EXPECT_TRUE(k.at_start);
    EXPECT_GE(k.period, 1);
    const StaticPeriod& before =
        given.sets[k.set_index].static_periods[k.period];
    const StaticPeriod& after = c.sets[k.set_index].static_periods[k.period];
    EXPECT_NEAR(k.t0_s, before.t0_s, 1e-9);
    EXPECT_EQ(after.begin, k.end);
    EXPECT_EQ(after.end, before.end);
    // tau = 2 s, 0.5 .. 1.5 deg: the rate stands out of the 1 s noise for
    // several tau.
    EXPECT_GT(k.duration_s, 3.0);
    EXPECT_LT(k.duration_s, 20.0);
  }
  // The first rests (no ride before them) are as given.
  for (std::size_t i = 0; i < c.sets.size(); ++i) {
    EXPECT_EQ(c.sets[i].static_periods[0].begin,
              given.sets[i].static_periods[0].begin);
  }
  // The rest check rejects the given rests and passes the shortened ones.
  std::vector<Finding> f;
  AddRestCheckFindings(given, Motion(s), {}, &f);
  EXPECT_EQ(f.size(), 4u);
  f.clear();
  AddRestCheckFindings(c, Motion(s), {}, &f);
  EXPECT_TRUE(f.empty()) << f.front().message;
  // ApplyKnotMoves gives the same rests from the moves alone.
  CampaignData again = given;
  ApplyKnotMoves(moves, &again);
  for (std::size_t i = 0; i < c.sets.size(); ++i) {
    for (std::size_t p = 0; p < c.sets[i].static_periods.size(); ++p) {
      EXPECT_EQ(again.sets[i].static_periods[p].begin,
                c.sets[i].static_periods[p].begin);
      EXPECT_EQ(again.sets[i].static_periods[p].end,
                c.sets[i].static_periods[p].end);
    }
  }
  // Reported with set, rest and span; no reading lies in a moved span.
  f.clear();
  AddKnotFindings(c, moves, &f);
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0].check, "rest_knots");
  EXPECT_EQ(f[0].severity, FindingSeverity::kNote);
  EXPECT_EQ(f[0].set, c.sets[0].name);
  EXPECT_NE(f[0].message.find("rest 2"), std::string::npos) << f[0].message;
}

TEST(KnotChain, QuietOnCleanDetectedRests) {
  // 6 sets of the clean shaft, 18 detected rests: a chunk is moved with
  // probability <= 1e-3 over the whole campaign.
  const Scenario s = test::ExampleScenario("vertical_shaft.yaml");
  SimulationResult r = SimulateSets(s, 6, 42);
  CampaignData c = test::SimulationToCampaign(s, &r);
  for (SetData& d : c.sets) {
    d.static_periods = DetectStaticPeriods(d.samples, d.rate_hz, Motion(s));
  }
  EXPECT_TRUE(MoveTurningEdges(&c, Motion(s), {}).empty());
}

// One set of the settling shaft with the scenario's rests (the settle in
// them) and a reading 1.5 s into rest 2, while the car still turns by
// tenths of a degree: with the knot chain the reading is tied to the
// attitude at its epoch and the transfers are right; without it the rest
// is one attitude and they are off by the settle.
struct KnotRun {
  std::vector<double> error_mgon, sigma_mgon;
  std::vector<KnotMove> knots;
};

KnotRun RunSettledSet(bool knot_chain, std::uint64_t seed) {
  Scenario s = test::ExampleScenario("vertical_shaft_settle.yaml");
  s.static_periods[1].readings = {{105.5, 1}, {130.0, 1}, {138.0, 1}};
  SimulationResult r = SimulateSets(s, 1, seed);
  const std::vector<TrueTransfer> truth = r.transfers;
  CampaignData c = test::SimulationToCampaign(s, &r);
  batch::BatchOptions o;
  o.knot_chain = knot_chain;
  const batch::BatchResult b = batch::RunBatch(c, o);
  KnotRun out;
  out.knots = b.knots;
  EXPECT_EQ(b.transfers.size(), truth.size());
  for (std::size_t k = 0; k < truth.size() && k < b.transfers.size(); ++k) {
    out.error_mgon.push_back(
        RadToMgon(AngleDifferenceRad(b.transfers[k].orientation_offset_rad,
                                     truth[k].orientation_offset_rad)));
    out.sigma_mgon.push_back(RadToMgon(b.transfers[k].sigma_rad));
  }
  return out;
}

TEST(KnotChain, ReadingInAMovedSpanIsTiedToItsOwnEpoch) {
  for (std::uint64_t seed : {43u, 44u}) {
    SCOPED_TRACE(seed);
    const KnotRun with = RunSettledSet(true, seed);
    ASSERT_EQ(with.error_mgon.size(), 2u);
    ASSERT_EQ(with.knots.size(), 2u);
    EXPECT_LT(with.knots[0].t0_s, 105.5);
    EXPECT_GT(with.knots[0].t1_s, 105.5);  // the reading is in the knot span
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_LT(std::abs(with.error_mgon[k]), 4.0 * with.sigma_mgon[k])
          << with.error_mgon[k] << " sigma " << with.sigma_mgon[k];
    }
    const KnotRun without = RunSettledSet(false, seed);
    ASSERT_EQ(without.error_mgon.size(), 2u);
    EXPECT_TRUE(without.knots.empty());
    EXPECT_GT(std::abs(without.error_mgon[0]), 20.0 * without.sigma_mgon[0]);
    std::printf("seed %d: knots %.2f / %.2f mgon (sigma %.2f), one attitude "
                "%.1f / %.1f mgon\n",
                static_cast<int>(seed), with.error_mgon[0], with.error_mgon[1],
                with.sigma_mgon[0], without.error_mgon[0],
                without.error_mgon[1]);
  }
}

// End to end through the files: a campaign whose hand-given static
// interval of rest 2 starts at the end of the ride, with 3+ s of the
// settle in it, is warned (set and span); the batch moves the settle into
// the ride (rest_knots, set and rest) and does not reject the rests.
TEST(KnotChain, HandGivenIntervalWithSettleThroughTheFiles) {
  const Scenario s = test::ExampleScenario("vertical_shaft_settle.yaml");
  SimulationOptions o;
  o.out_dir = test::TempDir() + "/knots_hand_given";
  o.sets = 1;
  o.seed = 45;
  Simulate(s, o);
  const std::string path = o.out_dir + "/campaign.yaml";
  std::string text;
  {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  const std::string key = "static_intervals: auto";
  const std::size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, key.size(),
               "static_intervals: [[0, 70], [104, 172], [206, 276]]");
  std::ofstream(path) << text;
  const ProcessResult r = ProcessCampaignFile(path, {});
  ASSERT_TRUE(r.failed_sets.empty());
  int warned = 0, knots = 0, rejected = 0;
  auto check = [&](const Finding& f) {
    if (f.check == "static_interval_moves") {
      ++warned;
      EXPECT_EQ(f.severity, FindingSeverity::kWarning);
      EXPECT_EQ(f.set, "set01");
      EXPECT_TRUE(f.where.find("[104.00, ") != std::string::npos ||
                  f.where.find("[206.00, ") != std::string::npos)
          << f.where;
    }
    if (f.check == "rest_knots") {
      ++knots;
      EXPECT_EQ(f.set, "set01");
    }
    rejected += f.severity == FindingSeverity::kModelRejected;
  };
  for (const Finding& f : r.findings) check(f);
  for (const SetResult& sr : r.sets)
    for (const Finding& f : sr.findings) check(f);
  EXPECT_EQ(warned, 2);  // rests 2 and 3
  EXPECT_EQ(knots, 2);
  EXPECT_EQ(rejected, 0);
}

// A false alarm of the change test that splits a rest's steady run just
// after the settle (seed 6290, set03: the runs [216.9, 230.5] and
// [230.5, 276] s) leaves the piece before the split too short for a rest;
// the first reading of rest 3 (t = 229 s) lay in that piece, outside every
// rest and every steady run, and the whole campaign failed ("lies outside
// every static period"; 2 of 4000 sets in the settle Monte Carlo). The
// piece now joins the next rest's steady run: the reading is tied to the
// attitude at its own epoch, with a note.
TEST(KnotChain, ReadingInAPieceSplitOffBeforeTheRestIsTied) {
  const Scenario s = test::ExampleScenario("vertical_shaft_settle.yaml");
  SimulationOptions o;
  o.out_dir = test::TempDir() + "/knots_split_piece";
  o.sets = 3;
  o.seed = 6290;
  Simulate(s, o);
  const ProcessResult r = ProcessCampaignFile(o.out_dir + "/campaign.yaml", {});
  ASSERT_TRUE(r.failed_sets.empty());
  int tied = 0, rejected = 0;
  auto check = [&](const Finding& f) {
    if (f.check == "reading_in_settle" && f.set == "set03" &&
        f.where.find("set03_tps.txt:10") != std::string::npos) {
      ++tied;
      EXPECT_NE(f.message.find("t = 229.00 s"), std::string::npos)
          << f.message;
    }
    rejected += f.severity == FindingSeverity::kModelRejected;
  };
  for (const Finding& f : r.findings) check(f);
  for (const SetResult& sr : r.sets)
    for (const Finding& f : sr.findings) check(f);
  EXPECT_EQ(tied, 1);
  EXPECT_EQ(rejected, 0);
}

}  // namespace
}  // namespace azt
