// Plausibility of a set's inputs, checked after the static periods are
// found and the readings tied to them, before any estimate is made: the
// ordinary field mistakes (a gyro logged in rad/s under a deg/s header, Hz
// in degrees in a gon file, face-II readings not reduced, a reading
// labelled with the wrong station) caught with a message in the user's
// terms (file, line or time span, what was found, the likely cause and the
// fix). Documented for users in docs/plausibility.md.
//
// Each check either throws InputError (the evidence leaves no doubt and no
// estimate could be right: the set fails, `azt process` exits 1) or
// returns a Finding (kWarning: the result stands but deserves a look;
// kModelRejected: results are written, marked rejected, exit 3).
//
// At rest the gyro measures the earth rate only and the accelerometer the
// normal gravity only, whatever the attitude (paper 2.3.2):
//   |omega_ib_c| = omega_ie + bias + noise,
//   omega_ib_c . up_c = omega_ie sin(latitude) + bias . up_c + noise,
//   |f_ib_c| = gamma(latitude, height) + accel bias + noise,
// with up_c = f_ib_c / |f_ib_c|. The allowance for bias is the campaign's
// imu.bias_offset_deg_per_h (switch-on bound, uniform per axis, eq. 4) and
// imu.accel_bias_mg; the noise allowance follows from the ARW and the
// length of the rest.
#ifndef AZT_ESTIMATOR_PLAUSIBILITY_H_
#define AZT_ESTIMATOR_PLAUSIBILITY_H_

#include <string>
#include <vector>

#include "estimator/result.h"
#include "estimator/set_data.h"
#include "models/earth.h"
#include "models/imu_error_model.h"

namespace azt {

// What the checks of one set need from the campaign.
struct PlausibilityContext {
  GeodeticPosition site;  // radians, metres
  ImuErrorModel imu;
  double ac_sigma_rad = 0.0;
};

// The IMU at rest (units, axes) and the TPS readings of every rest (one
// station per rest, faces, degrees vs gon, spread). Throws InputError
// naming the file and line (TPS) or the file and time span (IMU); returns
// the findings of the milder cases.
std::vector<Finding> CheckSetPlausibility(const PlausibilityContext& context,
                                          const SetData& set);

// When no static period was found: the likely cause if the log's units are
// off (the mean specific force far from normal gravity: m/s^2 under a (g)
// header makes every sample look like motion), else "". A hint for the
// "no static period" error.
std::string NoRestCause(const PlausibilityContext& context, const SetData& set);

// The datum: at least one station must be known (orientation_gon given),
// else every orientation floats. Throws InputError(campaign_path,
// stations_line, ...) when none is.
void CheckDatum(const CampaignData& campaign, const std::string& campaign_path,
                int stations_line);

// After processing: every transfer between two different known stations
// tests the campaign's datum, z = (delta_o - (o_to - o_from)) / sigma with
// sigma^2 = sigma_transfer^2 + sigma_from^2 + sigma_to^2; |z| > 3.29
// (alpha = 0.001, two-sided) is reported as a warning.
std::vector<Finding> CheckKnownStationTransfers(const CampaignData& campaign,
                                                const ProcessResult& result);

// A station's reference target with the azimuth to it from the network's
// coordinates (campaign key stations.NAME.reference.azimuth_gon,
// docs/campaign.md): the network's own value for o + hz.
struct ReferenceAzimuth {
  std::string station, target;
  double hz_rad = 0.0, hz_sigma_rad = 0.0;
  double azimuth_rad = 0.0, azimuth_sigma_rad = 0.0;
  std::string where;  // campaign file:line of the reference
};

// After processing: every reference target with a network azimuth tests the
// station's orientation o against the network,
// z = (o + hz - azimuth) / sigma, sigma^2 = sigma_o^2 + sigma_hz^2 +
// sigma_azimuth^2 (sigma_o rescaled by the result's sigma_scale, sigma at
// least 0.01 mgon: the rounding of 5-decimal gon values); |z| > 3.29
// (alpha = 0.001, two-sided) is a warning (check "reference_target")
// naming the likely cause: a wrong target pointed at or its Hz not reduced
// to face I (misfit near 200 gon), a grid bearing given for an azimuth
// (meridian convergence), or the datum. A station not determined is skipped.
std::vector<Finding> CheckReferenceTargets(
    const std::vector<ReferenceAzimuth>& references,
    const ProcessResult& result);

}  // namespace azt

#endif  // AZT_ESTIMATOR_PLAUSIBILITY_H_
