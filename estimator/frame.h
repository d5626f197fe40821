// Declared frames of the datum and of the exported orientations (issue 15,
// item 1; campaign key `frame`, io/campaign.h FrameSpec; docs/exports.md
// "Frames").
//
// With station positions the batch adjustment refers every station
// orientation to the local (geodetic) north of its own station. A declared
// frame states what the campaign's datum orientations are and what the
// results are to be:
//   geodetic     azimuth from the ellipsoidal meridian of the station;
//   grid         grid bearing in a map projection: A_grid = A_geod - gamma,
//                gamma the meridian convergence (the bearing of grid north
//                from true north) at the station, from GeographicLib's
//                TransverseMercator (UTM zone, or central meridian, scale
//                and false easting/northing), or given per station
//                (grid_convergence_gon) for other projections;
//   astronomic   azimuth from the astronomic meridian: A_astro = A_geod +
//                eta tan(phi) (Laplace, horizontal sights), eta the
//                prime-vertical deflection of the vertical per station.
// offset_j = A_frame - A_geod at station j. The datum is converted into
// geodetic (o_geod = o_frame - offset_j) before the adjustment and every
// orientation after it back into the frame (o + offset_j); a transfer
// o_B - o_A becomes o_B - o_A + offset_B - offset_A. Covariances are
// unchanged (the offsets are exact functions of the positions).
//
// Arc-to-chord (grid): an orientation converted this way is the grid
// bearing T of the projected geodesic at the station; the chord bearing t
// to a point at distance s differs by (Redfearn, to first order)
//   |t - T| <= s (|E'| + s/3) / (2 k0^2 R^2),  E' = easting - false easting
// which is not applied; its bound for a 1 km sight is reported per station
// (0.08 mgon at E' = 100 km, k0 = 0.9996). For per-station convergence
// the bound needs the distance from the projection's central line, which
// the campaign does not give: the report states the formula.
#ifndef AZT_ESTIMATOR_FRAME_H_
#define AZT_ESTIMATOR_FRAME_H_

#include <map>
#include <string>
#include <vector>

#include "estimator/result.h"
#include "io/campaign.h"
#include "models/earth.h"

namespace azt {

struct StationFrame {
  std::string station;
  GeodeticPosition position;
  double convergence_rad = 0.0;  // grid: gamma
  double laplace_rad = 0.0;      // astronomic: eta tan(phi)
  double offset_rad = 0.0;       // A_frame - A_geod
  bool has_grid = false;         // grid with a projection
  double easting_m = 0.0, northing_m = 0.0;
  // Arc-to-chord bound for a 1 km sight (grid with a projection), rad.
  double arc_to_chord_1km_rad = 0.0;
};

struct FrameInfo {
  FrameSpec spec;  // type kNone: no frame declared
  std::vector<StationFrame> stations;
  bool Declared() const { return spec.type != FrameSpec::Type::kNone; }
  // offset_j of the station; 0 for a station not listed.
  double OffsetRad(const std::string& station) const;
  // "grid (transverse Mercator, UTM zone 32 north)", "geodetic", ...; for
  // no declared frame, what the orientations then refer to.
  std::string Description() const;
  // One report line per station: position, convergence or Laplace
  // correction, offset, arc-to-chord bound.
  std::vector<std::string> StationLines() const;
};

// Grid coordinates of the declared projection to geodetic (and back, with
// the convergence gamma in rad and the point scale k).
GeodeticPosition GridToGeodetic(const FrameSpec& frame, double easting_m,
                                double northing_m, double height_m);
void GeodeticToGrid(const FrameSpec& frame, const GeodeticPosition& p,
                    double* easting_m, double* northing_m,
                    double* convergence_rad, double* scale);

// The frame of the campaign at the stations' positions (geodetic, as the
// adjustment uses them; a station without one is at the site).
FrameInfo BuildFrame(const Campaign& campaign,
                     const std::map<std::string, GeodeticPosition>& positions,
                     const GeodeticPosition& site);

// Every orientation of r (stations, transfers, per-direction means, the
// batch result's stations and transfers) from geodetic into the frame.
void ResultToFrame(const FrameInfo& frame, ProcessResult* r);

}  // namespace azt

#endif  // AZT_ESTIMATOR_FRAME_H_
