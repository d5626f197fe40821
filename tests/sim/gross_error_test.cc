// Gross errors in the TPS readings (issue 5, "must show"): the scenario key
// gross_errors and the random one of `azt simulate --gross_error_mgon`, and
// the Monte Carlo of Baarda's iterative data snooping on the 10-set
// vertical shaft through the files `azt simulate` writes:
//   * a 15 mgon error in one reading is flagged and removed in >= 95 % of
//     the runs;
//   * without a gross error, the share of runs with a false alarm agrees
//     with 1 - (1 - alpha0)^n for n w-tests per run (alpha0 = 0.1 %).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <set>
#include <string>

#include "estimator/batch/problem.h"
#include "io/errors.h"
#include "models/angle.h"
#include "sim/monte_carlo.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "tests/test_util.h"

namespace azt {
namespace {

std::string ShaftPath() {
  return std::string(AZT_SOURCE_DIR) +
         "/examples/scenarios/vertical_shaft.yaml";
}

// The vertical shaft at 25 Hz: the readings do not depend on the IMU rate,
// and the simulations of these tests run 10 x faster.
std::string ShaftText() {
  std::ifstream in(ShaftPath());
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const std::string rate = "rate_hz: 250\n";
  const std::size_t at = text.find(rate);
  if (at != std::string::npos) text.replace(at, rate.size(), "rate_hz: 25\n");
  return text;
}

// The Hz difference of two readings, mgon (wrapped).
double HzDiffMgon(const TpsReading& a, const TpsReading& b) {
  return RadToMgon(AngleDifferenceRad(a.hz_rad, b.hz_rad));
}

// Round trip of mgon through radians: exact to ~1e-12 mgon.
constexpr double kAngleRoundTripMgon = 1e-9;

TEST(GrossErrorScenario, ParsesTheKey) {
  const Scenario s = ParseScenario(
      ShaftText() +
          "gross_errors:\n"
          "  - {set: 4, station: BOTTOM, reading: 2, hz_mgon: 15}\n"
          "  - {set: 1, station: TOP, reading: 8, hz_mgon: -3.5}\n",
      "gross.yaml");
  ASSERT_EQ(s.gross_errors.size(), 2u);
  EXPECT_EQ(s.gross_errors[0].set, 4);
  EXPECT_EQ(s.gross_errors[0].station, "BOTTOM");
  EXPECT_EQ(s.gross_errors[0].reading, 2);
  EXPECT_NEAR(RadToMgon(s.gross_errors[0].hz_rad), 15.0, kAngleRoundTripMgon);
  EXPECT_NEAR(RadToMgon(s.gross_errors[1].hz_rad), -3.5, kAngleRoundTripMgon);
  EXPECT_GT(s.gross_errors[1].line, s.gross_errors[0].line);
}

TEST(GrossErrorScenario, BadEntriesNameFileLineAndWhat) {
  struct Case {
    std::string entry, what;
  };
  const Case cases[] = {
      {"{set: 11, station: BOTTOM, reading: 1, hz_mgon: 15}", "gross_errors[0].set: a value in [1, 10] expected, got 11"},
      {"{set: 1, station: NOWHERE, reading: 1, hz_mgon: 15}",
       "not a station with readings"},
      // TOP reads in two periods of 4: readings 1..8.
      {"{set: 1, station: TOP, reading: 9, hz_mgon: 15}", "from 1 to 8"},
      {"{set: 1, station: TOP, reading: 1}", "missing required key 'hz_mgon' in gross_errors[0]"},
      {"{set: 1, station: TOP, reading: 1, hz_mgon: 1, face: 2}",
       "unknown key 'face'"},
      {"{set: 1, station: TOP, reading: 1.5, hz_mgon: 1}", "gross_errors[0].reading: a whole number expected, got 1.5"},
  };
  const std::string text = ShaftText();
  // The entry sits on the line after 'gross_errors:'.
  const int line =
      static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 2;
  for (const Case& c : cases) {
    try {
      ParseScenario(text + "gross_errors:\n  - " + c.entry + "\n",
                    "gross.yaml");
      ADD_FAILURE() << "accepted " << c.entry;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "gross.yaml");
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos)
          << e.what();
    }
  }
}

// The chosen reading (and only it) differs by the gross error from the same
// simulation without it; truth.json records it.
TEST(GrossErrorSimulation, ScenarioErrorChangesExactlyThatReading) {
  const std::string extra =
      "gross_errors:\n  - {set: 2, station: BOTTOM, reading: 2, hz_mgon: 15}\n";
  SimulationOptions o;
  o.write_files = false;
  o.sets = 2;
  const SimulationResult clean =
      Simulate(ParseScenario(ShaftText(), "shaft.yaml"), o);
  const SimulationResult gross =
      Simulate(ParseScenario(ShaftText() + extra, "shaft.yaml"), o);
  ASSERT_EQ(gross.gross_errors.size(), 1u);
  const InjectedGrossError& g = gross.gross_errors[0];
  EXPECT_EQ(g.set, 2);
  EXPECT_EQ(g.set_name, "set02");
  EXPECT_EQ(g.station, "BOTTOM");
  EXPECT_EQ(g.reading, 2);
  int changed = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    int bottom = 0;
    ASSERT_EQ(clean.sets[i].readings.size(), gross.sets[i].readings.size());
    for (std::size_t k = 0; k < clean.sets[i].readings.size(); ++k) {
      const TpsReading& a = clean.sets[i].readings[k];
      const TpsReading& b = gross.sets[i].readings[k];
      const bool target = i == 1 && a.station == "BOTTOM" && ++bottom == 2;
      if (target) {
        EXPECT_NEAR(HzDiffMgon(b, a), 15.0, kAngleRoundTripMgon);
        EXPECT_DOUBLE_EQ(g.time_s, b.time_s);
        ++changed;
      } else {
        EXPECT_EQ(a.hz_rad, b.hz_rad) << "set " << i << " reading " << k;
      }
    }
  }
  EXPECT_EQ(changed, 1);
  const nlohmann::json j = nlohmann::json::parse(gross.truth_json);
  ASSERT_EQ(j["gross_errors"].size(), 1u);
  EXPECT_EQ(j["gross_errors"][0]["set"], 2);
  EXPECT_EQ(j["gross_errors"][0]["station"], "BOTTOM");
  EXPECT_EQ(j["gross_errors"][0]["reading"], 2);
  EXPECT_NEAR(j["gross_errors"][0]["hz_mgon"].get<double>(), 15.0, 1e-9);
  EXPECT_TRUE(nlohmann::json::parse(clean.truth_json)["gross_errors"].empty());
}

// The random gross error: reproducible from the seed, one reading, the rest
// of the data (IMU and other readings) unchanged; different seeds pick
// different readings.
TEST(GrossErrorSimulation, RandomErrorIsOneReadingDrawnFromTheSeed) {
  const Scenario s = ParseScenario(ShaftText(), "shaft.yaml");
  SimulationOptions o;
  o.write_files = false;
  o.sets = 3;
  o.seed = 5;
  const SimulationResult clean = Simulate(s, o);
  o.random_gross_error_rad = MgonToRad(-15.0);
  const SimulationResult a = Simulate(s, o);
  const SimulationResult b = Simulate(s, o);
  ASSERT_EQ(a.gross_errors.size(), 1u);
  EXPECT_EQ(a.truth_json, b.truth_json);
  int changed = 0;
  for (std::size_t i = 0; i < clean.sets.size(); ++i) {
    for (std::size_t k = 0; k < clean.sets[i].readings.size(); ++k) {
      const double d =
          HzDiffMgon(a.sets[i].readings[k], clean.sets[i].readings[k]);
      if (d != 0.0) {
        ++changed;
        EXPECT_NEAR(d, -15.0, kAngleRoundTripMgon);
        EXPECT_EQ(static_cast<int>(i) + 1, a.gross_errors[0].set);
        EXPECT_EQ(a.sets[i].readings[k].time_s, a.gross_errors[0].time_s);
        EXPECT_EQ(a.sets[i].readings[k].station, a.gross_errors[0].station);
      }
    }
  }
  EXPECT_EQ(changed, 1);
  // 20 seeds over 3 sets x 12 readings: more than one distinct pick.
  std::set<std::pair<int, double>> picks;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    o.seed = seed;
    const SimulationResult r = Simulate(s, o);
    picks.insert({r.gross_errors[0].set,
                  r.gross_errors[0].time_s - r.sets[0].time_origin_s});
  }
  EXPECT_GT(picks.size(), 5u);
}

TEST(GrossErrorSimulation, ScenarioSetBeyondSimulatedSetsIsAnInputError) {
  const Scenario s = ParseScenario(
      ShaftText() +
          "gross_errors:\n  - {set: 5, station: TOP, reading: 1, hz_mgon: 1}\n",
      "shaft.yaml");
  SimulationOptions o;
  o.write_files = false;
  o.sets = 2;
  EXPECT_THROW(Simulate(s, o), InputError);
}

// ---------------------------------------------------------------------------
// Monte Carlo (label long).

// P(X <= k) for X ~ Binomial(n, p).
double BinomialCdf(int k, int n, double p) {
  double sum = 0.0;
  for (int i = 0; i <= k; ++i) {
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) -
                    std::lgamma(n - i + 1.0) + i * std::log(p) +
                    (n - i) * std::log1p(-p));
  }
  return std::min(1.0, sum);
}

// Clopper-Pearson interval of a binomial proportion k / n at confidence
// 1 - a, by bisection on the binomial CDF.
std::pair<double, double> ClopperPearson(int k, int n, double a) {
  auto solve = [&](auto f) {  // f increasing in p, root in (0, 1)
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 100; ++i) {
      const double mid = 0.5 * (lo + hi);
      (f(mid) < 0.0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  // Lower: P(X >= k; p) = a/2; upper: P(X <= k; p) = a/2.
  const double lower =
      k == 0 ? 0.0
             : solve([&](double p) {
                 return (1.0 - BinomialCdf(k - 1, n, p)) - 0.5 * a;
               });
  const double upper =
      k == n ? 1.0 : solve([&](double p) {
        return 0.5 * a - BinomialCdf(k, n, p);
      });
  return {lower, upper};
}

MonteCarloResult ShaftMonteCarlo(int runs, std::uint64_t seed,
                                 std::optional<double> gross_mgon) {
  MonteCarloOptions o;
  o.runs = runs;
  o.threads = 2;
  o.seed = seed;
  o.methods = {Method::kBatch};
  o.work_dir = test::TempDir();
  if (gross_mgon) o.gross_error_rad = MgonToRad(*gross_mgon);
  return RunMonteCarlo(LoadScenario(ShaftPath()), o);
}

// 25 runs in CI (AZT_MC_RUNS=100 for the figures of the README, measured
// once: detected 100/100, false alarms 11/100 against 11.3 % predicted).
constexpr int kCiRuns = 25;

TEST(GrossErrorMonteCarlo, FifteenMgonIsFlaggedAndRemoved) {
  const int kRuns = test::MonteCarloRuns(kCiRuns);
  const MonteCarloResult r = ShaftMonteCarlo(kRuns, 1000, 15.0);
  ASSERT_EQ(r.methods.size(), 1u);
  const MethodStats& m = r.methods[0];
  EXPECT_EQ(m.failed_sets, 0) << (m.failures.empty() ? "" : m.failures[0]);
  ASSERT_EQ(m.runs_with_gross_error, kRuns);
  double mdb_max = 0.0;
  for (const SnoopingRun& s : m.snooping) {
    mdb_max = std::max(mdb_max, s.mdb_max_mgon);
  }
  std::printf(
      "15 mgon gross error: removed in %d of %d runs; %d runs with a "
      "further (false) removal; %.0f w-tests per run; MDB mean %.2f, "
      "max %.2f mgon\n",
      m.runs_gross_error_removed, m.runs_with_gross_error,
      m.runs_with_false_alarm, m.mean_w_tests, m.mean_mdb_mgon, mdb_max);
  RecordProperty("detected", m.runs_gross_error_removed);
  RecordProperty("mean_mdb_mgon", std::to_string(m.mean_mdb_mgon));
  // Must show: >= 95 % of the runs.
  EXPECT_GE(m.runs_gross_error_removed, (95 * kRuns + 99) / 100);
  // The MDB (power 80 %) is far below 15 mgon: 95 % power needs only
  // (3.29 + 1.645) / 4.13 = 1.2 MDB.
  EXPECT_LT(1.2 * mdb_max, 15.0);
}

TEST(GrossErrorMonteCarlo, FalseAlarmsAtTheRateAlphaPredicts) {
  const int kRuns = test::MonteCarloRuns(kCiRuns);
  const MonteCarloResult r = ShaftMonteCarlo(kRuns, 2000, std::nullopt);
  ASSERT_EQ(r.methods.size(), 1u);
  const MethodStats& m = r.methods[0];
  EXPECT_EQ(m.failed_sets, 0) << (m.failures.empty() ? "" : m.failures[0]);
  ASSERT_EQ(static_cast<int>(m.snooping.size()), kRuns);
  EXPECT_EQ(m.runs_with_gross_error, 0);
  const double alpha0 = batch::BatchOptions().alpha0_snooping;
  double predicted = 0.0;
  for (const SnoopingRun& s : m.snooping) {
    predicted += (1.0 - std::pow(1.0 - alpha0, s.w_tests)) / kRuns;
  }
  // 99 % Clopper-Pearson interval of the observed rate must contain the
  // prediction (a 1 % chance of failing a correct method).
  constexpr double kConfidenceAlpha = 0.01;
  const auto [lo, hi] =
      ClopperPearson(m.runs_with_false_alarm, kRuns, kConfidenceAlpha);
  std::printf(
      "no gross error: false alarm in %d of %d runs (%.1f %%, 99 %% CI "
      "%.1f-%.1f %%); predicted 1-(1-%.3g)^%.0f = %.1f %%\n",
      m.runs_with_false_alarm, kRuns, 100.0 * m.runs_with_false_alarm / kRuns,
      100.0 * lo, 100.0 * hi, alpha0, m.mean_w_tests, 100.0 * predicted);
  RecordProperty("false_alarm_runs", m.runs_with_false_alarm);
  RecordProperty("predicted_rate", std::to_string(predicted));
  EXPECT_GE(predicted, lo);
  EXPECT_LE(predicted, hi);
}

}  // namespace
}  // namespace azt
