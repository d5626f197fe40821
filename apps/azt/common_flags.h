// Options shared by several azt verbs; each is DEFINEd once, in
// common_flags.cc, and listed in the Command::flags of the verbs that take it.
#ifndef AZT_APPS_AZT_COMMON_FLAGS_H_
#define AZT_APPS_AZT_COMMON_FLAGS_H_

#include <gflags/gflags.h>

#include <cstdint>

// Path of the machine-readable result (docs/results.md); empty: none. Written
// atomically, and never when the input is bad.
DECLARE_string(json);
// Output folder (simulate, process, allan, montecarlo) or file
// (calibrate); empty: none.
DECLARE_string(out);
// Random seed (simulate, montecarlo); -1: the scenario's own seed.
DECLARE_int64(seed);
// Number of sets (simulate, montecarlo, plan); 0: the scenario's count.
DECLARE_int32(sets);
// A gross error added to one reading drawn at random (simulate,
// montecarlo), mgon; 0: none.
DECLARE_double(gross_error_mgon);

namespace azt {
namespace cli {

// --seed, --sets and --gross_error_mgon, checked (UsageError when out of
// range); a field left at its "not given" value keeps the scenario's.
struct ScenarioFlags {
  std::int64_t seed = -1;        // -1: the scenario's seed
  int sets = 0;                  // 0: the scenario's count
  double gross_error_rad = 0.0;  // 0: none
};
// Checks --sets alone (plan takes no seed and no gross error).
int SetsFromFlags();
ScenarioFlags ScenarioFlagsFromFlags();

}  // namespace cli
}  // namespace azt

#endif  // AZT_APPS_AZT_COMMON_FLAGS_H_
