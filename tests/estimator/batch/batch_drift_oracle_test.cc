// The simulator as the oracle of the Gauss-Markov bias model and of the
// transport rate (issue 5, "The model"): scenarios of examples/scenarios/
// simulated in memory, processed by the batch adjustment with and without
// each model on the same data.
//   tunnel_portal.yaml        500 m east-west at 47 deg latitude: without
//                             positions the transfer is off by the meridian
//                             convergence (5.3 mgon), with them ~0;
//   gauss_markov_drift.yaml   BI 0.5 deg/h, tau_c 300 s, 680 s sets: the
//                             constant bias leaves the drift, the GM model
//                             removes it and its sigma is honest;
//   vertical_shaft.yaml       KVH 1750 model: both bias models agree.
// The Monte Carlo tests are named *Long* (ctest label long).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "estimator/batch/problem.h"
#include "estimator/campaign_processing.h"
#include "estimator/set_data.h"
#include "io/atomic_file.h"
#include "models/angle.h"
#include "models/earth.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "tests/sim_campaign.h"
#include "tests/test_util.h"

namespace azt {
namespace {

Scenario Example(const std::string& name) {
  return test::ExampleScenario(name);
}

// Campaign data straight from the simulator (tests/sim_campaign.h), with
// the stations' rest positions as the simulator writes them into
// campaign.yaml and sigma_AC 0.5 mgon as weight when the scenario has none.
CampaignData ToCampaign(const Scenario& s, SimulationResult* r) {
  CampaignData c = test::SimulationToCampaign(s, r);
  if (!(c.ac_sigma_rad > 0.0)) c.ac_sigma_rad = MgonToRad(0.5);
  for (const ScenarioStation& st : s.stations) {
    const auto it = r->station_enu_m.find(st.name);
    if (it != r->station_enu_m.end()) {
      c.station_positions[st.name] = LocalEnuToGeodetic(s.site, it->second);
    }
  }
  return c;
}

struct Errors {
  std::vector<double> mgon, sigma_mgon;
  std::vector<std::string> direction;
};

// Simulates one run (one set) and adjusts it with each option set; appends
// the per-ride transfer errors (estimate - truth) to out[i].
void SimulateAndAdjust(const Scenario& s, std::uint64_t seed, bool noise_free,
         const std::vector<batch::BatchOptions>& options,
         std::vector<Errors>* out) {
  Scenario sc = s;
  if (noise_free) {
    sc.imu.errors = ImuErrorSwitches{false, false, false, false,
                                     false, false, false, false};
    sc.ac_sigma_rad = 0.0;
  }
  SimulationOptions so;
  so.write_files = false;
  so.keep_samples = true;
  so.sets = 1;
  so.seed = seed;
  SimulationResult r = Simulate(sc, so);
  const CampaignData cd = ToCampaign(sc, &r);
  out->resize(options.size());
  for (std::size_t m = 0; m < options.size(); ++m) {
    batch::BatchOptions o = options[m];
    o.data_snooping = false;
    const batch::BatchResult br = batch::RunBatch(cd, o);
    ASSERT_EQ(br.transfers.size(), r.transfers.size());
    for (std::size_t k = 0; k < r.transfers.size(); ++k) {
      (*out)[m].mgon.push_back(RadToMgon(
          AngleDifferenceRad(br.transfers[k].orientation_offset_rad,
                             r.transfers[k].orientation_offset_rad)));
      (*out)[m].sigma_mgon.push_back(RadToMgon(br.transfers[k].sigma_rad));
      (*out)[m].direction.push_back(r.transfers[k].from + "->" +
                                    r.transfers[k].to);
    }
  }
}

struct Stats {
  int n = 0;
  double mean = 0.0, sd = 0.0, rms_sigma = 0.0;
};
Stats Of(const Errors& e, const std::string& direction = "") {
  Stats st;
  std::vector<double> v, s;
  for (std::size_t i = 0; i < e.mgon.size(); ++i) {
    if (!direction.empty() && e.direction[i] != direction) continue;
    v.push_back(e.mgon[i]);
    s.push_back(e.sigma_mgon[i]);
  }
  st.n = static_cast<int>(v.size());
  for (double x : v) st.mean += x / st.n;
  for (double x : v) st.sd += (x - st.mean) * (x - st.mean) / (st.n - 1);
  st.sd = std::sqrt(st.sd);
  for (double x : s) st.rms_sigma += x * x / st.n;
  st.rms_sigma = std::sqrt(st.rms_sigma);
  return st;
}

batch::BatchOptions WithPositions(bool on) {
  batch::BatchOptions o;
  o.use_positions = on;
  return o;
}
batch::BatchOptions WithDrift(batch::BiasDrift d) {
  batch::BatchOptions o;
  o.bias_drift = d;
  return o;
}

// Noise-free: the transport-rate model leaves only sampling numerics, the
// fixed-site model the meridian convergence dlambda sin(phi) of 500 m at
// 47 deg (5.34 mgon, sign by direction).
TEST(TransportRateOracle, TunnelPortalNoiseFree) {
  std::vector<Errors> e;
  SimulateAndAdjust(Example("tunnel_portal.yaml"), 1, true,
      {WithPositions(true), WithPositions(false)}, &e);
  ASSERT_EQ(e[0].mgon.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    std::printf("tunnel portal noise-free %s: with transport rate %.4f mgon, "
                "fixed site %.4f mgon\n",
                e[0].direction[k].c_str(), e[0].mgon[k], e[1].mgon[k]);
    // Numerics of the simulator's sampled trajectory (vertical shaft:
    // ~1e-3 mgon noise-free) and of the linear-in-time ride.
    EXPECT_LT(std::abs(e[0].mgon[k]), 0.05);
    EXPECT_NEAR(std::abs(e[1].mgon[k]), 5.34, 0.1);
  }
  EXPECT_LT(e[1].mgon[0] * e[1].mgon[1], 0.0);  // out and back: opposite
}

// The campaign file path: azt simulate writes the stations' positions,
// LoadCampaign / ProcessCampaignFile read them (noise-free).
TEST(TransportRateOracle, TunnelPortalThroughCampaignFiles) {
  Scenario sc = Example("tunnel_portal.yaml");
  sc.imu.errors = ImuErrorSwitches{false, false, false, false,
                                   false, false, false, false};
  // The campaign needs an AC sigma > 0; 0.001 mgon is noise-free enough.
  sc.ac_sigma_rad = MgonToRad(1e-3);
  SimulationOptions so;
  so.sets = 1;
  so.out_dir = test::TempDir() + "/tunnel";
  const SimulationResult r = Simulate(sc, so);
  EXPECT_NE(r.campaign_yaml.find("INSIDE: {position: {east_m: -500, "
                                 "north_m: 0, up_m: 2}}"),
            std::string::npos)
      << r.campaign_yaml;
  // The rests as the scenario defines them: the motion detector's
  // integrated vertical specific force picks up the Eotvos / Coriolis term
  // 2 omega cos(phi) v_E = 5e-4 m/s^2 of a 5 m/s east-west ride (0.05 m/s
  // after 100 s, its threshold) and would find no rest after the first.
  std::string yaml = r.campaign_yaml;
  const std::string auto_line = "  static_intervals: auto\n";
  ASSERT_NE(yaml.find(auto_line), std::string::npos);
  yaml.replace(yaml.find(auto_line), auto_line.size(),
               "  static_intervals: [[0, 90], [196, 284], [390, 480]]\n");
  WriteFileAtomically(so.out_dir + "/campaign.yaml", yaml);
  CampaignProcessOptions po;
  po.method = Method::kBatch;
  const ProcessResult pr =
      ProcessCampaignFile(so.out_dir + "/campaign.yaml", po);
  for (const SetResult& sr : pr.sets) EXPECT_TRUE(sr.ok) << sr.error;
  ASSERT_EQ(pr.transfers.size(), r.transfers.size());
  for (std::size_t k = 0; k < r.transfers.size(); ++k) {
    const double err = RadToMgon(
        AngleDifferenceRad(pr.transfers[k].orientation_offset_rad,
                           r.transfers[k].orientation_offset_rad));
    std::printf("tunnel portal via files %s -> %s: %.4f mgon\n",
                r.transfers[k].from.c_str(), r.transfers[k].to.c_str(), err);
    EXPECT_LT(std::abs(err), 0.05);
  }
}

TEST(TransportRateOracleLong, TunnelPortalMonteCarlo) {
  constexpr int kRuns = 20;
  const Scenario s = Example("tunnel_portal.yaml");
  std::vector<Errors> all(2);
  for (int run = 0; run < kRuns; ++run) {
    std::vector<Errors> e;
    SimulateAndAdjust(s, 3000 + run, false, {WithPositions(true), WithPositions(false)}, &e);
    for (int m = 0; m < 2; ++m) {
      all[m].mgon.insert(all[m].mgon.end(), e[m].mgon.begin(), e[m].mgon.end());
      all[m].sigma_mgon.insert(all[m].sigma_mgon.end(), e[m].sigma_mgon.begin(),
                               e[m].sigma_mgon.end());
      all[m].direction.insert(all[m].direction.end(), e[m].direction.begin(),
                              e[m].direction.end());
    }
  }
  for (const char* dir : {"PORTAL->INSIDE", "INSIDE->PORTAL"}) {
    const Stats with = Of(all[0], dir), without = Of(all[1], dir);
    std::printf("tunnel portal MC %d runs, %s: with transport rate mean %.3f "
                "SD %.3f mgon (sigma %.3f); fixed site mean %.3f SD %.3f "
                "mgon (sigma %.3f)\n",
                kRuns, dir, with.mean, with.sd, with.rms_sigma, without.mean,
                without.sd, without.rms_sigma);
    // With the transport rate: unbiased within 3 SD / sqrt(N).
    EXPECT_LT(std::abs(with.mean), 3.0 * with.sd / std::sqrt(with.n));
    // Without: the meridian convergence, far outside that band.
    EXPECT_NEAR(std::abs(without.mean), 5.34, 3.0 * without.sd / std::sqrt(without.n));
    // Sigma honest at this run count (20 values: SD known to ~16 %).
    EXPECT_NEAR(with.sd / with.rms_sigma, 1.0, 0.4);
  }
}

TEST(BiasDriftOracleLong, GaussMarkovDriftMonteCarlo) {
  constexpr int kRuns = 60;
  const Scenario s = Example("gauss_markov_drift.yaml");
  std::vector<Errors> all(2);
  for (int run = 0; run < kRuns; ++run) {
    std::vector<Errors> e;
    SimulateAndAdjust(s, 5000 + run, false,
        {WithDrift(batch::BiasDrift::kGaussMarkov),
         WithDrift(batch::BiasDrift::kConstant)},
        &e);
    for (int m = 0; m < 2; ++m) {
      all[m].mgon.insert(all[m].mgon.end(), e[m].mgon.begin(), e[m].mgon.end());
      all[m].sigma_mgon.insert(all[m].sigma_mgon.end(), e[m].sigma_mgon.begin(),
                               e[m].sigma_mgon.end());
      all[m].direction.insert(all[m].direction.end(), e[m].direction.begin(),
                              e[m].direction.end());
    }
  }
  const Stats gm = Of(all[0]), cst = Of(all[1]);
  std::printf("GM drift MC %d runs x 2 transfers: gauss_markov mean %.3f SD "
              "%.3f mgon (predicted %.3f, ratio %.3f); constant mean %.3f SD "
              "%.3f mgon (predicted %.3f, ratio %.3f)\n",
              kRuns, gm.mean, gm.sd, gm.rms_sigma, gm.sd / gm.rms_sigma,
              cst.mean, cst.sd, cst.rms_sigma, cst.sd / cst.rms_sigma);
  // The drift model removes most of the drift error ...
  EXPECT_LT(gm.sd, 0.6 * cst.sd);
  // ... and its sigma is honest (issue: within ~15 %), where the constant
  // model's is not.
  EXPECT_NEAR(gm.sd / gm.rms_sigma, 1.0, 0.15);
  EXPECT_GT(cst.sd / cst.rms_sigma, 1.5);
  EXPECT_LT(std::abs(gm.mean), 3.0 * gm.sd / std::sqrt(gm.n));
}

TEST(BiasDriftOracleLong, KvhModelBothBiasModelsAgree) {
  constexpr int kRuns = 10;
  const Scenario s = Example("vertical_shaft.yaml");
  std::vector<Errors> all(2);
  double max_diff = 0.0, max_sigma_ratio_dev = 0.0;
  for (int run = 0; run < kRuns; ++run) {
    std::vector<Errors> e;
    SimulateAndAdjust(s, 7000 + run, false,
        {WithDrift(batch::BiasDrift::kGaussMarkov),
         WithDrift(batch::BiasDrift::kConstant)},
        &e);
    for (std::size_t k = 0; k < e[0].mgon.size(); ++k) {
      max_diff = std::max(max_diff, std::abs(e[0].mgon[k] - e[1].mgon[k]));
      max_sigma_ratio_dev = std::max(
          max_sigma_ratio_dev, std::abs(e[0].sigma_mgon[k] / e[1].sigma_mgon[k] - 1.0));
      all[0].mgon.push_back(e[0].mgon[k]);
      all[1].mgon.push_back(e[1].mgon[k]);
      all[0].sigma_mgon.push_back(e[0].sigma_mgon[k]);
      all[1].sigma_mgon.push_back(e[1].sigma_mgon[k]);
      all[0].direction.push_back(e[0].direction[k]);
      all[1].direction.push_back(e[1].direction[k]);
    }
  }
  const Stats gm = Of(all[0]), cst = Of(all[1]);
  std::printf("KVH 1750 vertical shaft, %d runs: gauss_markov SD %.3f (sigma "
              "%.3f), constant SD %.3f (sigma %.3f) mgon; max |difference| "
              "%.3f mgon, max sigma ratio - 1: %.3f\n",
              kRuns, gm.sd, gm.rms_sigma, cst.sd, cst.rms_sigma, max_diff,
              max_sigma_ratio_dev);
  // BI 0.025 deg/h, tau 1000 s: the drift over a 276 s set is ~1e-7 rad/s,
  // ~0.1 mgon over a 30 s ride - a tenth of the transfer sigma.
  EXPECT_LT(max_diff, 0.3 * cst.rms_sigma);
  EXPECT_LT(max_sigma_ratio_dev, 0.1);
}

}  // namespace
}  // namespace azt
