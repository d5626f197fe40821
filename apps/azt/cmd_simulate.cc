// azt simulate SCENARIO.yaml --out DIR [--seed N] [--sets N]
//              [--gross_error_mgon X] (docs/commands.md, 6).
#include <gflags/gflags.h>

#include <cmath>
#include <cstdio>

#include "apps/azt/command.h"
#include "apps/azt/common_flags.h"
#include "models/angle.h"
#include "sim/mistakes.h"
#include "sim/scenario.h"
#include "sim/simulator.h"

// --out, --seed, --sets and --gross_error_mgon are shared with other verbs
// (common_flags.h).

namespace azt {
namespace cli {
namespace {

// A one-line progress bar on stderr (only used when it is a terminal).
void DrawProgress(double fraction) {
  constexpr int kWidth = 40;
  const int filled = static_cast<int>(fraction * kWidth + 0.5);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "\rsimulating [%s] %3d%%", bar.c_str(),
               static_cast<int>(fraction * 100.0 + 0.5));
  if (fraction >= 1.0) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

int RunSimulate(const std::vector<std::string>& positional,
                const Context& ctx) {
  if (positional.size() != 1) {
    throw UsageError{"'simulate' takes exactly one SCENARIO.yaml"};
  }
  if (FLAGS_out.empty()) throw UsageError{"--out DIR is required"};
  const ScenarioFlags flags = ScenarioFlagsFromFlags();
  const Scenario scenario = LoadScenario(positional[0]);
  SimulationOptions options;
  options.out_dir = FLAGS_out;
  if (flags.seed >= 0) options.seed = static_cast<std::uint64_t>(flags.seed);
  if (flags.sets > 0) options.sets = flags.sets;
  if (flags.gross_error_rad != 0.0) {
    options.random_gross_error_rad = flags.gross_error_rad;
  }
  if (StderrIsTerminal()) options.progress = &DrawProgress;
  const SimulationResult result = Simulate(scenario, options);
  ctx.out << "simulated " << result.sets.size() << " set(s), "
          << result.total_samples << " samples, seed " << result.seed << " -> "
          << FLAGS_out << "/campaign.yaml, truth.json\n";
  // The scenario's field mistakes, written into the files just made.
  for (const std::string& m : ApplyMistakes(scenario, FLAGS_out, result)) {
    ctx.out << "mistake: " << m << "\n";
  }
  for (const InjectedGrossError& g : result.gross_errors) {
    char line[256];
    std::snprintf(line, sizeof(line),
                  "gross error %+.3f mgon in %s, station %s, reading %d "
                  "(t = %.3f s)\n",
                  RadToMgon(g.hz_rad), g.set_name.c_str(), g.station.c_str(),
                  g.reading, g.time_s);
    ctx.out << line;
  }
  return kExitOk;
}

}  // namespace

extern const Command kSimulateCommand = {
    "simulate",
    "simulate SCENARIO.yaml --out DIR [--seed N] [--sets N] "
    "[--gross_error_mgon X]",
    "simulate IMU logs and TPS readings of a scenario",
    "Simulates the scenario (schema in sim/scenario.h and docs/commands.md):\n"
    "the true trajectory, the IMU output with its errors (paper 2.4) and the\n"
    "autocollimation readings. Writes into DIR, for each set, setNN_imu.csv\n"
    "(KVH CSV) and setNN_tps.txt, then campaign.yaml (ready for 'azt\n"
    "process') and truth.json (true orientations, transfers, drawn biases).\n"
    "The same seed gives the same bytes. --gross_error_mgon X adds X to one\n"
    "reading drawn from the seed (scenario key gross_errors: chosen ones).",
    {"out", "seed", "sets", "gross_error_mgon"},
    &RunSimulate};

}  // namespace cli
}  // namespace azt
