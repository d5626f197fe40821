// Export of the batch adjustment's orientation results for network
// adjustment software (issue 6): the estimated station orientations (joint
// adjustment of all sets) and the per-ride orientation offsets (transfers)
// with their full covariance matrix,
//   (a) as a documented CSV file and a JSON file (covariance.csv/.json),
//   (b) as GNU Gama local XML (gama-local input: <azimuth> observations in
//       one <obs> cluster with a <cov-mat>),
//   (c) as a JAG3D flat observation file (directions whose group
//       orientation the user switches off, so that they act as azimuths).
//
// From orientation to azimuth. A station orientation o_j (docs/conventions.md:
// azimuth of a line of sight = Hz + o_j) is not an observation between two
// points; it becomes one when the station's Hz circle reading hz_T to a network
// point T is known:  azimuth(j -> T) = o_j + hz_T. The campaign gives that
// reading per station (io/campaign.h StationReference). Since hz_T is a
// reading with its own sigma s_T (independent of the IMU data),
//   Cov(az) = Cov(o) + diag(s_T^2).
// The azimuths are in the frame of the campaign's datum. Known stations,
// fixed or weighted, are the datum: never exported (their azimuth is the
// network's input, not an azt result), and the exported station
// covariance is conditional on them (BuildNetworkExport; the headers say
// so). Stations without a reference are left out of (b) and (c) with a
// note; (a) always holds every estimated, unknown orientation.
//
// Stations and transfers: both come from the same data (the stations from
// the joint adjustment, each transfer from its own ride with the set's
// first occupation as datum). Use one or the other in a network adjustment,
// never both (that would count the data twice); the cross covariances
// between the two groups are therefore not computed and written as 0.
//
// Units at this edge: values in gon, sigmas in mgon, the covariance in
// mgon^2 (CSV/JSON) or cc^2 = (0.1 mgon)^2 (Gama: "standard deviations
// and/or variances in centicentigons", GNU Gama manual, 2.1 Angular units;
// 1 mgon^2 = 100 cc^2). Numbers are printed with 12 significant digits
// (matrices) and 1e-9 gon (values), so that a file read back equals the
// adjustment's numbers to ~1e-12 relative.
#ifndef AZT_ESTIMATOR_REPORT_NETWORK_EXPORT_H_
#define AZT_ESTIMATOR_REPORT_NETWORK_EXPORT_H_

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "estimator/batch/problem.h"
#include "io/campaign.h"

namespace azt {

struct ExportParameter {
  enum class Kind { kStation, kTransfer };
  Kind kind = Kind::kStation;
  std::string name;           // "o_BOTTOM", "set01:TOP->BOTTOM"
  std::string station;        // kStation
  std::string set, from, to;  // kTransfer
  // Orientation [0, 2 pi) or orientation offset o_to - o_from (-pi, pi].
  double value_rad = 0.0;
  double sigma_rad = 0.0;
};

// A known station of the campaign (the datum): never exported as a result.
struct DatumStation {
  std::string station;
  double orientation_rad = 0.0;  // as given in the campaign
  double sigma_rad = 0.0;        // 0: fixed
};

struct NetworkExport {
  std::string campaign;  // campaign name, for the file headers
  double variance_factor = 0.0;
  std::vector<ExportParameter> parameters;  // stations, then transfers
  Eigen::MatrixXd covariance_rad2;          // in the order of parameters
  std::vector<DatumStation> datum;          // the known stations
  // false: the station covariance (and values) are conditional on the
  // datum, as if every known station were exact at its given value; true:
  // the weighted datum's sigma is included with the correlations that
  // follow (ExportOptions::include_datum_sigma).
  bool datum_sigma_included = false;
  // Which sigmas the covariance carries: "a-priori" (the campaign's noise
  // model), or "estimated components" (variance component estimation,
  // BatchOptions::variance_components: each group's a-priori variances
  // times its estimated factor); the header line says which factors.
  std::string sigma = "a-priori";
  std::string sigma_line =
      "sigmas a-priori (not scaled by the a-posteriori variance factor)";
  // What the file headers say about the datum and the sigmas, one line
  // each (without comment markers).
  std::vector<std::string> header;
};

struct ExportOptions {
  // Include the sigma of the weighted known stations in the exported
  // station covariance (for a network that does not hold the datum
  // itself). Default: conditional on the datum, for a network that does
  // (merging the datum's own information again would count it twice).
  bool include_datum_sigma = false;
  // The campaign's stations: the given orientations of the known ones.
  // Without them the conditional values are taken at the datum's
  // adjusted orientation.
  const std::vector<StationSpec>* stations = nullptr;
  // The frame of the orientations (ProcessResult::frame), for the header.
  std::string frame;
};

// The estimated station orientations (in the order of result.stations;
// known stations, fixed or weighted, are the datum and are left out) and
// all per-ride transfers. Throws InputError (file = campaign) when the
// adjustment has no covariance for an estimated station (a bug upstream).
//
// Conditional on the datum. With x the unknown stations and d the weighted
// known ones (joint covariance blocks S_xx, S_xd, S_dd, adjusted d^, given
// d0), the export holds
//   x | d0 = x^ + S_xd S_dd^-1 (d0 - d^),   S_x|d = S_xx - S_xd S_dd^-1 S_dx
// (the fixed-datum solution, exact for the linearised adjustment); with
// include_datum_sigma, x^ and S_xx. A fixed datum is conditional already.
NetworkExport BuildNetworkExport(const batch::BatchResult& result,
                                 const std::string& campaign_name,
                                 const ExportOptions& options = {});

struct AzimuthObservation {
  std::string from;          // station
  std::string to;            // its reference target
  double azimuth_rad = 0.0;  // o + hz, [0, 2 pi)
  double hz_rad = 0.0;
  double hz_sigma_rad = 0.0;
  double sigma_rad = 0.0;  // sqrt(var(o) + s_hz^2)
  int yaml_line = 0;       // of the station in the campaign, for messages
};

struct AzimuthExport {
  std::vector<AzimuthObservation> azimuths;
  Eigen::MatrixXd covariance_rad2;
  std::vector<std::string> notes;   // stations left out and why
  std::vector<std::string> header;  // NetworkExport::header
};

// Azimuths of the exported stations that have a reference in `stations`.
AzimuthExport BuildAzimuthExport(const NetworkExport& exported,
                                 const std::vector<StationSpec>& stations);

// (a) CSV. Lines starting with '#' are comments. Section 1, after the
// header row "index,name,kind,station,set,from,to,value_gon,sigma_mgon":
// one row per parameter. A blank line. Section 2, after the header row
// "covariance_mgon2,<name 1>,...,<name n>": row i is "<name i>,c_i1,...,c_in".
// Names with a comma or a quote are quoted ("a,b"; "" inside).
std::string CovarianceCsv(const NetworkExport& exported);

// Reads what CovarianceCsv writes (values in rad again); throws InputError
// naming `file` and the line for anything else.
NetworkExport ParseCovarianceCsv(const std::string& text,
                                 const std::string& file);

// (a) JSON, the docs/results.md covariance block (parameters, units, matrix in
// mgon^2) extended by `entries` (name, kind, station | set/from/to,
// value_gon, sigma_mgon), campaign and variance_factor.
nlohmann::json CovarianceJson(const NetworkExport& exported);

// (b) GNU Gama local XML: <gama-local><network axes-xy="ne"
// angles="left-handed"> (azimuths clockwise from north, docs/conventions.md)
// with one <obs> cluster of <azimuth [from] to val/> (gon; a single azimuth
// takes its standpoint from <obs from>) and <cov-mat dim band> holding the
// upper band row by row in cc^2 (band = dim - 1: full). The document carries no
// points; merge the <obs> element into the network's <points-observations>.
// Requires at least one azimuth.
std::string GamaLocalXml(const AzimuthExport& azimuths,
                         const std::string& description);

// (c) JAG3D flat file for Import > Observations > Directions: one line
// "station target value sigma" per azimuth (value and sigma in gon, the
// angle unit of the project). The format has no covariances, so it is only
// offered for azimuths that are uncorrelated (a single one, or every
// |correlation| <= kJag3dMaxCorrelation), and JAG3D's reader splits on
// blanks, so names with a blank are refused (not mapped: a renamed point
// would not meet the network's own). Jag3dRefusal says why a file cannot
// be written ("" when it can; *yaml_line the station's campaign line);
// Jag3dDirections throws InputError (file = campaign_name) with that
// reason.
constexpr double kJag3dMaxCorrelation = 0.01;
std::string Jag3dRefusal(const AzimuthExport& azimuths, int* yaml_line);
std::string Jag3dDirections(const AzimuthExport& azimuths,
                            const std::string& campaign_name);

}  // namespace azt

#endif  // AZT_ESTIMATOR_REPORT_NETWORK_EXPORT_H_
