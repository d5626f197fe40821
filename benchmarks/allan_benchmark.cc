// Overlapping Allan deviation of 18 M samples per axis (5 h at 1 kHz,
// 3 axes, octave tau grid: 24 taus, m = 1 ... 2^23), single thread.
// Compare with benchmarks/allan_numpy.py (same estimator, numpy);
// figures and how they were measured: benchmarks/README.md.
#include <benchmark/benchmark.h>

#include <random>

#include "estimator/noise/allan.h"

namespace azt {
namespace {

constexpr std::int64_t kSamples = 5 * 3600 * 1000;  // per axis
constexpr double kRateHz = 1000.0;

// White rate noise ARW 0.55 deg/h/sqrt(Hz) plus a bias, filled once.
const AllanAccumulator& Filled() {
  static const AllanAccumulator* acc = [] {
    auto* a = new AllanAccumulator(3);
    std::mt19937_64 rng(1);
    std::normal_distribution<double> g(0.0, 8.4e-5);  // rad/s per sample
    double w[3];
    for (std::int64_t i = 0; i < kSamples; ++i) {
      for (int k = 0; k < 3; ++k) w[k] = 1e-4 + g(rng);
      a->Add(w);
    }
    return a;
  }();
  return *acc;
}

void BM_AllanCompute18M(benchmark::State& state) {
  const AllanAccumulator& acc = Filled();
  AllanOptions options;  // octave grid, plus the 1-s bracket
  for (auto _ : state) {
    AllanResult r = acc.Compute(1.0 / kRateHz, options);
    benchmark::DoNotOptimize(r.axes[0].points.back().adev_deg_per_h);
  }
  state.counters["ns_per_sample"] = benchmark::Counter(
      double(kSamples), benchmark::Counter::kIsIterationInvariantRate |
                            benchmark::Counter::kInvert);
  state.counters["taus"] =
      double(AllanAveragingFactors(kSamples, 1.0 / kRateHz, options).size());
  state.counters["MB_kept"] = double(acc.MemoryBytes()) / 1e6;
}
BENCHMARK(BM_AllanCompute18M)->Unit(benchmark::kSecond)->Iterations(3);

void BM_AllanAccumulate(benchmark::State& state) {
  // Streaming cost of Add (3 axes), per sample.
  double w[3] = {1e-4, 2e-4, -3e-4};
  for (auto _ : state) {
    AllanAccumulator acc(3);
    for (int i = 0; i < 1000000; ++i) {
      w[i % 3] += 1e-9;
      acc.Add(w);
    }
    benchmark::DoNotOptimize(acc.samples());
  }
  state.counters["ns_per_sample"] =
      benchmark::Counter(1e6, benchmark::Counter::kIsIterationInvariantRate |
                                  benchmark::Counter::kInvert);
}
BENCHMARK(BM_AllanAccumulate)->Unit(benchmark::kMillisecond);

void BM_AllanAccumulateOneByOne(benchmark::State& state) {
  // The accumulation before issue 17: each sample appended to the three
  // sums one at a time (CumulativeSumSeries::Add), for comparison.
  double w[3] = {1e-4, 2e-4, -3e-4};
  for (auto _ : state) {
    CumulativeSumSeries series[3];
    for (int i = 0; i < 1000000; ++i) {
      w[i % 3] += 1e-9;
      for (int k = 0; k < 3; ++k) series[k].Add(w[k]);
    }
    benchmark::DoNotOptimize(series[0].samples());
  }
  state.counters["ns_per_sample"] =
      benchmark::Counter(1e6, benchmark::Counter::kIsIterationInvariantRate |
                                  benchmark::Counter::kInvert);
}
BENCHMARK(BM_AllanAccumulateOneByOne)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace azt

BENCHMARK_MAIN();
