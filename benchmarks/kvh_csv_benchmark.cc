// Speed of the KVH CSV reader (io/kvh_csv.h) on a generated 1 M-row log in
// the canonical form, beside `wc -l` on the same file as the floor (a
// reader must at least find every line). Figures: benchmarks/README.md.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "io/kvh_csv.h"
#include "io/log_writer.h"

namespace {

constexpr long kRows = 1000000;
constexpr double kRateHz = 1000.0;

// The benchmark file, written once per run (the writer is not measured).
const std::string& BenchmarkFile() {
  static const std::string path = [] {
    const std::string p =
        "/tmp/azt_kvh_csv_benchmark_" + std::to_string(::getpid()) + ".csv";
    azt::KvhCsvWriter writer(p, kRateHz);
    std::mt19937 rng(42);
    std::normal_distribution<double> gyro(0.0, 1e-4);   // rad/s, ~ARW noise
    std::normal_distribution<double> accel(0.0, 1e-3);  // m/s^2
    azt::ImuSample s;
    s.temperature_c = 31.5f;
    s.status = azt::kKvhStatusValid;
    for (long i = 0; i < kRows; ++i) {
      s.time_s = i / kRateHz;
      s.omega_ib_c_rad_s = Eigen::Vector3d(gyro(rng), gyro(rng), gyro(rng));
      s.f_ib_c_m_s2 =
          Eigen::Vector3d(accel(rng), accel(rng), 9.80665 + accel(rng));
      writer.Write(s);
    }
    writer.Commit();
    std::atexit([] { std::remove(BenchmarkFile().c_str()); });
    return p;
  }();
  return path;
}

long FileBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  return static_cast<long>(f.tellg());
}

// Wall time per row in ns: the counter's value divided by the time, then
// inverted (kIsRate | kInvert), with 1e-9 turning s into ns.
// (printed with an "s" suffix by Google Benchmark; the value is in ns).
void SetNsPerRow(benchmark::State& state) {
  state.counters["ns_per_row"] = benchmark::Counter(
      1e-9 * static_cast<double>(kRows) * state.iterations(),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_ReadKvhCsv(benchmark::State& state) {
  const std::string& path = BenchmarkFile();
  for (auto _ : state) {
    azt::ImuLog log = azt::ReadKvhCsv(path);
    benchmark::DoNotOptimize(log.samples.data());
    if (static_cast<long>(log.samples.size()) != kRows) {
      state.SkipWithError("wrong row count");
    }
  }
  state.SetBytesProcessed(state.iterations() * FileBytes(path));
  SetNsPerRow(state);
}

// Streaming only (no sample vector): the cost of parsing alone.
void BM_KvhCsvReaderStream(benchmark::State& state) {
  const std::string& path = BenchmarkFile();
  for (auto _ : state) {
    azt::KvhCsvReader reader;
    reader.Open(path);
    azt::ImuSample s;
    long n = 0;
    while (reader.Next(&s)) ++n;
    benchmark::DoNotOptimize(n);
  }
  state.SetBytesProcessed(state.iterations() * FileBytes(path));
  SetNsPerRow(state);
}

// The floor: `wc -l` on the same (cached) file, through the shell.
void BM_WcL(benchmark::State& state) {
  const std::string& path = BenchmarkFile();
  const std::string cmd = "wc -l '" + path + "' > /dev/null";
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) state.SkipWithError("wc -l failed");
  }
  state.SetBytesProcessed(state.iterations() * FileBytes(path));
  SetNsPerRow(state);
}

// The same floor in process (what wc -l does: read in blocks, count the
// newlines with memchr), so that its CPU time can be compared directly.
void BM_LineScan(benchmark::State& state) {
  const std::string& path = BenchmarkFile();
  std::vector<char> buf(4u << 20);
  for (auto _ : state) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    long lines = 0;
    size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) {
      const char* p = buf.data();
      const char* e = p + n;
      while ((p = static_cast<const char*>(std::memchr(p, '\n', e - p))) != nullptr) {
        ++lines;
        ++p;
      }
    }
    std::fclose(f);
    benchmark::DoNotOptimize(lines);
  }
  state.SetBytesProcessed(state.iterations() * FileBytes(path));
  SetNsPerRow(state);
}

}  // namespace

BENCHMARK(BM_ReadKvhCsv)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_KvhCsvReaderStream)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WcL)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LineScan)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
