// The simulator as the oracle of the batch adjustment (issue 5, "must
// show"): scenarios of examples/scenarios/ simulated in memory, processed
// by the batch adjustment and by the 1D Euler baseline on the same runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "estimator/batch/problem.h"
#include "estimator/pipeline.h"
#include "estimator/set_data.h"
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

// Campaign data straight from the simulator: the scenario's static
// periods, every reading tied to the period that contains it.
CampaignData ToCampaign(const Scenario& s, SimulationResult* r) {
  CampaignData c;
  c.name = s.name;
  c.site = s.site;
  c.imu = s.imu.model;
  c.ac_sigma_rad = s.ac_sigma_rad > 0.0 ? s.ac_sigma_rad : MgonToRad(0.5);
  c.delta_rad = s.delta_rad;
  c.epsilon_rad = s.epsilon_rad;
  for (const ScenarioStation& st : s.stations) {
    StationPrior p;
    p.name = st.name;
    p.known = st.known;
    p.orientation_rad = st.orientation_rad;
    c.stations.push_back(p);
  }
  for (SimulatedSet& set : r->sets) {
    SetData d;
    d.name = set.name;
    d.rate_hz = s.rate_hz;
    d.samples = std::move(set.samples);
    for (const auto& iv : set.static_intervals_s) {
      StaticPeriod p;
      p.t0_s = iv.first;
      p.t1_s = iv.second;
      p.begin = static_cast<std::size_t>(
          std::ceil((iv.first - set.time_origin_s) * s.rate_hz - 1e-9));
      p.end = static_cast<std::size_t>(std::floor(
                  (iv.second - set.time_origin_s) * s.rate_hz + 1e-9)) +
              1;
      p.end = std::min(p.end, d.samples.size());
      d.static_periods.push_back(p);
    }
    for (const TpsReading& rd : set.readings) {
      AcObservation o;
      o.station = rd.station;
      o.time_s = rd.time_s;
      o.hz_rad = rd.hz_rad;
      o.v_rad = rd.v_rad;
      o.face = rd.face;
      for (std::size_t p = 0; p < d.static_periods.size(); ++p) {
        if (rd.time_s >= d.static_periods[p].t0_s &&
            rd.time_s <= d.static_periods[p].t1_s) {
          o.period = static_cast<int>(p);
        }
      }
      d.ac.push_back(o);
    }
    c.sets.push_back(std::move(d));
  }
  return c;
}

struct RunErrors {
  std::vector<double> batch_mgon, batch_sigma_mgon, euler_mgon;
};

// One simulated run: transfer errors (estimate - truth) of both methods.
void SimulateRun(const Scenario& s, std::uint64_t seed, int sets,
                 bool noise_free, bool with_euler, RunErrors* out) {
  Scenario sc = s;
  if (noise_free) {
    sc.imu.errors = ImuErrorSwitches{false, false, false, false,
                                     false, false, false, false};
    sc.ac_sigma_rad = 0.0;
  }
  SimulationOptions opt;
  opt.write_files = false;
  opt.keep_samples = true;
  opt.sets = sets;
  opt.seed = seed;
  SimulationResult r = Simulate(sc, opt);
  const std::vector<TrueTransfer> truth = r.transfers;
  const CampaignData cd = ToCampaign(sc, &r);
  batch::BatchOptions bopt;
  bopt.data_snooping = false;
  const batch::BatchResult br = batch::RunBatch(cd, bopt);
  ASSERT_EQ(br.transfers.size(), truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    EXPECT_EQ(br.transfers[k].from, truth[k].from);
    EXPECT_EQ(br.transfers[k].to, truth[k].to);
    out->batch_mgon.push_back(
        RadToMgon(AngleDifferenceRad(br.transfers[k].orientation_offset_rad,
                                     truth[k].orientation_offset_rad)));
    out->batch_sigma_mgon.push_back(RadToMgon(br.transfers[k].sigma_rad));
  }
  if (!with_euler) return;
  ProcessOptions popt;
  popt.method = Method::kEuler1d;
  const ProcessResult pr = ProcessCampaignData(cd, popt);
  ASSERT_EQ(pr.transfers.size(), truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    out->euler_mgon.push_back(
        RadToMgon(AngleDifferenceRad(pr.transfers[k].orientation_offset_rad,
                                     truth[k].orientation_offset_rad)));
  }
}

double Mean(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m += x / v.size();
  return m;
}
double Sd(const std::vector<double>& v) {
  const double m = Mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}
double Rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x / v.size();
  return std::sqrt(s);
}

TEST(BatchSimOracle, VerticalShaftNoiseFree) {
  RunErrors e;
  SimulateRun(Example("vertical_shaft.yaml"), 1, 1, true, false, &e);
  ASSERT_EQ(e.batch_mgon.size(), 2u);
  for (double x : e.batch_mgon) {
    std::printf("vertical shaft noise-free batch error %.4f mgon\n", x);
    // The simulator's samples come from its own trajectory integration;
    // what remains noise-free is sampling numerics (measured ~1e-3 mgon).
    EXPECT_LT(std::abs(x), 0.05);
  }
}

TEST(BatchSimOracle, TiltedTurningTableNoiseFree) {
  RunErrors e;
  SimulateRun(Example("turning_table_tilted.yaml"), 1, 1, true, false, &e);
  ASSERT_FALSE(e.batch_mgon.empty());
  for (double x : e.batch_mgon) {
    std::printf("tilted turning table noise-free batch error %.4f mgon\n", x);
    EXPECT_LT(std::abs(x), 0.5);
  }
}

TEST(BatchSimOracle, VerticalShaftMonteCarloBatchVsEuler1d) {
  // Runs of one set (two transfers each) with every error of the KVH 1750
  // model switched on; batch and 1D Euler on the same data.
  constexpr int kRuns = 40;
  const Scenario s = Example("vertical_shaft.yaml");
  RunErrors e;
  for (int run = 0; run < kRuns; ++run)
    SimulateRun(s, 1000 + run, 1, false, true, &e);
  const double sd_b = Sd(e.batch_mgon), sd_e = Sd(e.euler_mgon);
  const double pred = Rms(e.batch_sigma_mgon);
  std::printf(
      "vertical shaft MC, %d runs x 2 transfers: batch mean %.3f SD %.3f mgon "
      "(predicted %.3f), euler1d mean %.3f SD %.3f mgon, SD ratio %.2f\n",
      kRuns, Mean(e.batch_mgon), sd_b, pred, Mean(e.euler_mgon), sd_e,
      sd_b / sd_e);
  // The issue: batch SD at least 40 % below 1D Euler.
  EXPECT_LT(sd_b, 0.6 * sd_e);
  // Honest sigma at this run count (80 transfers, pairwise correlated
  // through the shared BOTTOM period): within 25 %.
  EXPECT_NEAR(sd_b / pred, 1.0, 0.25);
  EXPECT_LT(std::abs(Mean(e.batch_mgon)), 3.0 * sd_b / std::sqrt(kRuns));
}

}  // namespace
}  // namespace azt
