// Model tests that act (issue 11): each check fires on its mistake and
// stays quiet on clean data. Unit tests of the group tests, the snooping
// stop rule and the transfer w-tests, and the simulator as oracle for the
// three cases of the issue (Hz/V in degrees, a gyro in rad/s under a deg/s
// header, face-II readings not reduced) and the ARW mismatch.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "estimator/report/batch_report.h"
#include "estimator/batch/model_tests.h"
#include "estimator/batch/problem.h"
#include "estimator/stats/chi_square.h"
#include "estimator/combination_tests.h"
#include "estimator/pipeline.h"
#include "estimator/euler/transfer.h"
#include "io/errors.h"
#include "models/angle.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "tests/sim_campaign.h"

namespace azt {
namespace {

using batch::CheckSnoopingStop;
using batch::GroupTestInput;
using batch::ResidualGroupKind;
using batch::ResidualRow;
using batch::RunGroupTests;

// ---------------------------------------------------------------- groups

GroupTestInput SyntheticGroups(double imu_scale, double ac_scale,
                               std::uint64_t seed) {
  // Two sets of 600 IMU rows each with 100 own parameters, 3 stations of 8
  // readings with redundancy 0.75 on average; global dof = n - u exactly.
  // Each group's Omega is exactly chi^2 of its redundancy (as for a real
  // adjustment): 500 of a set's IMU rows and 3 of each 4 readings carry
  // N(0, 1) with redundancy 1, the others are absorbed by the parameters
  // (v = 0, redundancy 0).
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  GroupTestInput in;
  in.set_names = {"s1", "s2"};
  in.set_parameters = {100, 100};
  const double r_ac = 0.75;
  int ac = 0;
  for (int s = 0; s < 2; ++s) {
    for (int k = 0; k < 600; ++k) {
      ResidualRow r;
      r.set = s;
      r.v = k < 500 ? imu_scale * n01(rng) : 0.0;
      in.rows.push_back(r);
    }
    for (const char* st : {"A", "B", "C"}) {
      for (int k = 0; k < 4; ++k) {
        ResidualRow r;
        r.kind = ResidualGroupKind::kAcStation;
        r.set = s;
        r.station = st;
        r.redundancy = k < 3 ? 1.0 : 0.0;
        r.v = k < 3 ? ac_scale * n01(rng) : 0.0;
        in.rows.push_back(r);
        ++ac;
      }
    }
  }
  in.num_residuals = 1200 + ac;
  // u = set parameters + the AC readings' hat share.
  in.num_parameters = 200 + static_cast<int>(std::lround(ac * (1 - r_ac)));
  return in;
}

TEST(GroupTests, RedundancySharedExactlyAndSidakLevel) {
  const auto g = RunGroupTests(SyntheticGroups(1.0, 1.0, 1), 0.05);
  ASSERT_EQ(g.groups.size(), 5u);  // 3 stations + 2 sets
  double r = 0.0;
  for (const auto& x : g.groups) r += x.redundancy;
  EXPECT_NEAR(r, 1224 - 206, 1e-9);  // n - u
  EXPECT_NEAR(g.groups[0].redundancy, 8 * 0.75, 1e-12);
  EXPECT_NEAR(g.groups[3].redundancy, 500.0, 1e-9);
  EXPECT_EQ(g.tests, 6);
  EXPECT_NEAR(1.0 - std::pow(1.0 - g.alpha_test, 6), 0.05, 1e-12);
}

TEST(GroupTests, FalseAlarmRateMatchesFamilyAlpha) {
  // 1000 clean campaigns: the share with any rejected group is
  // 1 - (1 - alpha)^5 = 4.2 % (the global test is the sixth member of the
  // family of alpha_fw = 5 %). 99 % interval of a binomial proportion,
  // n = 1000: +- 2.58 sqrt(p (1 - p) / n) = +- 1.6 %.
  int any = 0;
  const int n = 1000;
  double alpha5 = 0.0;
  for (int i = 0; i < n; ++i) {
    const auto g = RunGroupTests(SyntheticGroups(1.0, 1.0, 100 + i), 0.05);
    alpha5 = 1.0 - std::pow(1.0 - g.alpha_test, 5);
    bool rej = false;
    for (const auto& x : g.groups) rej |= x.tested && !x.passed;
    any += rej;
  }
  const double rate = static_cast<double>(any) / n;
  const double half = 2.58 * std::sqrt(alpha5 * (1 - alpha5) / n);
  EXPECT_NEAR(rate, alpha5, half) << "rate " << rate << " expected " << alpha5;
}

TEST(GroupTests, NoisyGyroRejectsItsSetsOnly) {
  // ARW 0.65 against 0.55: variance factor (0.65 / 0.55)^2 = 1.40.
  const auto g = RunGroupTests(SyntheticGroups(0.65 / 0.55, 1.0, 7), 0.05);
  for (const auto& x : g.groups) {
    if (x.kind == ResidualGroupKind::kImuSet) {
      EXPECT_FALSE(x.passed) << x.set;
      EXPECT_NEAR(x.variance_factor, 1.40, 0.2);
      EXPECT_LT(x.variance_factor, batch::kModelErrorVarianceFactor);
    }
  }
}

// ------------------------------------------------------------- stop rule

TEST(SnoopingStop, EachRuleFiresAndStaysQuiet) {
  using V = std::vector<std::pair<std::string, std::string>>;
  // A first blunder: removal goes ahead.
  EXPECT_FALSE(CheckSnoopingStop({}, "s1", "A", 0, 40.0, 60, false).stopped);
  // A second reading of the same station in the set: still allowed.
  EXPECT_FALSE(
      CheckSnoopingStop(V{{"s1", "A"}}, "s1", "A", 0, 5.0, 60, true).stopped);
  // A third: the set is inconsistent.
  const auto s3 = CheckSnoopingStop(V{{"s1", "A"}, {"s1", "A"}}, "s1", "A", 0,
                                    5.0, 60, true);
  EXPECT_TRUE(s3.stopped);
  EXPECT_EQ(s3.rule, "per_station");
  EXPECT_NE(s3.message.find("set s1"), std::string::npos);
  // More than 10 % of the readings: 3 of 24 (12.5 %).
  const auto f = CheckSnoopingStop(V{{"s1", "A"}, {"s2", "B"}}, "s3", "C", 0,
                                   5.0, 24, true);
  EXPECT_TRUE(f.stopped);
  EXPECT_EQ(f.rule, "fraction");
  // |w| still > 10 after a removal in the same set.
  const auto w = CheckSnoopingStop(V{{"s1", "A"}}, "s1", "B", 0, -719.0, 60,
                                   true);
  EXPECT_TRUE(w.stopped);
  EXPECT_EQ(w.rule, "w_after_removal");
  // A second blunder in another set is removed on its own.
  EXPECT_FALSE(
      CheckSnoopingStop(V{{"s1", "A"}}, "s2", "B", 0, -30.0, 60, true).stopped);
  EXPECT_FALSE(
      CheckSnoopingStop(V{{"s1", "A"}}, "s2", "B", 0, 9.0, 60, true).stopped);
}

// ------------------------------------------------------ transfer w-tests

// A 10-set shaft campaign's transfers (TOP known, BOTTOM unknown,
// top-bottom-top) with their complete a priori covariance; errors drawn
// from it.
struct ShaftTransfers {
  std::vector<StationPrior> stations;
  std::vector<TransferResult> transfers;
  Eigen::MatrixXd cov;
};

ShaftTransfers MakeShaft(int sets) {
  ShaftTransfers s;
  s.stations = {{"TOP", true, 0.0, 0.0}, {"BOTTOM", false, 0.0, 0.0}};
  TransferNoise noise;
  noise.arw_deg_per_h_per_sqrt_hz = 0.55;
  noise.ac_sigma_rad = MgonToRad(0.5);
  noise.bias_instability_deg_per_h = 0.025;
  noise.bias_correlation_time_s = 1000.0;
  const int n = 2 * sets;
  s.cov = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < sets; ++k) {
    std::vector<TransferResult> t(2);
    t[0].set = t[1].set = "set" + std::to_string(k + 1);
    t[0].from = "TOP";
    t[0].to = "BOTTOM";
    t[1].from = "BOTTOM";
    t[1].to = "TOP";
    t[0].from_period = 0;
    t[0].to_period = 1;
    t[1].from_period = 1;
    t[1].to_period = 2;
    t[0].t_from_s = 47.0;
    t[0].t_to_s = 150.0;
    t[1].t_from_s = 150.0;
    t[1].t_to_s = 252.0;
    for (auto& x : t) x.readings_from = x.readings_to = 4;
    t[0].orientation_offset_rad = 1.0;
    t[1].orientation_offset_rad = -1.0;
    s.cov.block(2 * k, 2 * k, 2, 2) =
        TransferCovarianceRad2(noise, 0.0, 70.0, t);
    s.transfers.insert(s.transfers.end(), t.begin(), t.end());
  }
  return s;
}

void AddErrors(const ShaftTransfers& base, std::mt19937_64* rng,
               std::vector<TransferResult>* t) {
  std::normal_distribution<double> n01;
  Eigen::LLT<Eigen::MatrixXd> llt(base.cov);
  Eigen::VectorXd z(base.cov.rows());
  for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = n01(*rng);
  const Eigen::VectorXd e = llt.matrixL() * z;
  *t = base.transfers;
  for (std::size_t k = 0; k < t->size(); ++k)
    (*t)[k].orientation_offset_rad += e(static_cast<Eigen::Index>(k));
}

TEST(TransferTests, BlunderOfFifteenMgonFlaggedIn95PercentOfRuns) {
  // Issue 11: a 15 mgon blunder in one transfer of a 10-set campaign is
  // flagged in >= 95 % of the runs; clean runs flag at most alpha_fw.
  const ShaftTransfers s = MakeShaft(10);
  std::mt19937_64 rng(11);
  const int runs = 400;
  int detected = 0, clean_flags = 0;
  for (int i = 0; i < runs; ++i) {
    std::vector<TransferResult> t;
    AddErrors(s, &rng, &t);
    const auto clean = TestTransfers(s.stations, t, s.cov, 10);
    clean_flags += !clean.removal_order.empty();
    const std::size_t bad = static_cast<std::size_t>(i % 20);
    t[bad].orientation_offset_rad += MgonToRad(15.0);
    const auto r = TestTransfers(s.stations, t, s.cov, 10);
    detected += r.flagged[bad] && !r.stopped;
    EXPECT_TRUE(r.tested[bad] || r.flagged[bad]);
  }
  std::printf("15 mgon blunder in one of 20 transfers: flagged in %d of %d "
              "runs; clean runs with a flag: %d\n",
              detected, runs, clean_flags);
  EXPECT_GE(detected, 0.95 * runs) << detected << " of " << runs;
  // Transfers only (the loops are not tested here): expected rate
  // 1 - (1 - alpha)^20 = 3.4 %, 99 % interval +- 2.4 % at 400 runs.
  const auto ref = TestTransfers(s.stations, s.transfers, s.cov, 10);
  const double p = 1.0 - std::pow(1.0 - ref.alpha_test, 20);
  EXPECT_NEAR(static_cast<double>(clean_flags) / runs, p,
              2.58 * std::sqrt(p * (1 - p) / runs) + 0.005);
}

TEST(TransferTests, SingleTransferStationIsUntestable) {
  ShaftTransfers s = MakeShaft(1);
  s.transfers.resize(1);
  s.cov = s.cov.topLeftCorner(1, 1).eval();
  s.transfers[0].orientation_offset_rad += MgonToRad(50.0);
  const auto r = TestTransfers(s.stations, s.transfers, s.cov, 0);
  EXPECT_FALSE(r.tested[0]);
  EXPECT_FALSE(r.flagged[0]);
}

TEST(TransferNoise, CompletedSigmaAddsDriftAndScale) {
  std::vector<TransferResult> t(1);
  t[0].t_from_s = 60.0;
  t[0].t_to_s = 160.0;
  t[0].heading_change_rad = 2.0 * M_PI;  // one turn
  t[0].from = "TS";
  t[0].to = "TS2";
  t[0].from_period = 0;
  t[0].to_period = 1;
  t[0].readings_from = t[0].readings_to = 6;
  TransferNoise white;
  white.arw_deg_per_h_per_sqrt_hz = 0.55;
  white.ac_sigma_rad = MgonToRad(0.5);
  TransferNoise full = white;
  full.gyro_scale_ppm = 50.0;
  full.bias_instability_deg_per_h = 0.025;
  full.bias_correlation_time_s = 1000.0;
  const double v0 = TransferCovarianceRad2(white, 0.0, 120.0, t)(0, 0);
  const double v1 = TransferCovarianceRad2(full, 0.0, 120.0, t)(0, 0);
  // Scale: (50e-6 * 2 pi)^2; drift: the variance of int_60^160 x dt - 100
  // mean_[0,120] x for the Gauss-Markov x (estimator/euler/transfer.h),
  // here by a midpoint quadrature of its covariance.
  const double s = 50e-6 * 2.0 * M_PI;
  const double sgm = DegToRad(0.025 / 3600.0) * 0.664 / 0.6166;
  const auto quad = [](double a, double b, double c, double d) {
    const int n = 300;
    const double ha = (b - a) / n, hc = (d - c) / n;
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        sum += std::exp(
            -std::abs((a + (i + 0.5) * ha) - (c + (j + 0.5) * hc)) / 1000.0);
    return sum * ha * hc;
  };
  const double drift =
      sgm * sgm *
      (quad(60, 160, 60, 160) - 2.0 * 100.0 / 120.0 * quad(60, 160, 0, 120) +
       100.0 * 100.0 / (120.0 * 120.0) * quad(0, 120, 0, 120));
  EXPECT_NEAR(v1 - v0, s * s + drift, 1e-4 * (s * s + drift));
  EXPECT_GT(drift, 0.0);
  // Same as the old white-only sigma without the extra terms.
  EXPECT_NEAR(std::sqrt(v0),
              TransferSigmaRad(0.55, 60.0, 160.0, 0.0, 120.0, MgonToRad(0.5),
                               6, 6),
              1e-12);
}

// -------------------------------------------- the simulator as oracle

CampaignData SimulateScenario(const std::string& name, int sets,
                              std::uint64_t seed, double arw_true) {
  Scenario sc = test::ExampleScenario(name);
  const double arw_campaign = sc.imu.model.arw_deg_per_h_per_sqrt_hz;
  if (arw_true > 0.0) sc.imu.model.arw_deg_per_h_per_sqrt_hz = arw_true;
  SimulationResult r = test::SimulateInMemory(sc, sets, seed);
  CampaignData c = test::SimulationToCampaign(sc, &r);
  c.imu.arw_deg_per_h_per_sqrt_hz = arw_campaign;
  return c;
}

CampaignData SimulateShaft(int sets, std::uint64_t seed, double arw_true) {
  return SimulateScenario("vertical_shaft.yaml", sets, seed, arw_true);
}

ProcessResult Batch(const CampaignData& c) {
  const batch::BatchResult br = batch::RunBatch(c, batch::BatchOptions());
  ProcessResult p = batch::BatchToProcessResult(c, br);
  return p;
}

bool HasFinding(const ProcessResult& p, FindingSeverity sev,
                const std::string& check_prefix, std::string* text = nullptr) {
  for (const Finding& f : p.AllFindings()) {
    if (f.severity == sev && f.check.rfind(check_prefix, 0) == 0) {
      if (text) *text = "[" + f.set + " " + f.station + "] " + f.message;
      return true;
    }
  }
  return false;
}

TEST(ModelTestsOracle, CleanShaftPassesEulerAndBatch) {
  const CampaignData c = SimulateShaft(3, 5, 0.55);
  ProcessOptions po;
  po.method = Method::kEuler3d;
  const ProcessResult e = ProcessCampaignData(c, po);
  EXPECT_FALSE(e.ModelRejected());
  for (const auto& t : e.transfers) EXPECT_TRUE(t.w_tested);
  const ProcessResult b = Batch(c);
  EXPECT_FALSE(b.ModelRejected());
  EXPECT_EQ(b.sigma_scale, 1.0);
  EXPECT_FALSE(b.sigma_rescaled_per_group);
  EXPECT_FALSE(HasFinding(b, FindingSeverity::kWarning, "group_rescaled"));
  for (const StationResult& st : b.stations) EXPECT_EQ(st.sigma_rescaled_rad, 0.0);
}

// The 1-D Euler model (z gyro only, level platform) tested against the 3-D
// integration of the same samples: rejected on the tilted turning table
// (the paper's 1-D loss: several gon there), quiet on the level shaft and
// the level table.
TEST(ModelTestsOracle, Euler1dRejectedOnTheTiltedTableOnly) {
  ProcessOptions po;
  po.method = Method::kEuler1d;
  std::string text;
  const ProcessResult tilted = ProcessCampaignData(
      SimulateScenario("turning_table_tilted.yaml", 1, 7, 0.0), po);
  EXPECT_TRUE(tilted.ModelRejected());
  EXPECT_TRUE(HasFinding(tilted, FindingSeverity::kModelRejected,
                         "euler1d_model", &text));
  EXPECT_NE(text.find("use --method euler3d or batch"), std::string::npos)
      << text;
  for (const char* level : {"turning_table_level.yaml", "vertical_shaft.yaml"}) {
    const ProcessResult p =
        ProcessCampaignData(SimulateScenario(level, 2, 7, 0.0), po);
    EXPECT_FALSE(HasFinding(p, FindingSeverity::kModelRejected,
                            "euler1d_model", &text))
        << level << ": " << text;
    EXPECT_FALSE(HasFinding(p, FindingSeverity::kWarning, "euler1d_model",
                            &text))
        << level << ": " << text;
  }
}

TEST(ModelTestsOracle, HzVInDegreesRejected) {
  CampaignData c = SimulateShaft(3, 6, 0.55);
  // The TPS file written in degrees, read as gon: face I Hz 0.9 hz,
  // V 0.9 v; face II (Hz + 200, 400 - V in gon) reads V = 270 > 200 and is
  // reduced as face II: Hz 0.9 (hz + 200) - 200, V 400 - 0.9 (400 - v).
  for (auto& s : c.sets)
    for (auto& a : s.ac) {
      if (a.face == 2) {
        a.hz_rad = WrapRad0To2Pi(0.9 * (a.hz_rad + M_PI) - M_PI);
        a.v_rad = 2.0 * M_PI - 0.9 * (2.0 * M_PI - a.v_rad);
      } else {
        a.hz_rad *= 0.9;
        a.v_rad *= 0.9;
      }
    }
  const ProcessResult b = Batch(c);
  std::string text;
  EXPECT_TRUE(b.ModelRejected());
  EXPECT_TRUE(HasFinding(b, FindingSeverity::kModelRejected, "", &text));
  EXPECT_NE(text.find("units"), std::string::npos) << text;
  EXPECT_NE(text.find("set"), std::string::npos) << text;
}

TEST(ModelTestsOracle, GyroInRadPerSUnderDegHeaderRejected) {
  CampaignData c = SimulateShaft(3, 7, 0.55);
  for (auto& s : c.sets)
    for (auto& x : s.samples) x.omega_ib_c_rad_s /= 57.2958;
  const ProcessResult b = Batch(c);
  std::string text;
  EXPECT_TRUE(b.ModelRejected());
  EXPECT_TRUE(HasFinding(b, FindingSeverity::kModelRejected, "", &text));
  EXPECT_NE(text.find("station"), std::string::npos) << text;
  ProcessOptions po;
  po.method = Method::kEuler3d;
  EXPECT_TRUE(ProcessCampaignData(c, po).ModelRejected());
}

TEST(ModelTestsOracle, FaceTwoNotReducedRejectedByEuler) {
  CampaignData c = SimulateShaft(3, 8, 0.55);
  int changed = 0;
  for (auto& s : c.sets)
    for (auto& a : s.ac)
      if (a.face == 2) {
        a.hz_rad = WrapRad0To2Pi(a.hz_rad + M_PI);
        ++changed;
      }
  ASSERT_GT(changed, 0);
  for (Method m : {Method::kEuler1d, Method::kEuler3d}) {
    ProcessOptions po;
    po.method = m;
    const ProcessResult e = ProcessCampaignData(c, po);
    std::string text;
    EXPECT_TRUE(e.ModelRejected()) << MethodName(m);
    EXPECT_TRUE(HasFinding(e, FindingSeverity::kModelRejected, "", &text));
    EXPECT_NE(text.find("face reduction"), std::string::npos) << text;
  }
}

// The batch on the same mistake (3 sets in memory, no plausibility check
// before it): results with exit 3 naming the set, the station and the
// likely cause (face reduction), never an exception (exit 1).
TEST(ModelTestsOracle, FaceTwoNotReducedRejectedByBatch) {
  CampaignData c = SimulateShaft(3, 8, 0.55);
  for (auto& s : c.sets)
    for (auto& a : s.ac)
      if (a.face == 2) a.hz_rad = WrapRad0To2Pi(a.hz_rad + M_PI);
  ProcessResult b;
  ASSERT_NO_THROW(b = Batch(c));
  std::string text;
  EXPECT_TRUE(b.ModelRejected());
  ASSERT_TRUE(HasFinding(b, FindingSeverity::kModelRejected, "", &text));
  EXPECT_NE(text.find("face reduction"), std::string::npos) << text;
  EXPECT_NE(text.find("[set0"), std::string::npos) << text;
  EXPECT_NE(text.find(" TOP]"), std::string::npos) << text;
  // The face-I readings that remain give the right answer.
  const double truth_rad = GonToRad(112.87654);
  for (const StationResult& st : b.stations) {
    if (st.name != "BOTTOM") continue;
    EXPECT_LT(std::abs(WrapRadSymmetric(st.orientation_rad - truth_rad)),
              4.0 * st.sigma_rad);
  }
}

// Batch errors in user terms (problem.cc DescribeBlock): an occupation of
// two readings, one of them 200 gon off (a face-II reading not reduced; one
// deviating reading is left to data snooping). Either the adjustment cannot
// determine the rest's attitude, and the error names the set, the rest
// with its time span and the likely cause, never the internal parameter
// ('attitude_set02#2'); or it ends in a model rejection naming the set.
TEST(BatchErrors, ContradictingRestNamedInUserTerms) {
  CampaignData c = SimulateShaft(2, 12, 0.55);
  std::vector<AcObservation>& ac = c.sets[1].ac;
  int kept = 0;
  for (std::size_t k = 0; k < ac.size();) {
    if (ac[k].station == "BOTTOM" && ++kept > 2) {
      ac.erase(ac.begin() + static_cast<std::ptrdiff_t>(k));
      continue;
    }
    if (ac[k].station == "BOTTOM" && kept == 2)
      ac[k].hz_rad = WrapRad0To2Pi(ac[k].hz_rad + M_PI);
    ++k;
  }
  try {
    const ProcessResult b = Batch(c);
    std::string text;
    EXPECT_TRUE(b.ModelRejected());
    ASSERT_TRUE(HasFinding(b, FindingSeverity::kModelRejected, "", &text));
    EXPECT_NE(text.find("set02"), std::string::npos) << text;
    std::printf("model rejected: %s\n", text.c_str());
  } catch (const InputError& e) {
    const std::string m = e.what();
    std::printf("error: %s\n", m.c_str());
    EXPECT_NE(m.find("of set set02 in rest 2, t = "), std::string::npos) << m;
    EXPECT_NE(m.find("reading(s) of BOTTOM"), std::string::npos) << m;
    EXPECT_NE(m.find("Likely cause: "), std::string::npos) << m;
    EXPECT_NE(m.find("face-II readings not reduced"), std::string::npos) << m;
    EXPECT_EQ(m.find("attitude_set"), std::string::npos) << m;
  }
}

TEST(ModelTestsOracle, ArwMismatchWarnsAndRescales) {
  // Simulated ARW 0.65, the campaign says 0.55: a warning, sigmas rescaled
  // by s0 > 1, not rejected.
  const CampaignData c = SimulateShaft(3, 9, 0.65);
  const ProcessResult b = Batch(c);
  EXPECT_FALSE(b.ModelRejected());
  EXPECT_TRUE(HasFinding(b, FindingSeverity::kWarning, "group_imu_set"));
  EXPECT_GT(b.sigma_scale, 1.05);
  EXPECT_LT(b.sigma_scale, 1.3);
}

// The AC readings of one station noisier than sigma_AC (variance factor
// about 2.7), everything else clean: that group's sigma is rescaled on its
// own (a warning naming the station, model_tests.h), the global s0 is not
// applied, and the stations' and transfers' sigmas grow where the station's
// readings feed them.
TEST(ModelTestsOracle, OneNoisyStationRescaledAlone) {
  CampaignData c = SimulateShaft(4, 31, 0.55);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> extra(0.0, std::sqrt(1.7) * c.ac_sigma_rad);
  for (auto& s : c.sets)
    for (auto& a : s.ac)
      if (a.station == "TOP") a.hz_rad = WrapRad0To2Pi(a.hz_rad + extra(rng));
  const batch::BatchResult br = batch::RunBatch(c, batch::BatchOptions());
  const ProcessResult b = batch::BatchToProcessResult(c, br);
  std::string text;
  EXPECT_FALSE(b.ModelRejected());
  ASSERT_TRUE(HasFinding(b, FindingSeverity::kWarning, "group_rescaled", &text));
  EXPECT_NE(text.find("TOP"), std::string::npos) << text;
  EXPECT_FALSE(HasFinding(b, FindingSeverity::kWarning, "sigma_rescaled"));
  EXPECT_EQ(b.sigma_scale, 1.0);
  EXPECT_TRUE(b.sigma_rescaled_per_group);
  const auto& g = br.group_tests.groups;
  double s2_top = 0.0;
  for (const auto& x : g)
    if (x.kind == ResidualGroupKind::kAcStation && x.station == "TOP")
      s2_top = x.variance_factor;
  ASSERT_GT(s2_top, 1.0);
  // BOTTOM's orientation rests on TOP's readings too: its sigma grows, but
  // by less than s_TOP (its own readings and the gyro keep their sigma).
  for (const StationResult& st : b.stations) {
    if (st.name != "BOTTOM") continue;
    EXPECT_GT(st.sigma_rescaled_rad, st.sigma_rad * 1.001);
    EXPECT_LT(st.sigma_rescaled_rad, st.sigma_rad * std::sqrt(s2_top));
  }
  ASSERT_FALSE(b.transfers.empty());
  for (const TransferResult& t : b.transfers) {
    EXPECT_GT(t.sigma_rescaled_rad, t.sigma_rad * 1.001) << t.from << t.to;
    EXPECT_LT(t.sigma_rescaled_rad, t.sigma_rad * std::sqrt(s2_top));
  }
}

// Q' = Q + (s^2 - 1) sum q_k q_k^T is the sandwich Q (N + (s^2 - 1) N_g) Q:
// checked on a small dense problem against the explicit product.
TEST(GroupTests, PerGroupCovarianceIsTheSandwich) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  Eigen::MatrixXd A(9, 3);
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 3; ++j) A(i, j) = n01(rng);
  const Eigen::MatrixXd Q = (A.transpose() * A).inverse();
  const double s2 = 2.5;  // rows 0..3 are the group
  Eigen::MatrixXd sum = Q;
  for (int k = 0; k < 4; ++k) {
    const Eigen::VectorXd q = Q * A.row(k).transpose();
    sum += (s2 - 1.0) * q * q.transpose();
  }
  Eigen::VectorXd w = Eigen::VectorXd::Ones(9);
  w.head(4).setConstant(s2);
  const Eigen::MatrixXd sandwich =
      Q * A.transpose() * w.asDiagonal() * A * Q;
  EXPECT_LT((sum - sandwich).norm(), 1e-12 * sandwich.norm());
}

// ------------------------------------------------ ensembles (label long)

int EnsembleRuns(int default_runs) {
  const char* e = std::getenv("AZT_MODEL_TEST_RUNS");
  return e != nullptr && std::atoi(e) > 0 ? std::atoi(e) : default_runs;
}

// Clean campaigns: no run is rejected (the model rejections need a
// systematic error; their false-alarm rate is far below 1 / runs), and the
// share of runs whose status is "ok" is 1 - alpha_fw = 95 % for the batch
// (its group tests) within the binomial 99 % interval. AZT_MODEL_TEST_RUNS
// sets the number of runs (the figures of docs/model-tests.md).
TEST(ModelTestsLong, CleanShaftRatesMatchFamilyAlpha) {
  const int runs = EnsembleRuns(6);
  int rejected_batch = 0, warned_batch = 0, rejected_euler = 0,
      warned_euler = 0;
  for (int i = 0; i < runs; ++i) {
    const CampaignData c = SimulateShaft(3, 1000 + i, 0.55);
    const ProcessResult b = Batch(c);
    rejected_batch += b.ModelRejected();
    warned_batch += !b.ModelRejected() &&
                    HasFinding(b, FindingSeverity::kWarning, "");
    ProcessOptions po;
    po.method = Method::kEuler3d;
    const ProcessResult e = ProcessCampaignData(c, po);
    rejected_euler += e.ModelRejected();
    warned_euler += !e.ModelRejected() &&
                    HasFinding(e, FindingSeverity::kWarning, "");
  }
  const double p = 0.05;
  const double half = 2.58 * std::sqrt(p * (1 - p) / runs);
  std::printf("clean shaft, %d runs of 3 sets: batch rejected %d, warnings "
              "%d; euler3d rejected %d, warnings %d (expected warnings "
              "<= %.1f %% +- %.1f %%)\n",
              runs, rejected_batch, warned_batch, rejected_euler, warned_euler,
              100 * p, 100 * half);
  EXPECT_EQ(rejected_batch, 0);
  EXPECT_EQ(rejected_euler, 0);
  EXPECT_LE(static_cast<double>(warned_batch) / runs, p + half + 1.0 / runs);
  EXPECT_LE(static_cast<double>(warned_euler) / runs, p + half + 1.0 / runs);
}

// Wilson score interval of a binomial share k / n at z (2.576: 99 %).
std::pair<double, double> Wilson(int k, int n, double z = 2.576) {
  const double p = static_cast<double>(k) / n, z2 = z * z;
  const double mid = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half =
      z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / (1.0 + z2 / n);
  return {mid - half, mid + half};
}

// Clean campaigns (3 sets) of the shaft and of both turning tables with
// euler1d, euler3d and batch: the share of runs that exit 0 (not rejected)
// and of runs with status "ok" (no warning), against the family-wise alpha
// of the method's tests (5 %: status ok in 95 % of the runs; exit 3 needs
// a systematic error, far rarer). AZT_MODEL_TEST_RUNS = N runs the shaft
// N times and each table N / 2 times (the figures of docs/model-tests.md);
// CI runs 4 and 2. euler1d on the tilted table is the paper's known model
// error (1D loss, section 3.3.2): it must not exit 0 unflagged either way,
// so its counts are printed and not held to alpha.
TEST(ModelTestsLong, CleanRatesAllMethodsAndTables) {
  const int shaft_runs = EnsembleRuns(4);
  struct Case {
    const char* scenario;
    int runs;
  };
  const Case cases[] = {{"vertical_shaft.yaml", shaft_runs},
                        {"turning_table_level.yaml", std::max(2, shaft_runs / 2)},
                        {"turning_table_tilted.yaml", std::max(2, shaft_runs / 2)}};
  for (const Case& cs : cases) {
    for (Method m : {Method::kEuler1d, Method::kEuler3d, Method::kBatch}) {
      int rejected = 0, warned = 0;
      std::string first_reason;
      for (int i = 0; i < cs.runs; ++i) {
        const CampaignData c =
            SimulateScenario(cs.scenario, 3, 5000 + i, -1.0);
        ProcessResult r;
        if (m == Method::kBatch) {
          r = Batch(c);
        } else {
          ProcessOptions po;
          po.method = m;
          r = ProcessCampaignData(c, po);
        }
        std::string text;
        if (r.ModelRejected()) {
          ++rejected;
          if (first_reason.empty() &&
              HasFinding(r, FindingSeverity::kModelRejected, "", &text))
            first_reason = text;
        } else if (HasFinding(r, FindingSeverity::kWarning, "")) {
          ++warned;
        }
      }
      const int ok = cs.runs - rejected - warned;
      const auto exit0 = Wilson(cs.runs - rejected, cs.runs);
      const auto okw = Wilson(ok, cs.runs);
      std::printf("%s %s: %d runs, exit 0 in %d (99 %% %.3f-%.3f), status ok "
                  "in %d (99 %% %.3f-%.3f; 1 - alpha_fw = 0.95), warnings %d, "
                  "rejected %d %s\n",
                  cs.scenario, MethodName(m), cs.runs, cs.runs - rejected,
                  exit0.first, exit0.second, ok, okw.first, okw.second, warned,
                  rejected, first_reason.c_str());
      if (m == Method::kEuler1d &&
          std::string(cs.scenario) == "turning_table_tilted.yaml")
        continue;
      EXPECT_EQ(rejected, 0) << cs.scenario << " " << MethodName(m) << ": "
                             << first_reason;
      // Warnings at most alpha_fw: 0.95 not below the interval of "ok".
      EXPECT_GE(okw.second, 0.95) << cs.scenario << " " << MethodName(m);
    }
  }
}

// ARW 0.65 simulated, 0.55 in the campaign: every run warns, rescales by
// about 0.65 / 0.55 = 1.18 (the gyro dominates s0), exits 0.
TEST(ModelTestsLong, ArwMismatchEnsemble) {
  const int runs = EnsembleRuns(3);
  int warned = 0, rejected = 0;
  double scale_sum = 0.0;
  for (int i = 0; i < runs; ++i) {
    const CampaignData c = SimulateShaft(3, 2000 + i, 0.65);
    const ProcessResult b = Batch(c);
    rejected += b.ModelRejected();
    warned += HasFinding(b, FindingSeverity::kWarning, "sigma_rescaled");
    scale_sum += b.sigma_scale;
  }
  std::printf("ARW 0.65 vs 0.55, %d runs: warned %d, rejected %d, mean "
              "sigma scale %.3f\n",
              runs, warned, rejected, scale_sum / runs);
  EXPECT_EQ(rejected, 0);
  EXPECT_EQ(warned, runs);
}

}  // namespace
}  // namespace azt
