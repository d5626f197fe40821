// Speed of the KVH CSV reader (io/kvh_csv.h) on generated 1 M-row logs in
// the canonical form and in exponent form, beside `wc -l` on the same file as the floor (a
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

// Writes the exponent-form log: "%.9e" gyro (deg/s) and accelerometer (g)
// values as loggers write them, every 13th value "-0.000000000e+00", every
// 17th row with 17-digit mantissas, every 29th in fixed notation with 20
// decimals (the same mix as benchmarks/make_kvh_csv.py).
void WriteExponentLog(const std::string& p) {
  std::FILE* f = std::fopen(p.c_str(), "w");
  std::fprintf(f,
               "KVH 1750 IMU\nData rate (Hz): 1000\nRotation format: RATE\n"
               "Time (s),Sequence,Gyro X (deg/s),Gyro Y (deg/s),Gyro Z "
               "(deg/s),Accel X (g),Accel Y (g),Accel Z (g),Temperature "
               "(C),Status\n");
  std::mt19937 rng(42);
  std::normal_distribution<double> gyro(0.0, 5e-3), accel(0.0, 1e-4);
  long k = 0;
  for (long i = 0; i < kRows; ++i) {
    const double v[6] = {gyro(rng),  gyro(rng),  4e-3 + gyro(rng),
                         accel(rng), accel(rng), 1.0 + accel(rng)};
    const char* fmt = i % 17 == 0 ? "%.16e" : i % 29 == 0 ? "%.20f" : "%.9e";
    std::fprintf(f, "%.6f,%ld", static_cast<double>(i) / kRateHz, i % 128);
    for (const double x : v) {
      std::fputc(',', f);
      if (++k % 13 == 0) {
        std::fputs("-0.000000000e+00", f);
      } else {
        std::fprintf(f, fmt, x);
      }
    }
    std::fputs(",31.50,119\n", f);
  }
  std::fclose(f);
}

// The benchmark files, written once per run (the writers are not
// measured): form 0 the canonical fixed-decimal log of KvhCsvWriter, form
// 1 the exponent-form log above.
const std::string& BenchmarkFile(int form = 0) {
  static const std::string paths[2] = {
      [] {
        const std::string p = "/tmp/azt_kvh_csv_benchmark_" +
                              std::to_string(::getpid()) + ".csv";
        azt::KvhCsvWriter writer(p, kRateHz);
        std::mt19937 rng(42);
        std::normal_distribution<double> gyro(0.0, 1e-4);  // rad/s
        std::normal_distribution<double> accel(0.0, 1e-3);  // m/s^2
        azt::ImuSample s;
        s.temperature_c = 31.5f;
        s.status = azt::kKvhStatusValid;
        for (long i = 0; i < kRows; ++i) {
          s.time_s = i / kRateHz;
          s.omega_ib_c_rad_s =
              Eigen::Vector3d(gyro(rng), gyro(rng), gyro(rng));
          s.f_ib_c_m_s2 =
              Eigen::Vector3d(accel(rng), accel(rng), 9.80665 + accel(rng));
          writer.Write(s);
        }
        writer.Commit();
        return p;
      }(),
      [] {
        const std::string p = "/tmp/azt_kvh_csv_benchmark_exp_" +
                              std::to_string(::getpid()) + ".csv";
        WriteExponentLog(p);
        std::atexit([] {
          std::remove(BenchmarkFile(0).c_str());
          std::remove(BenchmarkFile(1).c_str());
        });
        return p;
      }()};
  return paths[form];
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

// ReadKvhCsv (two parts on two threads for these files), then the same in
// one pass; argument: the file form (0 fixed decimals, 1 exponent form).
void BM_ReadKvhCsv(benchmark::State& state) {
  const std::string& path = BenchmarkFile(static_cast<int>(state.range(0)));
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

void BM_ReadKvhCsvOnePass(benchmark::State& state) {
  const std::string& path = BenchmarkFile(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    azt::ImuLog log = azt::ReadKvhCsvInParts(path, azt::ImuReadOptions(), 0.5,
                                             ~size_t{0});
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
  const std::string& path = BenchmarkFile(static_cast<int>(state.range(0)));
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
  const std::string& path = BenchmarkFile(static_cast<int>(state.range(0)));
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
  const std::string& path = BenchmarkFile(static_cast<int>(state.range(0)));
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

BENCHMARK(BM_ReadKvhCsv)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadKvhCsvOnePass)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_KvhCsvReaderStream)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WcL)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LineScan)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
