// The batch adjustment's transfers carry the heading change integrated
// between their occupations (from the adjusted attitudes, continuous over
// whole turns), and it agrees with the 3D Euler integration of the same
// data within the noise of both.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "estimator/report/batch_report.h"
#include "estimator/batch/problem.h"
#include "estimator/pipeline.h"
#include "models/angle.h"
#include "sim/simulator.h"
#include "tests/sim_campaign.h"

namespace azt {
namespace {

struct Both {
  ProcessResult batch;
  ProcessResult euler3d;
};

Both ProcessBoth(const std::string& scenario, std::uint64_t seed) {
  const Scenario sc = test::ExampleScenario(scenario);
  SimulationOptions opt;
  opt.write_files = false;
  opt.keep_samples = true;
  opt.sets = 1;
  opt.seed = seed;
  SimulationResult r = Simulate(sc, opt);
  const CampaignData cd = test::SimulationToCampaign(sc, &r);
  Both b;
  const batch::BatchResult br = batch::RunBatch(cd, batch::BatchOptions{});
  b.batch = batch::BatchToProcessResult(cd, br);
  ProcessOptions popt;
  popt.method = Method::kEuler3d;
  b.euler3d = ProcessCampaignData(cd, popt);
  return b;
}

// |batch - euler3d| of every transfer's heading change within 3 sigma of
// their difference, bounded by the two transfers' sigmas combined (each
// sigma holds the heading change's own error and the readings'); and the
// batch's reading epochs are those of the Euler pipeline.
void ExpectAgree(const Both& b, double expected_abs_change_gon) {
  ASSERT_EQ(b.batch.transfers.size(), b.euler3d.transfers.size());
  ASSERT_FALSE(b.batch.transfers.empty());
  for (std::size_t k = 0; k < b.batch.transfers.size(); ++k) {
    const TransferResult& tb = b.batch.transfers[k];
    const TransferResult& te = b.euler3d.transfers[k];
    const double sigma_mgon =
        std::hypot(RadToMgon(tb.sigma_rad), RadToMgon(te.sigma_rad));
    EXPECT_NEAR(RadToMgon(tb.heading_change_rad),
                RadToMgon(te.heading_change_rad), 3.0 * sigma_mgon)
        << "transfer " << k << " " << tb.from << " -> " << tb.to;
    EXPECT_NEAR(std::abs(RadToGon(tb.heading_change_rad)),
                expected_abs_change_gon, 1.0)
        << "transfer " << k;
    EXPECT_NEAR(tb.t_from_s, te.t_from_s, 1e-9);
    EXPECT_NEAR(tb.t_to_s, te.t_to_s, 1e-9);
  }
}

TEST(BatchHeadingChange, ShaftEqualsEuler3dWithinNoise) {
  // The shaft's rides turn the platform by well under a gon.
  ExpectAgree(ProcessBoth("vertical_shaft.yaml", 7), 0.0);
}

TEST(BatchHeadingChange, TurningTableKeepsTheWholeTurn) {
  // A 360 degree turn is 400 gon of heading change, not 0 (the adjusted
  // yaw difference alone cannot tell).
  const Both b = ProcessBoth("turning_table_level.yaml", 11);
  ExpectAgree(b, 400.0);
}

}  // namespace
}  // namespace azt
