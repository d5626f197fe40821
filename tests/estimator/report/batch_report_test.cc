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

}  // namespace
}  // namespace batch
}  // namespace azt
