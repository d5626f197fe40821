// Axis remap of the IMU case (docs/conventions.md, campaign key imu.axes).
//
// imu.axes = [a, b, c] names, for case x, y and z in turn, the sensor axis
// (with sign) that points along it: a, b, c are each one of x, y, z, +x,
// -x, ... . The remap is the signed permutation matrix C_c_sensor with
//   v_c = C_c_sensor * v_sensor,   row i = sign_i * e_{axis_i}^T,
// so [x, -y, -z] turns a sensor mounted upside down about x into the case
// frame. A right-handed sensor must map onto the right-handed case frame:
// det(C_c_sensor) = +1; a remap with determinant -1 (a mirror) or a
// repeated axis is refused.
#ifndef AZT_IO_AXIS_REMAP_H_
#define AZT_IO_AXIS_REMAP_H_

#include <Eigen/Core>
#include <Eigen/LU>
#include <string>
#include <vector>

namespace azt {

// Parses the three axis names; on failure returns false and says why in
// *error (which entry, what was expected). Names are case-insensitive.
bool ParseAxisRemap(const std::vector<std::string>& axes,
                    Eigen::Matrix3d* C_c_sensor, std::string* error);

// The names of a remap matrix, e.g. "[x, -y, -z]" (for messages, reports).
std::string AxisRemapToString(const Eigen::Matrix3d& C_c_sensor);

}  // namespace azt

#endif  // AZT_IO_AXIS_REMAP_H_
