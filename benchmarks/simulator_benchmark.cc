// Simulated samples per second: the true trajectory alone, the IMU error
// generator alone (Gauss-Markov and flicker bias instability), and the whole
// simulator on the vertical-shaft scenario with and without writing the
// KVH CSV and TPS files. Figures: benchmarks/README.md.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "sim/imu_errors.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "sim/trajectory.h"

namespace azt {
namespace {

Scenario VerticalShaft() {
  return LoadScenario(std::string(AZT_SOURCE_DIR) +
                      "/examples/scenarios/vertical_shaft.yaml");
}

void BM_TrajectoryState(benchmark::State& state) {
  const Scenario s = VerticalShaft();
  const Trajectory traj(s);
  std::size_t k = 0;
  for (auto _ : state) {
    // Sample times of the moving part (72 s .. 102 s) and the rest.
    const TrajectoryState x = traj.At(traj.SampleTime(k));
    benchmark::DoNotOptimize(x.omega_ib_c_rad_s);
    k = (k + 1) % traj.num_samples();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TrajectoryState);

void BM_ImuErrors(benchmark::State& state) {
  Scenario s = VerticalShaft();
  if (state.range(0) == 0)
    s.imu.model.bias_correlation_time_s = 0.0;  // flicker
  ImuErrorGenerator gen(s.imu, s.rate_hz, 1, 0, true);
  const Eigen::Vector3d w(1e-5, 2e-5, 3e-5), f(0.0, 0.0, 9.8);
  Eigen::Vector3d wo, fo;
  for (auto _ : state) {
    gen.Apply(w, f, false, &wo, &fo);
    benchmark::DoNotOptimize(wo);
    benchmark::DoNotOptimize(fo);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(state.range(0) == 0 ? "flicker (19 GM terms/axis)"
                                     : "Gauss-Markov");
}
BENCHMARK(BM_ImuErrors)->Arg(1)->Arg(0);

void BM_Simulate(benchmark::State& state) {
  const Scenario s = VerticalShaft();
  SimulationOptions opt;
  opt.sets = 1;
  opt.write_files = state.range(0) != 0;
  opt.out_dir =
      (std::filesystem::temp_directory_path() / "azt_sim_benchmark").string();
  long samples = 0;
  for (auto _ : state) {
    const SimulationResult r = Simulate(s, opt);
    samples += r.total_samples;
  }
  state.SetItemsProcessed(samples);
  state.SetLabel(opt.write_files ? "vertical shaft, with CSV + TPS files"
                                 : "vertical shaft, in memory (no files)");
  if (opt.write_files) std::filesystem::remove_all(opt.out_dir);
}
BENCHMARK(BM_Simulate)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace azt

BENCHMARK_MAIN();
