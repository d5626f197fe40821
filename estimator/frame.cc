#include "estimator/frame.h"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/TransverseMercator.hpp>
#include <cmath>
#include <cstdio>
#include <memory>

#include "estimator/batch/problem.h"
#include "io/text_format.h"
#include "models/angle.h"

namespace azt {
namespace {

GeographicLib::TransverseMercator Projection(const FrameSpec& f) {
  return GeographicLib::TransverseMercator(GeographicLib::Constants::WGS84_a(),
                                           GeographicLib::Constants::WGS84_f(),
                                           f.scale);
}

// Gaussian mean radius of curvature sqrt(M N) at latitude phi.
double GaussianRadiusM(double latitude_rad) {
  const double a = GeographicLib::Constants::WGS84_a();
  const double f = GeographicLib::Constants::WGS84_f();
  const double e2 = f * (2.0 - f);
  const double s = std::sin(latitude_rad);
  return a * std::sqrt(1.0 - e2) / (1.0 - e2 * s * s);
}

void WrapShift(double offset_rad, double* orientation_rad) {
  *orientation_rad = WrapRad0To2Pi(*orientation_rad + offset_rad);
}

void ShiftTransfer(double d_rad, double* offset_rad) {
  *offset_rad = WrapRadSymmetric(*offset_rad + d_rad);
}

}  // namespace

GeodeticPosition GridToGeodetic(const FrameSpec& f, double easting_m,
                                double northing_m, double height_m) {
  double lat = 0.0, lon = 0.0, gamma = 0.0, k = 0.0;
  Projection(f).Reverse(f.central_meridian_deg, easting_m - f.false_easting_m,
                        northing_m - f.false_northing_m, lat, lon, gamma, k);
  return GeodeticPosition{DegToRad(lat), DegToRad(lon), height_m};
}

void GeodeticToGrid(const FrameSpec& f, const GeodeticPosition& p,
                    double* easting_m, double* northing_m,
                    double* convergence_rad, double* scale) {
  double x = 0.0, y = 0.0, gamma = 0.0, k = 0.0;
  Projection(f).Forward(f.central_meridian_deg, RadToDeg(p.latitude_rad),
                        RadToDeg(p.longitude_rad), x, y, gamma, k);
  *easting_m = x + f.false_easting_m;
  *northing_m = y + f.false_northing_m;
  *convergence_rad = DegToRad(gamma);
  *scale = k;
}

FrameInfo BuildFrame(const Campaign& c,
                     const std::map<std::string, GeodeticPosition>& positions,
                     const GeodeticPosition& site) {
  FrameInfo info;
  info.spec = c.frame;
  if (!info.Declared()) return info;
  for (const StationSpec& s : c.stations) {
    StationFrame sf;
    sf.station = s.name;
    const auto it = positions.find(s.name);
    sf.position = it == positions.end() ? site : it->second;
    switch (c.frame.type) {
      case FrameSpec::Type::kGrid:
        if (c.frame.projection) {
          double k = 0.0;
          GeodeticToGrid(c.frame, sf.position, &sf.easting_m, &sf.northing_m,
                         &sf.convergence_rad, &k);
          sf.has_grid = true;
          const double e = std::abs(sf.easting_m - c.frame.false_easting_m);
          const double r = GaussianRadiusM(sf.position.latitude_rad);
          const double s_m = 1000.0;
          sf.arc_to_chord_1km_rad =
              s_m * (e + s_m / 3.0) /
              (2.0 * c.frame.scale * c.frame.scale * r * r);
        } else {
          sf.convergence_rad = GonToRad(s.grid_convergence_gon.value_or(0.0));
        }
        sf.offset_rad = -sf.convergence_rad;
        break;
      case FrameSpec::Type::kAstronomic:
        sf.laplace_rad =
            DegToRad(s.deflection_eta_arcsec.value_or(0.0) / 3600.0) *
            std::tan(sf.position.latitude_rad);
        sf.offset_rad = sf.laplace_rad;
        break;
      case FrameSpec::Type::kGeodetic:
      case FrameSpec::Type::kNone:
        break;
    }
    info.stations.push_back(sf);
  }
  return info;
}

double FrameInfo::OffsetRad(const std::string& station) const {
  for (const StationFrame& s : stations)
    if (s.station == station) return s.offset_rad;
  return 0.0;
}

std::string FrameInfo::Description() const {
  switch (spec.type) {
    case FrameSpec::Type::kNone:
      return "none declared: orientations refer to the north of the datum "
             "(with station positions the local geodetic north of each "
             "station; no meridian convergence or deflection applied)";
    case FrameSpec::Type::kGeodetic:
      return "geodetic (azimuths from the ellipsoidal meridian of each "
             "station)";
    case FrameSpec::Type::kAstronomic:
      return "astronomic (azimuths from the astronomic meridian of each "
             "station; Laplace: astronomic = geodetic + eta tan(phi))";
    case FrameSpec::Type::kGrid:
      break;
  }
  std::string d =
      "grid (grid bearings = geodetic azimuth - meridian "
      "convergence; ";
  if (!spec.projection) return d + "convergence given per station)";
  if (spec.utm_zone > 0) {
    d += "UTM zone " + std::to_string(spec.utm_zone) +
         (spec.south ? " south" : " north");
  } else {
    d += "transverse Mercator, central meridian " +
         StrPrintf("%.6f", spec.central_meridian_deg) + " deg, scale " +
         StrPrintf("%.8f", spec.scale) + ", false easting " +
         StrPrintf("%.3f", spec.false_easting_m) + " m, false northing " +
         StrPrintf("%.3f", spec.false_northing_m) + " m";
  }
  return d + "; arc-to-chord not applied)";
}

std::vector<std::string> FrameInfo::StationLines() const {
  std::vector<std::string> lines;
  for (const StationFrame& s : stations) {
    std::string l =
        s.station + ": lat " +
        StrPrintf("%.7f", RadToDeg(s.position.latitude_rad)) + " deg, lon " +
        StrPrintf("%.7f", RadToDeg(s.position.longitude_rad)) + " deg";
    if (spec.type == FrameSpec::Type::kGrid) {
      if (s.has_grid) {
        l += ", E " + StrPrintf("%.3f", s.easting_m) + " m, N " +
             StrPrintf("%.3f", s.northing_m) + " m";
      }
      l += ", convergence " + StrPrintf("%.4f", RadToMgon(s.convergence_rad)) +
           " mgon";
      l += s.has_grid
               ? ", arc-to-chord <= " +
                     StrPrintf("%.4f", RadToMgon(s.arc_to_chord_1km_rad)) +
                     " mgon for a 1 km sight (not applied)"
               : ", arc-to-chord <= s (|E'| + s/3) / (2 k0^2 R^2) "
                 "(not applied)";
    } else if (spec.type == FrameSpec::Type::kAstronomic) {
      l += ", Laplace eta tan(phi) " +
           StrPrintf("%.4f", RadToMgon(s.laplace_rad)) + " mgon";
    }
    l += "; frame - geodetic " + StrPrintf("%+.4f", RadToMgon(s.offset_rad)) +
         " mgon";
    lines.push_back(l);
  }
  return lines;
}

void ResultToFrame(const FrameInfo& f, ProcessResult* r) {
  if (!f.Declared()) return;
  auto transfer = [&](const std::string& from, const std::string& to) {
    return f.OffsetRad(to) - f.OffsetRad(from);
  };
  for (StationResult& s : r->stations)
    WrapShift(f.OffsetRad(s.name), &s.orientation_rad);
  for (TransferResult& t : r->transfers)
    ShiftTransfer(transfer(t.from, t.to), &t.orientation_offset_rad);
  for (SetResult& s : r->sets)
    for (TransferResult& t : s.transfers)
      ShiftTransfer(transfer(t.from, t.to), &t.orientation_offset_rad);
  for (DirectionSummary& d : r->summary)
    ShiftTransfer(transfer(d.from, d.to), &d.mean_rad);
  if (r->batch) {
    auto b = std::make_shared<batch::BatchResult>(*r->batch);
    for (batch::StationEstimate& s : b->stations)
      WrapShift(f.OffsetRad(s.name), &s.orientation_rad);
    for (batch::TransferEstimate& t : b->transfers)
      ShiftTransfer(transfer(t.from, t.to), &t.orientation_offset_rad);
    r->batch = b;
  }
}

}  // namespace azt
