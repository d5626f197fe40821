// The batch result in the pipeline's shape and its docs/results.md JSON keys.
#include "estimator/report/batch_report.h"

#include <gtest/gtest.h>

#include <cmath>

#include "estimator/report/process_report.h"
#include "models/angle.h"
#include "tests/estimator/batch_synthetic.h"

namespace azt {
namespace batch {
namespace {

TEST(BatchReport, SpecKeysAndLoopMisclosure) {
  test::SyntheticConfig c;
  c.seed = 4;
  c.back_to_top = true;
  CampaignData cd = test::MakeSyntheticCampaign(c, 2);
  // Back at the same TOP set-up: TOP -> BOTTOM -> TOP closes a loop.
  for (auto& s : cd.sets)
    for (auto& a : s.ac)
      if (a.station == "TOP2") a.station = "TOP";
  cd.stations.pop_back();
  const BatchResult r = RunBatch(cd, BatchOptions());
  const ProcessResult p = BatchToProcessResult(cd, r);
  EXPECT_EQ(p.method, Method::kBatch);
  ASSERT_EQ(p.transfers.size(), 4u);
  ASSERT_EQ(p.loops.size(), 2u);
  for (const LoopMisclosure& l : p.loops) {
    EXPECT_EQ(l.stations.front(), "TOP");
    EXPECT_EQ(l.stations.back(), "TOP");
    // Loop sigma: two rides and the bias, > one transfer's, < 2x.
    EXPECT_GT(l.sigma_rad, p.transfers[0].sigma_rad);
    EXPECT_LT(std::abs(l.misclosure_rad), 3.0 * l.sigma_rad);
  }
  nlohmann::json j = ProcessResultToJson(p);
  j.update(BatchExtrasToJson(r));
  EXPECT_EQ(j["method"], "batch");
  EXPECT_TRUE(j["stations"].contains("BOTTOM"));
  EXPECT_TRUE(j["stations"]["BOTTOM"].contains("orientation_gon"));
  EXPECT_TRUE(j["stations"]["BOTTOM"].contains("sigma_mgon"));
  EXPECT_EQ(j["stations"]["TOP"]["sigma_mgon"], 0.0);
  EXPECT_EQ(j["transfers"].size(), 4u);
  EXPECT_TRUE(j["transfers"][0].contains("orientation_offset_gon"));
  EXPECT_TRUE(j.contains("variance_factor"));
  for (const char* k : {"statistic", "quantile", "passed"})
    EXPECT_TRUE(j["global_test"].contains(k));
  EXPECT_TRUE(j["outliers"].is_array());
  const auto& cov = j["covariance"];
  ASSERT_TRUE(cov.contains("parameters"));
  ASSERT_TRUE(cov.contains("matrix"));
  const std::size_t n = cov["parameters"].size();
  ASSERT_EQ(cov["matrix"].size(), n);
  ASSERT_EQ(cov["units"].size(), n);
  // o_BOTTOM's variance in mgon^2 equals its sigma_mgon squared.
  for (std::size_t i = 0; i < n; ++i) {
    if (cov["parameters"][i] == "o_BOTTOM") {
      const double var = cov["matrix"][i][i];
      const double s = j["stations"]["BOTTOM"]["sigma_mgon"];
      EXPECT_NEAR(var, s * s, 1e-9 * s * s);
      EXPECT_EQ(cov["units"][i], "mgon");
    }
  }
}

// BatchOptions::heading_tracks: the tracks computed in the batch (beside
// the per-ride adjustment, or after it) are the report's own, bit for bit,
// with the heading changes that come from them.
TEST(BatchReport, HeadingTracksFromTheBatchAreTheReportsOwn) {
  test::SyntheticConfig c;
  c.seed = 9;
  const CampaignData cd = test::MakeSyntheticCampaign(c, 2);
  BatchOptions off;
  const BatchResult r_off = RunBatch(cd, off);
  for (const SetEstimate& e : r_off.sets) {
    EXPECT_TRUE(e.track_time_s.empty());
    EXPECT_TRUE(e.track_heading_rad.empty());
  }
  const ProcessResult expected = BatchToProcessResult(cd, r_off);
  ASSERT_EQ(expected.sets.size(), cd.sets.size());
  for (bool beside : {true, false}) {
    BatchOptions on;
    on.heading_tracks = true;
    on.per_ride_beside_joint = beside;
    const BatchResult r_on = RunBatch(cd, on);
    ASSERT_EQ(r_on.sets.size(), cd.sets.size());
    for (std::size_t si = 0; si < cd.sets.size(); ++si) {
      const SetEstimate& e = r_on.sets[si];
      const SetResult& want = expected.sets[si];
      ASSERT_FALSE(want.track_time_s.empty());
      // Exact: the same integration, wherever it ran.
      EXPECT_EQ(e.track_time_s, want.track_time_s) << "beside " << beside;
      EXPECT_EQ(e.track_heading_rad, want.track_heading_rad);
      // ~10 Hz: every round(rate / 10)-th sample.
      const double step_s =
          std::lround(cd.sets[si].rate_hz / 10.0) / cd.sets[si].rate_hz;
      EXPECT_NEAR(e.track_time_s[1] - e.track_time_s[0], step_s, 1e-6);
    }
    const ProcessResult got = BatchToProcessResult(cd, r_on);
    ASSERT_EQ(got.transfers.size(), expected.transfers.size());
    for (std::size_t k = 0; k < got.transfers.size(); ++k)
      EXPECT_EQ(got.transfers[k].heading_change_rad,
                expected.transfers[k].heading_change_rad);
    for (std::size_t si = 0; si < got.sets.size(); ++si)
      EXPECT_EQ(got.sets[si].track_heading_rad,
                expected.sets[si].track_heading_rad);
  }
}

}  // namespace
}  // namespace batch
}  // namespace azt
