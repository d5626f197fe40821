// Field mistakes written into the files of a simulated campaign (scenario
// key `mistakes`, sim/scenario.h): each of the ordinary mistakes a survey
// crew makes once, so that `azt process` can be tested on it
// (estimator/plausibility.h, docs/plausibility.md). A post-processing step
// on the files the simulator wrote; the simulation itself (truth.json, the
// random streams) is unchanged.
//   gyro_units rad_s_as_deg_s  gyro columns hold rad/s under (deg/s)
//              deg_s_as_rad_s  gyro columns hold deg x 57.3 (deg/s read as
//                              if the header said rad/s)
//              delta_as_rate   gyro columns hold delta angles (deg per
//                              sample) under (deg/s)
//   accel_units m_s2_as_g      accelerations in m/s^2 under (g)
//   gyro_axis_flip x|y|z       that gyro column negated
//   tps_degrees                Hz and V written in degrees (x 0.9)
//   face_two_unreduced         face-II lines without V and face columns
//   mislabel                   a reading written with another station
#ifndef AZT_SIM_MISTAKES_H_
#define AZT_SIM_MISTAKES_H_

#include <string>
#include <vector>

#include "sim/scenario.h"
#include "sim/simulator.h"

namespace azt {

// Rewrites the files of `result` in out_dir as the scenario's mistakes say
// and returns one line per mistake written ("set01_tps.txt:7: BOTTOM
// written as TOP"). Throws InputError when a file cannot be read or a
// mislabelled reading does not exist.
std::vector<std::string> ApplyMistakes(const Scenario& scenario,
                                       const std::string& out_dir,
                                       const SimulationResult& result);

}  // namespace azt

#endif  // AZT_SIM_MISTAKES_H_
