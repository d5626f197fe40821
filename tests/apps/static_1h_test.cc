// End to end, the path real data take (issue 3, "Must show"): `azt simulate
// examples/scenarios/static_1h.yaml` (one hour static at 250 Hz, KVH 1750
// values of the paper's Table 1) and `azt allan` on the log it writes
// recover ARW within 3 %, and the Allan curve follows the -1/2 slope below
// the bias-instability region (paper Fig. 3).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/test_util.h"

namespace azt {
namespace {

constexpr double kTable1ArwDegPerHPerSqrtHz = 0.55;
// Issue 3: ARW recovered within 3 % from static_1h.yaml. One hour gives
// ~5400 degrees of freedom at tau = 1 s, i.e. a 1-sigma estimation scatter
// of about 1 %, so 3 % is a 3-sigma bound.
constexpr double kArwRelTol = 0.03;
// Below ~10 s the white noise dominates: adev * sqrt(tau) stays at ARW
// within the estimation scatter at those taus (~2 % at 10 s) plus the
// first hint of the bias term.
constexpr double kSlopeRelTol = 0.06;

int RunAzt(const std::string& args) {
  const std::string cmd = std::string(AZT_BINARY) + " " + args;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Static1h, SimulatedArwIsRecoveredByAllan) {
  const std::string dir = test::TempDir();
  ASSERT_EQ(RunAzt("simulate " + std::string(AZT_SOURCE_DIR) +
                   "/examples/scenarios/static_1h.yaml --out " + dir),
            0);
  ASSERT_EQ(RunAzt("allan " + dir + "/set01_imu.csv --json " + dir +
                   "/allan.json > /dev/null"),
            0);
  std::ifstream f(dir + "/allan.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  // One hour of samples (the Allan tool counts N sample intervals).
  EXPECT_NEAR(j.at("duration_s").get<double>(), 3600.0, 0.01);
  for (const char* axis : {"x", "y", "z"}) {
    const nlohmann::json& a = j.at("axes").at(axis);
    const double arw = a.at("arw_deg_per_h_per_sqrt_hz").get<double>();
    EXPECT_NEAR(arw, kTable1ArwDegPerHPerSqrtHz,
                kArwRelTol * kTable1ArwDegPerHPerSqrtHz)
        << axis;
    const auto taus = a.at("tau_s").get<std::vector<double>>();
    const auto adev = a.at("adev_deg_per_h").get<std::vector<double>>();
    ASSERT_EQ(taus.size(), adev.size());
    int checked = 0;
    for (size_t k = 0; k < taus.size(); ++k) {
      if (taus[k] < 0.05 || taus[k] > 10.0) continue;
      EXPECT_NEAR(adev[k] * std::sqrt(taus[k]), kTable1ArwDegPerHPerSqrtHz,
                  kSlopeRelTol * kTable1ArwDegPerHPerSqrtHz)
          << axis << " tau " << taus[k];
      ++checked;
    }
    EXPECT_GE(checked, 6) << axis;
  }
}

}  // namespace
}  // namespace azt
