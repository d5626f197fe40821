#include "apps/azt/common_flags.h"

#include <cmath>

#include "apps/azt/command.h"
#include "models/angle.h"

DEFINE_string(json, "",
              "Write the machine-readable result (docs/results.md) to this file, "
              "atomically; nothing is written for bad input");
DEFINE_string(out, "",
              "Output: a folder for simulate, process, allan and montecarlo "
              "(created if needed; the last three put their plots there), a "
              "file for calibrate");
DEFINE_int64(seed, -1, "Random seed; -1: the scenario's seed");
DEFINE_int32(sets, 0, "Number of sets; 0: the scenario's count");
DEFINE_double(gross_error_mgon, 0.0,
              "Adds this gross error (mgon) to the Hz of one reading drawn at "
              "random from all sets (recorded in truth.json gross_errors); "
              "0: none");

namespace azt {
namespace cli {

int SetsFromFlags() {
  if (FLAGS_sets < 0 || FLAGS_sets > 99) {
    throw UsageError{"--sets must be from 1 to 99"};
  }
  return FLAGS_sets;
}

ScenarioFlags ScenarioFlagsFromFlags() {
  if (FLAGS_seed < -1) throw UsageError{"--seed must be >= 0"};
  ScenarioFlags f;
  f.seed = FLAGS_seed;
  f.sets = SetsFromFlags();
  if (!std::isfinite(FLAGS_gross_error_mgon) ||
      std::fabs(FLAGS_gross_error_mgon) >= 1e6) {
    throw UsageError{"--gross_error_mgon must be finite, |x| < 1e6"};
  }
  f.gross_error_rad = MgonToRad(FLAGS_gross_error_mgon);
  return f;
}

}  // namespace cli
}  // namespace azt
