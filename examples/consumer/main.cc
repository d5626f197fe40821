// Uses the installed azt models: the autocollimation azimuth of a level
// platform heading 50 gon with an IMU-to-GAP1 offset of 100 gon.
#include <cstdio>

#include "models/ac_observation.h"
#include "models/angle.h"
#include "models/earth.h"
#include "models/rotation.h"

int main() {
  const Eigen::Matrix3d C_n_b =
      azt::EulerToRotation(0.0, 0.0, azt::GonToRad(50.0));
  double azimuth_rad = 0.0;
  if (!azt::AutocollimationAzimuth(C_n_b, azt::GonToRad(100.0), 0.0,
                                   azt::GonToRad(100.0), &azimuth_rad)) {
    return 1;
  }
  const double g = azt::NormalGravityMPerS2(azt::DegToRad(47.408), 560.0);
  std::printf("AC azimuth %.5f gon, normal gravity %.5f m/s^2\n",
              azt::RadToGon(azimuth_rad), g);
  return azt::RadToGon(azimuth_rad) > 149.99999 ? 0 : 1;
}
