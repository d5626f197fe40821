// The batch method through `azt montecarlo` on the paper's tilt
// experiments (issue 5, "Must show"): tilted turning table and the
// earth-rotation test (its tilted 250 s rest is a static period without
// readings), >= 100 runs each: |mean error| <= 2 mgon and <= 3 SD/sqrt(N)
// (the paper's 3D Euler: -40 mgon and -2.3 mgon in simulation), and the
// empirical SD honest against the predicted sigma.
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

// Issue 5 asks for >= 100 runs (AZT_MC_RUNS=100); CI runs 50.
constexpr int kCiRuns = 50;
constexpr double kMaxAbsMeanMgon = 2.0;  // issue 5
// N runs: the SD scatters by 1/sqrt(2N) (1 sigma): 7 % at N = 100, where
// 25 % is a 3.5-sigma bound for "the predicted sigma is honest"; the same
// 3.5-sigma bound at other N.
double SigmaRelTol(int runs) { return 3.5 / std::sqrt(2.0 * runs); }

int RunAzt(const std::string& args) {
  const std::string cmd = std::string(AZT_BINARY) + " " + args;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void CheckScenario(const std::string& name) {
  const int kRuns = test::MonteCarloRuns(kCiRuns);
  const double kSigmaRelTol = SigmaRelTol(kRuns);
  const std::string dir = test::TempDir();
  const std::string scenario =
      std::string(AZT_SOURCE_DIR) + "/examples/scenarios/" + name + ".yaml";
  ASSERT_EQ(RunAzt("montecarlo " + scenario +
                   " --methods batch,euler3d --threads 2 --runs " +
                   std::to_string(kRuns) + " --json " + dir +
                   "/mc.json > /dev/null 2>&1"),
            0);
  std::ifstream f(dir + "/mc.json");
  const nlohmann::json mc = nlohmann::json::parse(f);
  const nlohmann::json& batch = mc.at("methods").at("batch");
  const nlohmann::json& e3 = mc.at("methods").at("euler3d");
  const double mean = batch.at("error_mgon").at("mean").get<double>();
  const double sd = batch.at("error_mgon").at("sd").get<double>();
  const int n = batch.at("error_mgon").value("count", kRuns);
  const double predicted = batch.at("predicted_sigma_mgon").get<double>();
  std::printf("%s: batch mean %.3f SD %.3f mgon (predicted %.3f, n %d); "
              "euler3d mean %.3f SD %.3f mgon\n",
              name.c_str(), mean, sd, predicted, n,
              e3.at("error_mgon").at("mean").get<double>(),
              e3.at("error_mgon").at("sd").get<double>());
  EXPECT_GE(n, kRuns);
  EXPECT_LE(std::abs(mean), kMaxAbsMeanMgon);
  EXPECT_LE(std::abs(mean), 3.0 * sd / std::sqrt(double(n)));
  EXPECT_NEAR(sd, predicted, kSigmaRelTol * predicted);
}

TEST(BatchMonteCarlo, TiltedTurningTable) { CheckScenario("turning_table_tilted"); }

TEST(BatchMonteCarlo, EarthRotationTest) { CheckScenario("earth_rotation"); }

}  // namespace
}  // namespace azt
