#include "apps/azt/process_flags.h"

#include "apps/azt/command.h"
#include "models/angle.h"

DEFINE_double(outlier_threshold_deg_s, 28.6479,
              "Outlier removal: largest change of the angular rate between "
              "subsequent epochs (deg/s, any axis); 0 disables");
DEFINE_double(lowpass_hz, 0.0,
              "Corner of the zero-phase 2nd-order Butterworth low-pass of the "
              "IMU channels (Hz); 0: no filter");
DEFINE_double(velocity_threshold_m_s, 0.05,
              "Motion detection: vertical velocity above which the platform "
              "moves (m/s)");
DEFINE_double(rotation_threshold_deg_s, 0.02,
              "Motion detection: 1 s mean angular rate above the earth rate "
              "at which the platform moves (deg/s)");
DEFINE_double(min_static_s, 5.0, "Shortest static period kept (s)");
DEFINE_double(min_alignment_s, 10.0,
              "Shortest first static period accepted for the alignment (s)");

namespace azt {
namespace cli {

ProcessOptions ProcessOptionsFromFlags() {
  auto positive = [](double v, const char* name) {
    if (!(v >= 0.0)) {
      throw UsageError{std::string("--") + name + " must be >= 0"};
    }
    return v;
  };
  ProcessOptions o;
  o.preprocess.max_rate_step_rad_s = DegToRad(
      positive(FLAGS_outlier_threshold_deg_s, "outlier_threshold_deg_s"));
  o.preprocess.lowpass_corner_hz = positive(FLAGS_lowpass_hz, "lowpass_hz");
  o.motion.velocity_threshold_m_s =
      positive(FLAGS_velocity_threshold_m_s, "velocity_threshold_m_s");
  o.motion.rotation_threshold_rad_s = DegToRad(
      positive(FLAGS_rotation_threshold_deg_s, "rotation_threshold_deg_s"));
  o.motion.min_static_s = positive(FLAGS_min_static_s, "min_static_s");
  o.min_alignment_s = positive(FLAGS_min_alignment_s, "min_alignment_s");
  return o;
}

}  // namespace cli
}  // namespace azt
