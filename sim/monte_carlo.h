// Monte Carlo of a scenario (paper 2.4): N times simulate to files (the
// same files real data come in: KVH CSV, TPS text, campaign.yaml) and
// process them with each method, then the statistics of the orientation
// offset error against the truth of the simulation:
//   e = wrap(do_estimated - do_true)  per transfer,
// pooled over all transfers and per direction (from, to): mean and SD
// (n - 1). Run i uses the seed base + i, so results do not depend on the
// number of threads; runs are spread over a std::thread pool.
#ifndef AZT_SIM_MONTE_CARLO_H_
#define AZT_SIM_MONTE_CARLO_H_

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "estimator/pipeline.h"
#include "estimator/result.h"
#include "sim/scenario.h"

namespace azt {

struct MonteCarloOptions {
  int runs = 20;
  std::vector<Method> methods = {Method::kEuler1d, Method::kEuler3d};
  int threads = 1;
  std::optional<std::uint64_t> seed;  // base seed; default the scenario's
  std::optional<int> sets;            // sets per run; default the scenario's
  // Adds this Hz error to one random reading of one random set per run
  // (SimulationOptions::random_gross_error_rad); the batch method then
  // counts whether data snooping flagged and removed it.
  std::optional<double> gross_error_rad;
  ProcessOptions process;             // its method is set per method
  // Scratch folder for the runs' files (a fresh one under $TMPDIR when
  // empty); each run's files are removed after processing unless
  // keep_files.
  std::string work_dir;
  bool keep_files = false;
  // Called after each run with (runs done, runs), from worker threads
  // (serialised by a mutex).
  std::function<void(int, int)> progress;
};

struct ErrorStats {
  int count = 0;
  double mean_mgon = 0.0;
  double sd_mgon = 0.0;  // n - 1; 0 below two values
};

struct DirectionErrorStats {
  std::string from, to;
  ErrorStats error;
  double mean_predicted_sigma_mgon = 0.0;  // mean a priori sigma
};

// Data snooping of one run (Method::kBatch only): the gross errors the
// simulation added (scenario gross_errors and/or the random one) against
// the readings the iterative w-test removed.
struct SnoopingRun {
  int injected = 0;      // readings with a gross error
  int detected = 0;      // ... of them flagged and removed
  int false_alarms = 0;  // removed readings without a gross error
  int w_tests = 0;       // readings w-tested in the first round
  double mdb_mean_mgon = 0.0;  // mean MDB of the final adjustment's readings
  double mdb_max_mgon = 0.0;
};

struct MethodStats {
  Method method = Method::kEuler3d;
  ErrorStats error;                         // pooled
  std::vector<DirectionErrorStats> by_transfer;
  double mean_predicted_sigma_mgon = 0.0;   // mean a priori sigma
  int failed_sets = 0;                      // over all runs
  // Sets over all runs: simulated, processed (loaded, rests found and
  // the method run), and with every simulated transfer found (the rests
  // that hold readings found as simulated). A run whose processing
  // failed as a whole processes none of its sets.
  int sets_simulated = 0;
  int sets_processed = 0;
  int sets_matched = 0;
  std::vector<std::string> failures;        // the first few reasons
  std::vector<double> errors_mgon;          // run-major, transfer order
  // Model tests (docs/model-tests.md), per run: processed, rejected (a
  // finding of kModelRejected: `azt process` exits 3), with warnings but
  // not rejected; the first reasons of the rejected runs.
  int runs_processed = 0;
  int runs_model_rejected = 0;
  int runs_with_warnings = 0;
  std::vector<std::string> rejections;
  // Per finding check (rest_motion, rest_knots, ...): the runs with at
  // least one finding of it, any severity (a false-alarm count on clean
  // data against its alpha).
  std::map<std::string, int> runs_with_check;
  // Method::kBatch: per run in run order (runs whose processing failed
  // are missing), and the summary.
  std::vector<SnoopingRun> snooping;
  int runs_with_gross_error = 0;
  int runs_gross_error_removed = 0;  // every injected reading removed
  int runs_with_false_alarm = 0;     // >= 1 clean reading removed
  double mean_w_tests = 0.0;
  double mean_mdb_mgon = 0.0;
};

struct MonteCarloResult {
  int runs = 0;
  std::uint64_t base_seed = 0;
  std::vector<MethodStats> methods;
  double wall_s = 0.0;
};

// Throws InputError for a bad scenario or unusable work folder.
MonteCarloResult RunMonteCarlo(const Scenario& scenario,
                               const MonteCarloOptions& options);

ErrorStats ComputeErrorStats(const std::vector<double>& values_mgon);

}  // namespace azt

#endif  // AZT_SIM_MONTE_CARLO_H_
