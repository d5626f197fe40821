#include "io/axis_remap.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace azt {

bool ParseAxisRemap(const std::vector<std::string>& axes,
                    Eigen::Matrix3d* C_c_sensor, std::string* error) {
  static const char* const kCaseAxis[3] = {"x", "y", "z"};
  if (axes.size() != 3) {
    *error = "imu.axes needs 3 entries (for case x, y, z), got " +
             std::to_string(axes.size());
    return false;
  }
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  int used_by[3] = {-1, -1, -1};
  for (int i = 0; i < 3; ++i) {
    std::string name = axes[i];
    name.erase(
        std::remove_if(name.begin(), name.end(),
                       [](unsigned char ch) { return std::isspace(ch); }),
        name.end());
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char ch) { return std::tolower(ch); });
    double sign = 1.0;
    if (!name.empty() && (name[0] == '-' || name[0] == '+')) {
      sign = name[0] == '-' ? -1.0 : 1.0;
      name.erase(0, 1);
    }
    if (name.size() != 1 || name[0] < 'x' || name[0] > 'z') {
      *error = "imu.axes entry " + std::to_string(i + 1) + " (case " +
               kCaseAxis[i] + ") is '" + axes[i] +
               "'; expected one of x, y, z with optional sign, e.g. -y";
      return false;
    }
    const int axis = name[0] - 'x';
    if (used_by[axis] >= 0) {
      *error = std::string("imu.axes names sensor axis ") + kCaseAxis[axis] +
               " twice (for case " + kCaseAxis[used_by[axis]] + " and " +
               kCaseAxis[i] + "); each sensor axis must appear once";
      return false;
    }
    used_by[axis] = i;
    C(i, axis) = sign;
  }
  if (C.determinant() < 0.0) {
    *error = "imu.axes " + AxisRemapToString(C) +
             " is left-handed (determinant -1): a mirror cannot map the "
             "right-handed sensor axes onto the case frame; flip the sign of "
             "one axis";
    return false;
  }
  *C_c_sensor = C;
  return true;
}

std::string AxisRemapToString(const Eigen::Matrix3d& C_c_sensor) {
  std::string s = "[";
  for (int i = 0; i < 3; ++i) {
    if (i > 0) s += ", ";
    for (int j = 0; j < 3; ++j) {
      if (C_c_sensor(i, j) != 0.0) {
        if (C_c_sensor(i, j) < 0.0) s += "-";
        s += static_cast<char>('x' + j);
      }
    }
  }
  return s + "]";
}

}  // namespace azt
