// Speed of `azt process` (estimator/campaign_processing.h) on a 10-set
// vertical-shaft campaign at 250 Hz written by the simulator, beside the
// time to only read the same files (campaign + IMU logs + TPS files), and
// the Monte Carlo rate (simulate + process of one set per run).
// Figures: benchmarks/README.md.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "estimator/campaign_processing.h"
#include "io/campaign.h"
#include "io/kvh_csv.h"
#include "sim/monte_carlo.h"
#include "sim/scenario.h"
#include "sim/simulator.h"

namespace {

std::string ScenarioPath() {
  return std::string(AZT_SOURCE_DIR) + "/examples/scenarios/vertical_shaft.yaml";
}

// The campaign, simulated once per benchmark run (not measured).
const std::string& CampaignFile() {
  static const std::string path = [] {
    const std::string dir =
        "/tmp/azt_process_benchmark_" + std::to_string(::getpid());
    azt::SimulationOptions o;
    o.out_dir = dir;
    o.sets = 10;
    azt::Simulate(azt::LoadScenario(ScenarioPath()), o);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(
          std::filesystem::path(CampaignFile()).parent_path(), ec);
    });
    return dir + "/campaign.yaml";
  }();
  return path;
}

// Reading only: the campaign (which reads the TPS files) and every log.
void BM_ReadOnly(benchmark::State& state) {
  const std::string& file = CampaignFile();
  long samples = 0;
  for (auto _ : state) {
    const azt::Campaign c = azt::LoadCampaign(file);
    samples = 0;
    for (const azt::SetSpec& s : c.sets) {
      const azt::ImuLog log = azt::ReadKvhCsv(s.imu_path, c.ImuOptions());
      samples += static_cast<long>(log.samples.size());
    }
    benchmark::DoNotOptimize(samples);
  }
  state.counters["samples"] = static_cast<double>(samples);
  state.SetItemsProcessed(state.iterations() * samples);
}
BENCHMARK(BM_ReadOnly)->Unit(benchmark::kMillisecond);

void BM_Process(benchmark::State& state) {
  const std::string& file = CampaignFile();
  azt::CampaignProcessOptions o;
  o.method = state.range(0) == 1 ? azt::Method::kEuler1d : azt::Method::kEuler3d;
  long samples = 0;
  for (auto _ : state) {
    const azt::ProcessResult r = azt::ProcessCampaignFile(file, o);
    samples = 0;
    for (const azt::SetResult& s : r.sets) samples += static_cast<long>(s.samples);
    benchmark::DoNotOptimize(r.transfers.data());
  }
  state.SetLabel(azt::MethodName(*o.method));
  state.SetItemsProcessed(state.iterations() * samples);
}
BENCHMARK(BM_Process)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);

// One Monte Carlo run = simulate one set to files + process it with
// euler1d and euler3d; items/s = runs per second on one thread.
void BM_MonteCarloRun(benchmark::State& state) {
  const azt::Scenario s = azt::LoadScenario(ScenarioPath());
  azt::MonteCarloOptions o;
  o.runs = 4;
  o.sets = 1;
  o.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const azt::MonteCarloResult r = azt::RunMonteCarlo(s, o);
    benchmark::DoNotOptimize(r.methods.data());
  }
  state.SetItemsProcessed(state.iterations() * o.runs);
}
BENCHMARK(BM_MonteCarloRun)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
