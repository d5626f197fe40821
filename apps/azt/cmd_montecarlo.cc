// azt montecarlo SCENARIO.yaml --runs N [--methods euler1d,euler3d]
//                [--threads K] [--seed S] [--json F] [--out DIR]
// A thin layer over sim/monte_carlo.h.
#include <gflags/gflags.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <string>
#include <thread>

#include "apps/azt/command.h"
#include "apps/azt/common_flags.h"
#include "apps/azt/plots.h"
#include "apps/azt/process_flags.h"
#include "estimator/batch/problem.h"
#include "io/atomic_file.h"
#include "io/text_format.h"
#include "models/angle.h"
#include "sim/monte_carlo.h"
#include "sim/scenario.h"

DEFINE_int32(runs, 20, "Number of Monte Carlo runs (simulate + process)");
DEFINE_string(methods, "euler1d,euler3d",
              "Comma-separated methods to process each run with");
DEFINE_int32(threads, 0, "Worker threads; 0: the hardware's concurrency");

namespace azt {
namespace cli {
namespace {

void DrawProgress(int done, int total) {
  constexpr int kWidth = 40;
  const int filled = total > 0 ? done * kWidth / total : kWidth;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "\rmonte carlo [%s] %d/%d", bar.c_str(), done, total);
  if (done >= total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

std::vector<Method> ParseMethods(const std::string& list) {
  std::vector<Method> methods;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    Method m;
    if (!ParseMethod(item, &m)) {
      throw UsageError{"--methods: unknown method '" + item +
                       "' (euler1d, euler3d, batch)"};
    }
    methods.push_back(m);
  }
  if (methods.empty()) throw UsageError{"--methods names no method"};
  return methods;
}

// Data snooping of the batch runs: detection of the injected gross errors
// and false alarms against 1 - (1 - alpha0)^n for n w-tests per run.
nlohmann::json SnoopingSummary(const MethodStats& m, std::ostream& out) {
  const double alpha0 = batch::BatchOptions().alpha0_snooping;
  double predicted = 0.0;
  for (const SnoopingRun& sr : m.snooping) {
    const int clean = sr.w_tests - sr.injected;
    predicted += 1.0 - std::pow(1.0 - alpha0, std::max(0, clean));
  }
  predicted /= static_cast<double>(m.snooping.size());
  const int n = static_cast<int>(m.snooping.size());
  out << StrPrintf("           data snooping (alpha0 %.3g): ", alpha0);
  if (m.runs_with_gross_error > 0) {
    out << StrPrintf("gross error removed in %d of %d runs; ",
                     m.runs_gross_error_removed, m.runs_with_gross_error);
  }
  out << StrPrintf(
      "false alarm in %d of %d runs (%.1f %%, predicted %.1f %% "
      "for %.0f w-tests); mean MDB %.2f mgon\n",
      m.runs_with_false_alarm, n, 100.0 * m.runs_with_false_alarm / n,
      100.0 * predicted, m.mean_w_tests, m.mean_mdb_mgon);
  return {{"runs", n},
          {"alpha0", alpha0},
          {"runs_with_gross_error", m.runs_with_gross_error},
          {"runs_gross_error_removed", m.runs_gross_error_removed},
          {"runs_with_false_alarm", m.runs_with_false_alarm},
          {"predicted_false_alarm_rate", predicted},
          {"mean_w_tests", m.mean_w_tests},
          {"mean_mdb_mgon", m.mean_mdb_mgon}};
}

// One method's lines of the report and its object under "methods" of the
// JSON (docs/results.md).
nlohmann::json MethodSummary(const MethodStats& m, std::ostream& out) {
  out << StrPrintf(
      "  %-8s pooled: n %d, mean %9.3f, SD %7.3f  (mean a priori "
      "sigma %.3f)\n",
      MethodName(m.method), m.error.count, m.error.mean_mgon, m.error.sd_mgon,
      m.mean_predicted_sigma_mgon);
  nlohmann::json jm;
  jm["error_mgon"] = {{"mean", m.error.mean_mgon},
                      {"sd", m.error.sd_mgon},
                      {"count", m.error.count}};
  nlohmann::json bt = nlohmann::json::array();
  for (const DirectionErrorStats& d : m.by_transfer) {
    out << StrPrintf(
        "           %s -> %s: n %d, mean %9.3f, SD %7.3f  (sigma %.3f)\n",
        d.from.c_str(), d.to.c_str(), d.error.count, d.error.mean_mgon,
        d.error.sd_mgon, d.mean_predicted_sigma_mgon);
    bt.push_back({{"from", d.from},
                  {"to", d.to},
                  {"mean", d.error.mean_mgon},
                  {"sd", d.error.sd_mgon},
                  {"count", d.error.count},
                  {"apriori_sigma_mgon", d.mean_predicted_sigma_mgon}});
  }
  jm["by_transfer"] = bt;
  jm["apriori_sigma_mgon"] = m.mean_predicted_sigma_mgon;
  // docs/results.md: for batch the sigma its covariance predicts per transfer.
  if (m.method == Method::kBatch) {
    jm["predicted_sigma_mgon"] = m.mean_predicted_sigma_mgon;
  }
  if (m.method == Method::kBatch && !m.snooping.empty()) {
    jm["snooping"] = SnoopingSummary(m, out);
  }
  // Model tests (docs/model-tests.md): runs rejected (exit status 3 of
  // azt process) and runs with warnings only; on clean data the status
  // is "ok" in about 1 - alpha_fw (5 %) of the runs.
  if (m.runs_processed > 0) {
    out << StrPrintf(
        "           model tests: ok in %d, warnings in %d, "
        "rejected (exit 3) in %d of %d runs\n",
        m.runs_processed - m.runs_with_warnings - m.runs_model_rejected,
        m.runs_with_warnings, m.runs_model_rejected, m.runs_processed);
    if (!m.rejections.empty()) {
      out << StrPrintf("           e.g. %s\n", m.rejections[0].c_str());
    }
    std::string checks;
    for (const auto& [check, runs] : m.runs_with_check) {
      checks += StrPrintf("%s%s %d", checks.empty() ? "" : ", ",
                          check.c_str(), runs);
    }
    if (!checks.empty()) {
      out << StrPrintf("           runs with findings, per check: %s\n",
                       checks.c_str());
    }
  }
  jm["model_tests"] = {{"runs", m.runs_processed},
                       {"runs_model_rejected", m.runs_model_rejected},
                       {"runs_with_warnings", m.runs_with_warnings},
                       {"runs_with_check", m.runs_with_check},
                       {"rejections", m.rejections}};
  out << StrPrintf(
      "           sets: %d simulated, %d processed, %d with every "
      "simulated transfer\n",
      m.sets_simulated, m.sets_processed, m.sets_matched);
  jm["sets"] = {{"simulated", m.sets_simulated},
                {"processed", m.sets_processed},
                {"matched", m.sets_matched}};
  jm["failed_sets"] = m.failed_sets;
  jm["failures"] = m.failures;
  if (m.failed_sets > 0) {
    out << StrPrintf("           %d set(s) failed, e.g. %s\n", m.failed_sets,
                     m.failures.empty() ? "" : m.failures[0].c_str());
  }
  return jm;
}

int RunMonteCarloCommand(const std::vector<std::string>& positional,
                         const Context& ctx) {
  if (positional.size() != 1) {
    throw UsageError{"'montecarlo' takes one SCENARIO.yaml"};
  }
  if (FLAGS_runs < 1) throw UsageError{"--runs must be >= 1"};
  if (FLAGS_threads < 0) throw UsageError{"--threads must be >= 0"};
  const ScenarioFlags flags = ScenarioFlagsFromFlags();
  MonteCarloOptions options;
  options.methods = ParseMethods(FLAGS_methods);
  const Scenario scenario = LoadScenario(positional[0]);
  options.runs = FLAGS_runs;
  options.threads = FLAGS_threads > 0
                        ? FLAGS_threads
                        : static_cast<int>(std::max(
                              1u, std::thread::hardware_concurrency()));
  if (flags.seed >= 0) options.seed = static_cast<std::uint64_t>(flags.seed);
  if (flags.sets > 0) options.sets = flags.sets;
  if (flags.gross_error_rad != 0.0) options.gross_error_rad = flags.gross_error_rad;
  options.process = ProcessOptionsFromFlags();
  if (StderrIsTerminal()) options.progress = &DrawProgress;
  const MonteCarloResult r = RunMonteCarlo(scenario, options);

  ctx.out << StrPrintf(
                 "Monte Carlo of '%s': %d runs, seeds %llu..%llu, %d "
                 "thread(s), %.1f s (%.2f runs/s)\n",
                 scenario.name.c_str(), r.runs,
                 static_cast<unsigned long long>(r.base_seed),
                 static_cast<unsigned long long>(r.base_seed + r.runs - 1),
                 options.threads, r.wall_s, r.runs / r.wall_s)
          << "orientation offset error (estimated - true), mgon:\n";
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["runs"] = r.runs;
  j["base_seed"] = r.base_seed;
  j["wall_s"] = r.wall_s;
  nlohmann::json methods = nlohmann::json::object();
  for (const MethodStats& m : r.methods) {
    methods[MethodName(m.method)] = MethodSummary(m, ctx.out);
  }
  j["methods"] = methods;
  if (!FLAGS_json.empty()) WriteFileAtomically(FLAGS_json, j.dump(2) + "\n");
  if (!FLAGS_out.empty()) {
    MakeOutputFolder(FLAGS_out);
    ReportPlots("montecarlo", FLAGS_out,
                WriteMonteCarloPlots(FLAGS_out, scenario.name, r), ctx.err);
  }
  return kExitOk;
}

}  // namespace

extern const Command kMonteCarloCommand = {
    "montecarlo",
    "montecarlo SCENARIO.yaml --runs N [--methods euler1d,euler3d] "
    "[--threads K] [--seed S] [--gross_error_mgon X] [--json F] [--out DIR]",
    "repeated simulate + process, statistics against truth",
    "Runs N times: simulate the scenario with seed S+i into a scratch folder\n"
    "(the same KVH CSV, TPS and campaign files 'azt simulate' writes), process\n"
    "them with each method exactly as 'azt process' would, and compare the\n"
    "orientation offsets with the simulation's truth. Prints and writes\n"
    "(docs/results.md) the mean and SD of the error pooled over all transfers and per\n"
    "direction. Reproducible: the result depends on the seed, not on the\n"
    "number of threads. --gross_error_mgon X adds X to one random reading per\n"
    "run; for batch the data-snooping detections and false alarms are counted.\n"
    "--out DIR: per method a histogram of the errors with the normal curves\n"
    "of the predicted sigma and of the empirical mean and SD\n"
    "(montecarlo_<method>.dat/.gp/.png/.svg).",
    {"runs", "methods", "threads", "seed", "sets", "gross_error_mgon", "json",
     "out",
     "outlier_threshold_deg_s", "lowpass_hz", "velocity_threshold_m_s",
     "rotation_threshold_deg_s", "min_static_s", "min_alignment_s"},
    &RunMonteCarloCommand};

}  // namespace cli
}  // namespace azt
