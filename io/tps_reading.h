// One total-station reading on the GAP1 in autocollimation, reduced to
// face I (docs/conventions.md: Hz_II - 200 gon, 400 gon - V_II).
#ifndef AZT_IO_TPS_READING_H_
#define AZT_IO_TPS_READING_H_

#include <string>

namespace azt {

struct TpsReading {
  std::string station;
  double time_s = 0.0;  // IMU time scale, before tps_time_offset_s; NaN
                        // when the file gives none (GSI without WI 560)
  double hz_rad = 0.0;         // face I, in [0, 2 pi)
  double v_rad = 0.5 * 3.14159265358979323846;  // zenith angle, face I
  int face = 1;                // face as read (1 or 2), before reduction
  int period = 0;              // 1-based static period if the file says so
  std::string source_file;     // where it came from, for messages
  int source_line = 0;
};

}  // namespace azt

#endif  // AZT_IO_TPS_READING_H_
