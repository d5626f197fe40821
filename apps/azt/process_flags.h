// Processing options shared by `azt process` and `azt montecarlo`
// (gflags, defined once in process_flags.cc).
#ifndef AZT_APPS_AZT_PROCESS_FLAGS_H_
#define AZT_APPS_AZT_PROCESS_FLAGS_H_

#include <gflags/gflags.h>

#include "estimator/pipeline.h"

DECLARE_double(outlier_threshold_deg_s);
DECLARE_double(lowpass_hz);
DECLARE_double(velocity_threshold_m_s);
DECLARE_double(rotation_threshold_deg_s);
DECLARE_double(min_static_s);
DECLARE_double(min_alignment_s);

namespace azt {
namespace cli {

// ProcessOptions from the flags above (method left at its default).
ProcessOptions ProcessOptionsFromFlags();

}  // namespace cli
}  // namespace azt

#endif  // AZT_APPS_AZT_PROCESS_FLAGS_H_
