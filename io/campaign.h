// Campaign file (docs/campaign.md): what was measured where, read from YAML and
// validated completely before any work starts. Values are kept in the
// file's units (gon, mgon, degrees, as the key names say); the processing
// pipeline turns them into the SI/radian CampaignData of the estimator.
//
// LoadCampaign refuses, each with an InputError naming the campaign file,
// the YAML line and column (1-based) and what was expected, in the words
// of io/yaml_check.h (docs/formats.md "Errors in YAML files"):
//   YAML syntax errors; unknown keys (the valid ones are listed), under
//   `processing` too; duplicate keys (with the line of the first);
//   missing required keys; values of the wrong type or out of range;
//   duplicate station or set names; a remap with
//   determinant -1; files that do not exist (paths are relative to the
//   campaign file) or are not of the kind expected; a GSI file without its
//   station; a station used by a TPS file but not listed under `stations`;
//   exclusions naming a set, station, file or line that does not exist, or
//   without a reason. A decimal comma (37,12345) is named as such.
// imu_to_gap1_offset_gon is required unless `calibration` names a file
// (then the file's delta is used; see estimator/campaign_processing.h for
// the precedence of written values over the calibration file).
// TPS files are small and are read here (their readings are kept in
// TpsFileSpec::readings); IMU logs are only checked to exist and to be logs.
#ifndef AZT_IO_CAMPAIGN_H_
#define AZT_IO_CAMPAIGN_H_

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "io/imu_log.h"
#include "io/method.h"
#include "io/tps_reading.h"
#include "models/earth.h"
#include "models/imu_error_model.h"

namespace azt {

struct StaticInterval {
  double t0_s = 0.0;
  double t1_s = 0.0;
};

struct TpsFileSpec {
  std::string path;             // resolved against the campaign's folder
  std::string path_as_written;  // as in the campaign, for messages
  std::string station;          // GSI: the station it belongs to; text: ""
  std::vector<int> periods;     // GSI only: 1-based period per reading
  bool gsi = false;
  std::vector<TpsReading> readings;  // face I, tps_time_offset_s not applied
  int yaml_line = 0;
};

struct SetSpec {
  std::string name;
  // Excluded by the campaign (a kSet Exclusion): nothing else is read.
  bool excluded = false;
  std::string imu_path;  // resolved
  std::vector<TpsFileSpec> tps;
  double tps_time_offset_s = 0.0;
  // nullopt: the processing default (ProcessingSpec::static_intervals).
  std::optional<std::vector<StaticInterval>> static_intervals;
  bool static_intervals_auto = false;  // the set says 'auto' explicitly
  int yaml_line = 0;
};

// The Hz circle reading, at a station's set-up, to a network point (a
// reference target): it turns the station orientation o into an azimuth,
// azimuth(station -> target) = o + hz (docs/campaign.md), which network adjustment
// software can use (`azt process --out`, estimator/report/network_export.h).
// One per station: further targets would give azimuths with the same o,
// perfectly correlated (a singular covariance matrix).
//   stations:
//     BOTTOM: {reference: {target: P12, hz_gon: 123.45670, sigma_mgon: 0.15,
//                          azimuth_gon: 187.65432, azimuth_sigma_mgon: 0.3}}
struct StationReference {
  std::string target;
  double hz_gon = 0.0;      // face I (reduced), [0, 400)
  double sigma_mgon = 0.0;  // pointing/reading sigma of hz; 0: exact
  int yaml_line = 0;
};

// Where the platform rests when a station reads it: geodetic coordinates,
// or east-north-up offsets in metres from the campaign site.
//   position: {latitude_deg: 47.41, longitude_deg: 8.50, height_m: 555}
//   position: {east_m: -500, north_m: 0, up_m: 2}
//   position: {easting_m: 2683000, northing_m: 1248000, height_m: 420}
// (grid coordinates in the campaign's declared projection, FrameSpec).
struct StationPositionSpec {
  bool geodetic = false;
  bool grid = false;  // easting_m / northing_m in FrameSpec's projection
  double latitude_deg = 0.0, longitude_deg = 0.0, height_m = 0.0;
  double east_m = 0.0, north_m = 0.0, up_m = 0.0;
  double easting_m = 0.0, northing_m = 0.0;
  int yaml_line = 0;
};

// The frame of the datum orientations and of the exported ones (campaign
// key `frame`, docs/campaign.md "Frames"; estimator/frame.h converts):
//   frame: {type: grid, projection: {utm_zone: 32}}
//   frame: {type: grid, projection: {central_meridian_deg: 9,
//           scale: 0.9996, false_easting_m: 500000, false_northing_m: 0}}
//   frame: {type: grid}          # every station: grid_convergence_gon
//   frame: {type: geodetic}
//   frame: {type: astronomic}    # every station: deflection_eta_arcsec
// A declared frame requires a position for every station.
struct FrameSpec {
  enum class Type { kNone, kGrid, kGeodetic, kAstronomic };
  Type type = Type::kNone;  // kNone: no `frame` key
  bool projection = false;  // grid: a transverse Mercator projection
  int utm_zone = 0;         // 0: the parameters below were written
  bool south = false;       // UTM hemisphere
  double central_meridian_deg = 0.0;
  double scale = 1.0;
  double false_easting_m = 0.0, false_northing_m = 0.0;
  int yaml_line = 0;
};
const char* FrameTypeName(FrameSpec::Type t);

struct StationSpec {
  std::string name;
  std::optional<double> orientation_gon;  // nullopt: unknown, estimated
  double sigma_mgon = 0.0;                // 0: fixed datum (when known)
  std::optional<StationReference> reference;  // for the network export
  // reference.azimuth_gon / azimuth_sigma_mgon: the azimuth station ->
  // target from the network's coordinates (true north at the station,
  // gon), when the user gives it: the processed orientation must then
  // satisfy o + hz = azimuth within the sigmas (estimator/plausibility.h,
  // CheckReferenceTargets). Kept beside StationReference, not in it.
  std::optional<double> reference_azimuth_gon;
  double reference_azimuth_sigma_mgon = 0.0;
  std::optional<StationPositionSpec> position;  // nullopt: at the site
  // frame grid without a projection: grid azimuth = geodetic azimuth -
  // grid_convergence (the bearing of grid north from true north).
  std::optional<double> grid_convergence_gon;
  // frame astronomic: the deflection of the vertical's prime-vertical
  // component eta (Laplace: astronomic - geodetic azimuth = eta tan(phi)).
  std::optional<double> deflection_eta_arcsec;
  int yaml_line = 0;
};

// What the user excludes from the processing, each with the reason given
// (listed in the report). Campaign key `exclude`, a list (docs/campaign.md):
//   exclude:
//     - {set: set04, reason: tripod knocked}                  # a whole set
//     - {set: set02, station: TOP, reason: prism fogged}      # its readings
//     - {reading: set03_tps.txt:7, reason: wrong target}      # file:line
//     - {set: set05, station: BOTTOM, time_s: 1734291012.4,
//        reason: double pointing}                             # station+time
//     - {set: set06, imu_time_s: [120.0, 135.5],
//        reason: someone leaned on the rail}                  # a log span
// An excluded set's files are not read at all (they may be broken or
// missing); an excluded file:line is skipped by the TPS reader (the line
// may be malformed). A reading by station and time is the one reading of
// that station in the set within kExcludeTimeToleranceS of time_s (on the
// TPS file's time scale, before tps_time_offset_s; for GSI the time of day
// in seconds, or "hh:mm:ss"). A log span [t0, t1] (IMU time) is not used as
// rest: static periods are cut to avoid it, and readings in it (after
// tps_time_offset_s) are dropped.
enum class ExclusionKind { kSet, kStation, kReading, kImuSpan };

// Half the 1 s resolution of GSI WI 560 times: a written time matches a
// reading when within it.
constexpr double kExcludeTimeToleranceS = 0.5;

struct Exclusion {
  ExclusionKind kind = ExclusionKind::kSet;
  std::string set;
  std::string station;  // kStation; kReading when given by station and time
  // kReading: the reading's file (resolved path, as written) and line; for
  // one given by station and time, the reading it matched.
  std::string file;
  std::string file_as_written;
  int line = 0;
  std::optional<double> time_s;  // kReading by station and time
  double t0_s = 0.0, t1_s = 0.0;  // kImuSpan
  std::string reason;
  int yaml_line = 0;
  // "set02_tps.txt:7", "set02, TOP at t = 45296 s", ... for the report.
  std::string Describe() const;
};

struct ProcessingSpec {
  Method method = Method::kBatch;
  bool method_given = false;  // processing.method written
  bool static_intervals_auto = true;
  std::vector<StaticInterval> static_intervals;  // when not auto
  // Gyro bias model of the batch adjustment: "auto", "constant" or
  // "gauss_markov"; empty when not given (the default: auto).
  std::string bias_drift;
  // Variance component estimation in the batch adjustment (AC readings
  // per station, IMU); false when not given.
  bool variance_components = false;
};

struct Campaign {
  std::string path;    // the campaign file
  std::string folder;  // paths in it are relative to this
  std::string name;
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;
  ImuErrorModel imu;
  double imu_rate_hz = 0.0;  // 0: not given
  RotationFormat rotation_format = RotationFormat::kRate;
  Eigen::Matrix3d C_c_sensor = Eigen::Matrix3d::Identity();  // imu.axes
  double ac_sigma_mgon = 0.5;                    // TS60 on GAP1 (paper)
  std::optional<double> imu_to_gap1_offset_gon;  // delta; nullopt: estimate
  std::optional<double> imu_to_gap1_tilt_mgon;   // epsilon; nullopt: estimate
  std::optional<std::string> calibration_path;   // resolved
  // Whether the keys were written (with a calibration file the offset may
  // be left out, and a written value takes precedence over the file's).
  bool imu_to_gap1_offset_given = false;
  bool imu_to_gap1_tilt_given = false;
  int calibration_line = 0;  // of the `calibration` key, for messages
  std::vector<StationSpec> stations;
  std::vector<SetSpec> sets;
  ProcessingSpec processing;
  std::vector<Exclusion> exclusions;  // in the campaign's order
  FrameSpec frame;

  GeodeticPosition site() const;  // radians
  // How the sets' IMU logs are to be read.
  ImuReadOptions ImuOptions() const;
  const StationSpec* FindStation(const std::string& name) const;
};

// Reads and validates; throws InputError.
Campaign LoadCampaign(const std::string& path);

}  // namespace azt

#endif  // AZT_IO_CAMPAIGN_H_
