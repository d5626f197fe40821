// A custom Monte Carlo study through the installed azt library: load a
// scenario, change the autocollimation reading noise sigma_AC, and for each
// value run N simulations + processing (sim/monte_carlo.h: the files a real
// campaign gives, processed exactly as `azt process` would), then compare
// the empirical error statistics with the sigma the method predicts.
//
//   azt_custom_montecarlo SCENARIO.yaml [--runs N] [--sets N]
//       [--method euler1d|euler3d|batch] [--ac_sigma_mgon A,B,...]
//       [--threads K] [--seed S]
//
// Defaults: 10 runs, the scenario's sets, euler1d, sigma_AC = the
// scenario's value and 4 times it. For each sigma_AC it prints the mean and
// SD of the orientation-offset error (estimated - true) and the mean
// predicted sigma, with the 95 % interval the SD of n normal errors of that
// sigma falls in (chi-square with n - 1 degrees of freedom). Exit status 0
// when every run gave finite errors, 1 otherwise or on bad input, 2 usage.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "estimator/stats/chi_square.h"
#include "estimator/result.h"
#include "models/angle.h"
#include "sim/monte_carlo.h"
#include "sim/scenario.h"

namespace {

int Usage(const char* argv0) {
  std::fprintf(stderr,
               "usage: %s SCENARIO.yaml [--runs N] [--sets N] "
               "[--method euler1d|euler3d|batch] [--ac_sigma_mgon A,B,...] "
               "[--threads K] [--seed S]\n",
               argv0);
  return 2;
}

bool ParsePositive(const std::string& s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0' && std::isfinite(*v) && *v > 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return Usage(argv[0]);
  const std::string scenario_path = argv[1];
  int runs = 10, sets = 0, threads = 0;
  long long seed = -1;
  azt::Method method = azt::Method::kEuler1d;
  std::vector<double> ac_sigmas_mgon;
  for (int i = 2; i < argc; i += 2) {
    const std::string key = argv[i];
    if (i + 1 >= argc) return Usage(argv[0]);
    const std::string value = argv[i + 1];
    double v = 0.0;
    if (key == "--runs" && ParsePositive(value, &v)) {
      runs = static_cast<int>(v);
    } else if (key == "--sets" && ParsePositive(value, &v)) {
      sets = static_cast<int>(v);
    } else if (key == "--threads" && ParsePositive(value, &v)) {
      threads = static_cast<int>(v);
    } else if (key == "--seed") {
      seed = std::atoll(value.c_str());
    } else if (key == "--method" && azt::ParseMethod(value, &method)) {
    } else if (key == "--ac_sigma_mgon") {
      std::stringstream list(value);
      std::string item;
      while (std::getline(list, item, ',')) {
        if (!ParsePositive(item, &v)) return Usage(argv[0]);
        ac_sigmas_mgon.push_back(v);
      }
    } else {
      return Usage(argv[0]);
    }
  }

  try {
    const azt::Scenario base = azt::LoadScenario(scenario_path);
    if (ac_sigmas_mgon.empty()) {
      const double s = azt::RadToMgon(base.ac_sigma_rad);
      ac_sigmas_mgon = {s, 4.0 * s};
    }
    azt::MonteCarloOptions options;
    options.runs = runs;
    options.methods = {method};
    options.threads = threads > 0
                          ? threads
                          : static_cast<int>(std::max(
                                1u, std::thread::hardware_concurrency()));
    if (sets > 0) options.sets = sets;
    if (seed >= 0) options.seed = static_cast<std::uint64_t>(seed);

    std::printf(
        "scenario '%s': method %s, %d run(s) x %d set(s) per "
        "sigma_AC\n",
        base.name.c_str(), azt::MethodName(method), runs,
        sets > 0 ? sets : base.sets.count);
    std::printf("%15s %9s %12s %10s %16s %24s\n", "sigma_AC(mgon)", "transfers",
                "mean(mgon)", "SD(mgon)", "predicted(mgon)",
                "95% interval of SD");
    bool ok = true;
    for (double ac_mgon : ac_sigmas_mgon) {
      azt::Scenario scenario = base;
      // The simulator draws the readings with this noise and writes it
      // into the campaign as tps.ac_sigma_mgon, so the processing weights
      // (and predicts) with it too.
      scenario.ac_sigma_rad = azt::MgonToRad(ac_mgon);
      const azt::MonteCarloResult r = azt::RunMonteCarlo(scenario, options);
      const azt::MethodStats& m = r.methods.at(0);
      const int n = m.error.count;
      double lo = NAN, hi = NAN;
      if (n >= 2) {
        const double dof = n - 1.0;
        const double s = m.mean_predicted_sigma_mgon;
        lo = s * std::sqrt(azt::ChiSquareQuantile(0.025, dof) / dof);
        hi = s * std::sqrt(azt::ChiSquareQuantile(0.975, dof) / dof);
      }
      std::printf("%15.3f %9d %12.3f %10.3f %16.3f %11.3f .. %-10.3f\n",
                  ac_mgon, n, m.error.mean_mgon, m.error.sd_mgon,
                  m.mean_predicted_sigma_mgon, lo, hi);
      ok &= n > 0 && m.failed_sets == 0 && std::isfinite(m.error.mean_mgon) &&
            std::isfinite(m.error.sd_mgon) && m.mean_predicted_sigma_mgon > 0.0;
      for (const std::string& f : m.failures) {
        std::fprintf(stderr, "  failed: %s\n", f.c_str());
      }
    }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
