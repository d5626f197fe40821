// Options shared by several azt verbs; each is DEFINEd once, in
// common_flags.cc, and listed in the Command::flags of the verbs that take it.
#ifndef AZT_APPS_AZT_COMMON_FLAGS_H_
#define AZT_APPS_AZT_COMMON_FLAGS_H_

#include <gflags/gflags.h>

// Path of the machine-readable result (docs/results.md); empty: none. Written
// atomically, and never when the input is bad.
DECLARE_string(json);
// Output folder (simulate, process, allan, montecarlo) or file
// (calibrate); empty: none.
DECLARE_string(out);
// Random seed (simulate, montecarlo); -1: the scenario's own seed.
DECLARE_int64(seed);

#endif  // AZT_APPS_AZT_COMMON_FLAGS_H_
