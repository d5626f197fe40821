#include "apps/azt/common_flags.h"

DEFINE_string(json, "",
              "Write the machine-readable result (docs/results.md) to this file, "
              "atomically; nothing is written for bad input");
DEFINE_string(out, "",
              "Output: a folder for simulate, process, allan and montecarlo "
              "(created if needed; the last three put their plots there), a "
              "file for calibrate");
DEFINE_int64(seed, -1, "Random seed; -1: the scenario's seed");
