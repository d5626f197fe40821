// Honest sigma: the predicted transfer sigma of the batch adjustment
// against the empirical spread of 60 synthetic sets with white noise.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "estimator/batch/problem.h"
#include "models/angle.h"
#include "tests/estimator/batch_synthetic.h"

namespace azt {
namespace batch {
namespace {

TEST(BatchMonteCarlo, EmpiricalSpreadMatchesPredictedSigma) {
  constexpr int kRuns = 60;
  // The sample SD of 60 normal errors has a relative SD of 1/sqrt(2*59) =
  // 9 %: a 25 % band is ~2.7 of those.
  constexpr double kSdRelTol = 0.25;
  test::SyntheticConfig c;
  c.static_s = 40.0;  // shorter statics keep the test fast
  c.ride_s = 20.0;
  std::vector<double> err, sig;
  BatchOptions opt;
  opt.data_snooping = false;
  for (int run = 0; run < kRuns; ++run) {
    c.seed = 100 + run;
    const CampaignData cd = test::MakeSyntheticCampaign(c);
    const BatchResult r = RunBatch(cd, opt);
    ASSERT_EQ(r.transfers.size(), 1u);
    err.push_back(
        RadToMgon(AngleDifferenceRad(r.transfers[0].orientation_offset_rad,
                                     GonToRad(c.o_bottom_gon - c.o_top_gon))));
    sig.push_back(RadToMgon(r.transfers[0].sigma_rad));
  }
  double mean = 0.0, sd = 0.0, pred = 0.0;
  for (int i = 0; i < kRuns; ++i) mean += err[i] / kRuns;
  for (int i = 0; i < kRuns; ++i)
    sd += (err[i] - mean) * (err[i] - mean) / (kRuns - 1);
  sd = std::sqrt(sd);
  for (double s : sig) pred += s / kRuns;
  RecordProperty("empirical_sd_mgon", std::to_string(sd));
  RecordProperty("predicted_sigma_mgon", std::to_string(pred));
  std::printf(
      "Monte Carlo %d runs: mean %.3f mgon, SD %.3f mgon, predicted %.3f "
      "mgon\n",
      kRuns, mean, sd, pred);
  EXPECT_NEAR(sd / pred, 1.0, kSdRelTol);
  EXPECT_LT(std::abs(mean), 3.0 * sd / std::sqrt(kRuns));
}

}  // namespace
}  // namespace batch
}  // namespace azt
