#include "sim/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "estimator/batch/problem.h"
#include "estimator/campaign_processing.h"
#include "io/errors.h"
#include "models/angle.h"
#include "sim/simulator.h"

namespace azt {
namespace {

namespace fs = std::filesystem;

struct RunOutcome {
  // Per method: errors (mgon) with their direction, sigmas, failures.
  struct PerMethod {
    std::vector<double> errors_mgon;
    std::vector<std::pair<std::string, std::string>> directions;
    std::vector<double> sigma_mgon;
    std::vector<std::string> failures;
    std::optional<SnoopingRun> snooping;
    bool processed = false;
    bool model_rejected = false;  // a finding of kModelRejected (exit 3)
    bool warnings = false;        // a warning, no rejection
    std::string first_rejection;
    std::set<std::string> checks;  // of its findings, any severity
    int sets_processed = 0;
    int sets_matched = 0;
  };
  int sets_simulated = 0;
  std::vector<PerMethod> methods;
};

// The removed readings against the injected gross errors: a removed
// reading is the corrupted one when set and reading time agree (the TPS
// file keeps times to the millisecond or better).
SnoopingRun CountSnooping(const batch::BatchResult& b,
                          const SimulationResult& truth) {
  constexpr double kSameReadingS = 1e-3;
  SnoopingRun run;
  run.injected = static_cast<int>(truth.gross_errors.size());
  std::vector<bool> found(truth.gross_errors.size(), false);
  for (const batch::Outlier& o : b.outliers) {
    bool corrupted = false;
    for (std::size_t g = 0; g < truth.gross_errors.size(); ++g) {
      const InjectedGrossError& e = truth.gross_errors[g];
      if (e.set_name == o.set && std::fabs(e.time_s - o.time_s) < kSameReadingS) {
        corrupted = true;
        found[g] = true;
      }
    }
    if (!corrupted) ++run.false_alarms;
  }
  for (bool f : found) run.detected += f ? 1 : 0;
  double sum = 0.0;
  int n = 0;
  for (const batch::AcDiagnostic& d : b.ac) {
    if (!(d.redundancy > 1e-6) || !std::isfinite(d.mdb_rad)) continue;
    ++n;
    sum += RadToMgon(d.mdb_rad);
    run.mdb_max_mgon = std::max(run.mdb_max_mgon, RadToMgon(d.mdb_rad));
  }
  run.w_tests = n + static_cast<int>(b.outliers.size());
  run.mdb_mean_mgon = n > 0 ? sum / n : 0.0;
  return run;
}

RunOutcome RunOne(const Scenario& scenario, const MonteCarloOptions& options,
                  std::uint64_t seed, const fs::path& dir) {
  RunOutcome out;
  out.methods.resize(options.methods.size());
  SimulationOptions sim;
  sim.seed = seed;
  sim.sets = options.sets;
  sim.out_dir = dir.string();
  sim.random_gross_error_rad = options.gross_error_rad;
  const SimulationResult truth = Simulate(scenario, sim);
  out.sets_simulated = static_cast<int>(truth.sets.size());
  std::map<std::string, std::vector<const TrueTransfer*>> true_by_set;
  for (const TrueTransfer& t : truth.transfers) {
    const std::string& name = truth.sets.at(t.set - 1).name;
    true_by_set[name].push_back(&t);
  }
  for (std::size_t m = 0; m < options.methods.size(); ++m) {
    RunOutcome::PerMethod& pm = out.methods[m];
    CampaignProcessOptions po;
    po.method = options.methods[m];
    po.process = options.process;
    // The runs already fill the threads of the pool: one covariance thread
    // per run (the result does not depend on it).
    po.batch.covariance_threads = 1;
    ProcessResult r;
    try {
      r = ProcessCampaignFile((dir / "campaign.yaml").string(), po);
    } catch (const std::exception& e) {
      pm.failures.push_back(std::string("seed ") + std::to_string(seed) +
                            ": " + e.what());
      continue;
    }
    if (r.batch) pm.snooping = CountSnooping(*r.batch, truth);
    pm.processed = true;
    pm.model_rejected = r.ModelRejected();
    for (const Finding& f : r.AllFindings()) {
      pm.checks.insert(f.check);
      if (f.severity == FindingSeverity::kWarning) pm.warnings = true;
      if (f.severity == FindingSeverity::kModelRejected &&
          pm.first_rejection.empty()) {
        pm.first_rejection = "seed " + std::to_string(seed) + ": [" + f.set +
                             " " + f.station + "] " + f.check + ": " +
                             f.message;
      }
    }
    pm.warnings = pm.warnings && !pm.model_rejected;
    for (const SetResult& s : r.sets) {
      if (!s.ok) {
        pm.failures.push_back("seed " + std::to_string(seed) + ", set " +
                              s.name + ": " + s.error);
        continue;
      }
      ++pm.sets_processed;
      const auto it = true_by_set.find(s.name);
      const std::size_t n_true = it == true_by_set.end() ? 0 : it->second.size();
      if (n_true != s.transfers.size()) {
        pm.failures.push_back("seed " + std::to_string(seed) + ", set " +
                              s.name + ": " +
                              std::to_string(s.transfers.size()) +
                              " transfers found, " + std::to_string(n_true) +
                              " simulated");
        continue;
      }
      bool matched = true;
      for (std::size_t k = 0; k < n_true; ++k) {
        const TrueTransfer& tt = *it->second[k];
        const TransferResult& te = s.transfers[k];
        if (tt.from != te.from || tt.to != te.to) {
          pm.failures.push_back("seed " + std::to_string(seed) + ", set " +
                                s.name + ": transfer " + te.from + "->" +
                                te.to + " where " + tt.from + "->" + tt.to +
                                " was simulated");
          matched = false;
          continue;
        }
        pm.errors_mgon.push_back(RadToMgon(AngleDifferenceRad(
            te.orientation_offset_rad, tt.orientation_offset_rad)));
        pm.directions.emplace_back(te.from, te.to);
        pm.sigma_mgon.push_back(RadToMgon(te.sigma_rad));
      }
      if (matched) ++pm.sets_matched;
    }
  }
  return out;
}

}  // namespace

ErrorStats ComputeErrorStats(const std::vector<double>& v) {
  ErrorStats s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean_mgon = sum / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - s.mean_mgon) * (x - s.mean_mgon);
    s.sd_mgon = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  return s;
}

namespace {

// The scratch folder of the runs: the given one (created if needed), else
// a fresh one under $TMPDIR (*own: remove it after).
fs::path MakeWorkFolder(const std::string& work_dir, bool* own) {
  fs::path work = work_dir;
  *own = false;
  if (work.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    std::string templ = std::string(tmp ? tmp : "/tmp") + "/azt_mc_XXXXXX";
    if (::mkdtemp(templ.data()) == nullptr) {
      throw InputError(templ, 0, "cannot create a scratch folder");
    }
    work = templ;
    *own = true;
  } else {
    std::error_code ec;
    fs::create_directories(work, ec);
    if (ec) throw InputError(work.string(), 0, "cannot create: " + ec.message());
  }
  return work;
}

// Every run on a pool of threads, run i with seed base + i in work/run<i>
// (removed after unless keep_files). Throws for the first run that failed
// to simulate: a simulation that fails fails for every seed.
std::vector<RunOutcome> RunAll(const Scenario& scenario,
                               const MonteCarloOptions& options,
                               std::uint64_t base_seed, const fs::path& work) {
  std::vector<RunOutcome> outcomes(options.runs);
  std::vector<std::string> run_errors(options.runs);
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  auto worker = [&]() {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= options.runs) return;
      const fs::path dir = work / ("run" + std::to_string(i));
      try {
        outcomes[i] = RunOne(scenario, options, base_seed + i, dir);
      } catch (const std::exception& e) {
        run_errors[i] = e.what();
      }
      if (!options.keep_files) {
        std::error_code ec;
        fs::remove_all(dir, ec);
      }
      const int d = ++done;
      if (options.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        options.progress(d, options.runs);
      }
    }
  };
  const int threads = std::max(1, std::min(options.threads, options.runs));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  for (int i = 0; i < options.runs; ++i) {
    if (!run_errors[i].empty()) {
      throw InputError(scenario.source_file, 0,
                       "Monte Carlo run " + std::to_string(i) + ": " +
                           run_errors[i]);
    }
  }
  return outcomes;
}

// Data snooping of method m over the runs (batch only).
void AddSnoopingStats(const std::vector<RunOutcome>& outcomes, std::size_t m,
                      MethodStats* ms) {
  for (const RunOutcome& o : outcomes) {
    const auto& sn = o.methods[m].snooping;
    if (!sn) continue;
    ms->snooping.push_back(*sn);
    if (sn->injected > 0) {
      ++ms->runs_with_gross_error;
      if (sn->detected == sn->injected) ++ms->runs_gross_error_removed;
    }
    if (sn->false_alarms > 0) ++ms->runs_with_false_alarm;
    ms->mean_w_tests += sn->w_tests;
    ms->mean_mdb_mgon += sn->mdb_mean_mgon;
  }
  if (!ms->snooping.empty()) {
    ms->mean_w_tests /= static_cast<double>(ms->snooping.size());
    ms->mean_mdb_mgon /= static_cast<double>(ms->snooping.size());
  }
}

// The statistics of method m: errors pooled and per direction (in the
// order first met), failures, model tests, data snooping.
MethodStats SummariseMethod(const std::vector<RunOutcome>& outcomes,
                            std::size_t m, Method method) {
  MethodStats ms;
  ms.method = method;
  std::vector<std::pair<std::string, std::string>> order;
  std::map<std::pair<std::string, std::string>, std::vector<double>> by_dir;
  std::map<std::pair<std::string, std::string>, double> sigma_by_dir;
  double sigma_sum = 0.0;
  for (const RunOutcome& o : outcomes) {
    const RunOutcome::PerMethod& pm = o.methods[m];
    for (std::size_t k = 0; k < pm.errors_mgon.size(); ++k) {
      ms.errors_mgon.push_back(pm.errors_mgon[k]);
      sigma_sum += pm.sigma_mgon[k];
      auto& v = by_dir[pm.directions[k]];
      if (v.empty()) order.push_back(pm.directions[k]);
      v.push_back(pm.errors_mgon[k]);
      sigma_by_dir[pm.directions[k]] += pm.sigma_mgon[k];
    }
    ms.failed_sets += static_cast<int>(pm.failures.size());
    ms.sets_simulated += o.sets_simulated;
    ms.sets_processed += pm.sets_processed;
    ms.sets_matched += pm.sets_matched;
    if (pm.processed) {
      ++ms.runs_processed;
      for (const std::string& check : pm.checks) ++ms.runs_with_check[check];
      if (pm.model_rejected) {
        ++ms.runs_model_rejected;
        if (ms.rejections.size() < 5) ms.rejections.push_back(pm.first_rejection);
      } else if (pm.warnings) {
        ++ms.runs_with_warnings;
      }
    }
    for (const std::string& f : pm.failures) {
      if (ms.failures.size() < 5) ms.failures.push_back(f);
    }
  }
  AddSnoopingStats(outcomes, m, &ms);
  ms.error = ComputeErrorStats(ms.errors_mgon);
  if (!ms.errors_mgon.empty()) {
    ms.mean_predicted_sigma_mgon =
        sigma_sum / static_cast<double>(ms.errors_mgon.size());
  }
  for (const auto& d : order) {
    DirectionErrorStats ds;
    ds.from = d.first;
    ds.to = d.second;
    ds.error = ComputeErrorStats(by_dir[d]);
    ds.mean_predicted_sigma_mgon =
        sigma_by_dir[d] / static_cast<double>(by_dir[d].size());
    ms.by_transfer.push_back(ds);
  }
  return ms;
}

}  // namespace

MonteCarloResult RunMonteCarlo(const Scenario& scenario,
                               const MonteCarloOptions& options) {
  if (options.runs < 1) {
    throw InputError(scenario.source_file, 0, "Monte Carlo needs >= 1 run");
  }
  const auto t_start = std::chrono::steady_clock::now();
  MonteCarloResult result;
  result.runs = options.runs;
  result.base_seed = options.seed.value_or(scenario.seed);
  bool own_work = false;
  const fs::path work = MakeWorkFolder(options.work_dir, &own_work);
  std::vector<RunOutcome> outcomes;
  try {
    outcomes = RunAll(scenario, options, result.base_seed, work);
  } catch (...) {
    if (own_work && !options.keep_files) {
      std::error_code ec;
      fs::remove_all(work, ec);
    }
    throw;
  }
  if (own_work && !options.keep_files) {
    std::error_code ec;
    fs::remove_all(work, ec);
  }
  for (std::size_t m = 0; m < options.methods.size(); ++m) {
    result.methods.push_back(
        SummariseMethod(outcomes, m, options.methods[m]));
  }
  result.wall_s = std::chrono::duration<double>(
                      std::chrono::steady_clock::now() - t_start)
                      .count();
  return result;
}

}  // namespace azt
