#include "io/campaign.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "io/axis_remap.h"
#include "io/errors.h"
#include "io/file_kind.h"
#include "io/leica_gsi.h"
#include "io/tps_text.h"
#include "io/yaml_check.h"
#include "models/angle.h"

namespace azt {
namespace {

namespace fs = std::filesystem;

// One function per section of the campaign file; all checks go through
// YamlCheck (io/yaml_check.h), which names file:line:col in every message.
// Nodes are read through const references: yaml-cpp's non-const
// operator[] would add keys, and Node assignment would rewrite the tree.

// 'auto' is handled by the caller; here a list of [t0_s, t1_s] in time
// order, not overlapping.
std::vector<StaticInterval> ReadIntervals(const YamlCheck& check,
                                          const YAML::Node& n,
                                          const std::string& what) {
  if (!n.IsSequence())
    check.Fail(n, what + ": 'auto' or a list of [t0_s, t1_s] expected");
  std::vector<StaticInterval> out;
  for (const YAML::Node& i : n) {
    const auto [t0_s, t1_s] = check.Interval(i, what);
    if (!out.empty() && !(t0_s >= out.back().t1_s)) {
      check.Fail(i, what +
                        ": intervals must be in time order and must not "
                        "overlap");
    }
    out.push_back({t0_s, t1_s});
  }
  if (out.empty())
    check.Fail(n, what + ": at least one interval expected (or 'auto')");
  return out;
}

// Path relative to the campaign's folder; must exist as a regular file.
std::string ExistingFile(const YamlCheck& check, const YAML::Node& n,
                         const std::string& what, const std::string& folder) {
  const std::string written = check.String(n, what);
  const fs::path p = fs::path(written).is_absolute()
                         ? fs::path(written)
                         : fs::path(folder) / written;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) {
    check.Fail(n, what + ": file '" + written +
                      "' does not exist (looked for " + p.string() +
                      "; paths are relative to the campaign file)");
  }
  return p.string();
}

// "hh:mm:ss[.s]" as seconds of the day; false when s is not one.
bool ParseClockTime(const std::string& s, double* seconds) {
  int hh = 0, mm = 0;
  double ss = 0.0;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%d:%d:%lf%c", &hh, &mm, &ss, &tail) != 3)
    return false;
  if (hh < 0 || hh > 47 || mm < 0 || mm > 59 || !(ss >= 0.0 && ss < 60.0))
    return false;
  *seconds = hh * 3600.0 + mm * 60.0 + ss;
  return true;
}

std::string Normal(const std::string& path) {
  return fs::path(path).lexically_normal().string();
}

std::string Names(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

// An `exclude` entry as read, before the sets are known.
struct PendingExclusion {
  Exclusion x;
  YAML::Node node;
};

// reading: FILE:LINE (resolved against the campaign's folder).
void ReadExcludedLine(const YamlCheck& check, const YAML::Node& n,
                      const std::string& folder, Exclusion* x) {
  const std::string r = check.String(n["reading"], "exclude reading");
  const size_t colon = r.rfind(':');
  int line = 0;
  if (colon != std::string::npos && colon > 0) {
    const auto res =
        std::from_chars(r.data() + colon + 1, r.data() + r.size(), line);
    if (res.ec != std::errc() || res.ptr != r.data() + r.size()) line = 0;
  }
  if (line < 1) {
    check.Fail(n["reading"],
               "exclude reading: FILE:LINE expected (the TPS file as "
               "written under the set's tps and the 1-based line), got '" +
                   r + "'");
  }
  if (!x->station.empty()) {
    check.Fail(n["station"],
               "exclude entry: a reading by FILE:LINE needs no station");
  }
  x->kind = ExclusionKind::kReading;
  x->file_as_written = r.substr(0, colon);
  x->file = Normal(fs::path(x->file_as_written).is_absolute()
                       ? x->file_as_written
                       : (fs::path(folder) / x->file_as_written).string());
  x->line = line;
}

// time_s: seconds or hh:mm:ss, with set and station.
void ReadExcludedTime(const YamlCheck& check, const YAML::Node& n,
                      Exclusion* x) {
  if (x->set.empty() || x->station.empty()) {
    check.Fail(n, "exclude entry: a reading by time_s needs set and station");
  }
  const YAML::Node t = n["time_s"];
  double v = 0.0;
  if (t.IsScalar() && ParseClockTime(t.Scalar(), &v)) {
    x->time_s = v;
  } else {
    x->time_s = check.Number(t, "exclude time_s (seconds, or hh:mm:ss)");
  }
  x->kind = ExclusionKind::kReading;
}

// imu_time_s: [t0, t1] of the set's log, no station.
void ReadExcludedSpan(const YamlCheck& check, const YAML::Node& n,
                      Exclusion* x) {
  if (x->set.empty()) {
    check.Fail(n, "exclude entry: a log span imu_time_s needs the set");
  }
  if (!x->station.empty()) {
    check.Fail(n["station"],
               "exclude entry: a log span concerns the whole log; give no "
               "station");
  }
  const auto [t0_s, t1_s] =
      check.Interval(n["imu_time_s"], "exclude imu_time_s");
  x->t0_s = t0_s;
  x->t1_s = t1_s;
  x->kind = ExclusionKind::kImuSpan;
}

PendingExclusion ReadExclusion(const YamlCheck& check, const YAML::Node& n,
                               const std::string& folder) {
  const std::string where = "an exclude entry";
  check.RequireMap(n, "exclude entry");
  check.CheckKeys(
      n, where,
      {"set", "station", "reading", "time_s", "imu_time_s", "reason"});
  PendingExclusion p;
  p.node.reset(n);
  Exclusion& x = p.x;
  x.yaml_line = n.Mark().line + 1;
  x.reason = check.String(check.Required(n, "reason", where), "exclude reason");
  if (n["set"]) x.set = check.String(n["set"], "exclude set");
  if (n["station"]) x.station = check.String(n["station"], "exclude station");
  const bool has_time = static_cast<bool>(n["time_s"]);
  const bool has_span = static_cast<bool>(n["imu_time_s"]);
  const bool has_reading = static_cast<bool>(n["reading"]);
  if (has_time + has_span + has_reading > 1) {
    check.Fail(n,
               "exclude entry: one of reading (file:line), time_s (with "
               "station) or imu_time_s ([t0, t1]) expected, not several");
  }
  if (has_reading) {
    ReadExcludedLine(check, n, folder, &x);
  } else if (has_time) {
    ReadExcludedTime(check, n, &x);
  } else if (has_span) {
    ReadExcludedSpan(check, n, &x);
  } else if (!x.station.empty()) {
    if (x.set.empty()) {
      check.Fail(n,
                 "exclude entry: a station's readings are excluded per "
                 "set; give the set");
    }
    x.kind = ExclusionKind::kStation;
  } else {
    if (x.set.empty()) {
      check.Fail(n, "exclude entry: set, reading (FILE:LINE) expected");
    }
    x.kind = ExclusionKind::kSet;
  }
  return p;
}

std::vector<PendingExclusion> ReadExclusions(const YamlCheck& check,
                                             const YAML::Node& list,
                                             const std::string& folder) {
  if (!list.IsSequence()) {
    check.Fail(list,
               "exclude: a list of {set, station, reading, time_s, "
               "imu_time_s, reason} entries expected");
  }
  std::vector<PendingExclusion> out;
  for (const YAML::Node& n : list)
    out.push_back(ReadExclusion(check, n, folder));
  return out;
}

bool IsImuLog(FileKind k) {
  return k == FileKind::kKvhCsv || k == FileKind::kKvhBinaryA ||
         k == FileKind::kKvhBinaryB;
}

const Range kHeightRange = Range::Closed(-12000, 12000, "m");

// site: {latitude_deg, longitude_deg, height_m}.
void ReadSite(const YamlCheck& check, const YAML::Node& root, Campaign* c) {
  const YAML::Node site = check.Required(root, "site", "the campaign");
  check.RequireMap(site, "site");
  check.CheckKeys(site, "site", {"latitude_deg", "longitude_deg", "height_m"});
  c->latitude_deg = check.NumberIn(check.Required(site, "latitude_deg", "site"),
                                   "site.latitude_deg", Range::Closed(-90, 90));
  c->longitude_deg =
      check.NumberIn(check.Required(site, "longitude_deg", "site"),
                     "site.longitude_deg", Range::Closed(-180, 360));
  if (site["height_m"]) {
    c->height_m =
        check.NumberIn(site["height_m"], "site.height_m", kHeightRange);
  }
}

// imu: the error model, the log's rate, rotation format and axes.
void ReadImu(const YamlCheck& check, const YAML::Node& root, Campaign* c) {
  const YAML::Node imu = check.Required(root, "imu", "the campaign");
  check.RequireMap(imu, "imu");
  check.CheckKeys(imu, "imu",
                  {"arw_deg_per_h_per_sqrt_hz", "bias_instability_deg_per_h",
                   "bias_correlation_time_s", "bias_offset_deg_per_h",
                   "accel_noise_mg_per_sqrt_hz", "accel_bias_mg",
                   "gyro_scale_ppm", "rate_hz", "rotation_format", "axes"});
  c->imu.arw_deg_per_h_per_sqrt_hz =
      check.NumberIn(check.Required(imu, "arw_deg_per_h_per_sqrt_hz", "imu"),
                     "imu.arw_deg_per_h_per_sqrt_hz", Range::Above(0));
  c->imu.bias_instability_deg_per_h =
      check.NumberIn(check.Required(imu, "bias_instability_deg_per_h", "imu"),
                     "imu.bias_instability_deg_per_h", Range::AtLeast(0));
  const struct {
    const char* key;
    double* value;
  } optional_nonnegative[] = {
      {"bias_correlation_time_s", &c->imu.bias_correlation_time_s},
      {"bias_offset_deg_per_h", &c->imu.bias_offset_deg_per_h},
      {"accel_noise_mg_per_sqrt_hz", &c->imu.accel_noise_mg_per_sqrt_hz},
      {"accel_bias_mg", &c->imu.accel_bias_mg},
      {"gyro_scale_ppm", &c->imu.gyro_scale_ppm},
  };
  for (const auto& o : optional_nonnegative) {
    if (imu[o.key]) {
      *o.value = check.NumberIn(imu[o.key], std::string("imu.") + o.key,
                                Range::AtLeast(0));
    }
  }
  if (imu["rate_hz"]) {
    c->imu_rate_hz =
        check.NumberIn(imu["rate_hz"], "imu.rate_hz", Range::Above(0, "Hz"));
  }
  if (imu["rotation_format"]) {
    c->rotation_format =
        check.Choice(imu["rotation_format"], "imu.rotation_format",
                     {"rate", "delta"}) == "rate"
            ? RotationFormat::kRate
            : RotationFormat::kDelta;
  }
  if (imu["axes"]) {
    const YAML::Node axes = imu["axes"];
    if (!axes.IsSequence())
      check.Fail(
          axes, "imu.axes: a list of 3 axis names, e.g. [x, -y, -z], expected");
    std::vector<std::string> names;
    for (const YAML::Node& a : axes)
      names.push_back(check.String(a, "imu.axes entry"));
    std::string error;
    if (!ParseAxisRemap(names, &c->C_c_sensor, &error)) check.Fail(axes, error);
  }
}

// tps: {ac_sigma_mgon}; the IMU-to-GAP1 offset and tilt; calibration.
void ReadTpsAndMisalignment(const YamlCheck& check, const YAML::Node& root,
                            Campaign* c) {
  if (root["tps"]) {
    const YAML::Node tps = root["tps"];
    check.RequireMap(tps, "tps");
    check.CheckKeys(tps, "tps", {"ac_sigma_mgon"});
    if (tps["ac_sigma_mgon"]) {
      c->ac_sigma_mgon = check.NumberIn(
          tps["ac_sigma_mgon"], "tps.ac_sigma_mgon", Range::Above(0, "mgon"));
    }
  }
  if (root["imu_to_gap1_offset_gon"] || !root["calibration"]) {
    c->imu_to_gap1_offset_gon = check.NumberOrWord(
        check.Required(root, "imu_to_gap1_offset_gon", "the campaign"),
        "imu_to_gap1_offset_gon", "estimate");
    c->imu_to_gap1_offset_given = true;
  }
  c->imu_to_gap1_tilt_mgon = 0.0;
  if (root["imu_to_gap1_tilt_mgon"]) {
    c->imu_to_gap1_tilt_given = true;
    c->imu_to_gap1_tilt_mgon = check.NumberOrWord(
        root["imu_to_gap1_tilt_mgon"], "imu_to_gap1_tilt_mgon", "estimate");
  }
  if (root["calibration"]) {
    c->calibration_path =
        ExistingFile(check, root["calibration"], "calibration", c->folder);
    c->calibration_line = root["calibration"].Mark().line + 1;
  }
}

// position: {easting_m, northing_m, height_m}: grid coordinates in the
// frame's projection (ReadFrame checks that there is one).
void ReadGridPosition(const YamlCheck& check, const YAML::Node& pn,
                      const std::string& what, double site_height_m,
                      StationPositionSpec* pos) {
  for (const char* k : {"east_m", "north_m", "up_m"}) {
    if (pn[k]) check.Fail(pn[k], what + "." + k + ": not with easting_m");
  }
  const Range grid = Range::Closed(-1e8, 1e8, "m");
  pos->easting_m = check.NumberIn(check.Required(pn, "easting_m", what),
                                  what + ".easting_m", grid);
  pos->northing_m = check.NumberIn(check.Required(pn, "northing_m", what),
                                   what + ".northing_m", grid);
  pos->height_m = site_height_m;
  if (pn["height_m"]) {
    pos->height_m =
        check.NumberIn(pn["height_m"], what + ".height_m", kHeightRange);
  }
}

// position: {latitude_deg, longitude_deg, height_m}.
void ReadGeodeticPosition(const YamlCheck& check, const YAML::Node& pn,
                          const std::string& what, double site_height_m,
                          StationPositionSpec* pos) {
  pos->latitude_deg =
      check.NumberIn(check.Required(pn, "latitude_deg", what),
                     what + ".latitude_deg", Range::Closed(-90, 90));
  pos->longitude_deg =
      check.NumberIn(check.Required(pn, "longitude_deg", what),
                     what + ".longitude_deg", Range::Closed(-180, 360));
  pos->height_m = site_height_m;
  if (pn["height_m"]) {
    pos->height_m =
        check.NumberIn(pn["height_m"], what + ".height_m", kHeightRange);
  }
}

// position: {east_m, north_m, up_m} from the site; beyond 100 km they are
// no longer "a station near the site".
void ReadLocalPosition(const YamlCheck& check, const YAML::Node& pn,
                       const std::string& what, StationPositionSpec* pos) {
  if (pn["height_m"]) {
    check.Fail(pn["height_m"],
               what + ".height_m: with local offsets give up_m");
  }
  const struct {
    const char* key;
    double* value;
  } offsets[] = {{"east_m", &pos->east_m},
                 {"north_m", &pos->north_m},
                 {"up_m", &pos->up_m}};
  for (const auto& o : offsets) {
    if (pn[o.key]) {
      *o.value = check.NumberIn(pn[o.key], what + "." + o.key,
                                Range::Closed(-1e5, 1e5, "m"));
    }
  }
}

StationPositionSpec ReadStationPosition(const YamlCheck& check,
                                        const YAML::Node& pn,
                                        const std::string& station,
                                        double site_height_m) {
  const std::string what = station + ".position";
  check.RequireMap(pn, what);
  check.CheckKeys(pn, what,
                  {"latitude_deg", "longitude_deg", "height_m", "east_m",
                   "north_m", "up_m", "easting_m", "northing_m"});
  StationPositionSpec pos;
  pos.yaml_line = pn.Mark().line + 1;
  const bool geodetic = pn["latitude_deg"] || pn["longitude_deg"];
  const bool enu = pn["east_m"] || pn["north_m"] || pn["up_m"];
  const bool grid = pn["easting_m"] || pn["northing_m"];
  if (int(geodetic) + int(enu) + int(grid) != 1) {
    check.Fail(pn, what +
                       ": either {latitude_deg, longitude_deg, height_m} or "
                       "local offsets from the site {east_m, north_m, up_m}, "
                       "or grid coordinates {easting_m, northing_m, "
                       "height_m} in the frame's projection expected");
  }
  pos.geodetic = geodetic;
  pos.grid = grid;
  if (grid) {
    ReadGridPosition(check, pn, what, site_height_m, &pos);
  } else if (geodetic) {
    ReadGeodeticPosition(check, pn, what, site_height_m, &pos);
  } else {
    ReadLocalPosition(check, pn, what, &pos);
  }
  return pos;
}

// reference: {target, hz_gon, sigma_mgon, azimuth_gon, azimuth_sigma_mgon}.
void ReadStationReference(const YamlCheck& check, const YAML::Node& r,
                          StationSpec* s) {
  const std::string where = s->name + ".reference";
  if (!r.IsMap()) {
    check.Fail(r, where +
                      ": {target: POINT, hz_gon: READING} expected (the Hz "
                      "reading from " +
                      s->name + " to a network point)");
  }
  check.CheckKeys(
      r, where,
      {"target", "hz_gon", "sigma_mgon", "azimuth_gon", "azimuth_sigma_mgon"});
  StationReference ref;
  ref.yaml_line = r.Mark().line + 1;
  ref.target =
      check.String(check.Required(r, "target", where), where + ".target");
  if (ref.target == s->name) {
    check.Fail(r["target"], where +
                                ".target: a point other than the station "
                                "itself expected");
  }
  if (ref.target.find_first_of(" \t\"'<>&,") != std::string::npos) {
    check.Fail(r["target"], where +
                                ".target: a point name without blanks, "
                                "quotes, commas or <>& expected, got '" +
                                ref.target + "'");
  }
  const Range circle = Range::HalfOpen(0, 400, "gon");
  const Range sigma = Range::AtLeast(0, "mgon");
  ref.hz_gon = check.NumberIn(check.Required(r, "hz_gon", where),
                              where + ".hz_gon", circle);
  if (r["sigma_mgon"]) {
    ref.sigma_mgon =
        check.NumberIn(r["sigma_mgon"], where + ".sigma_mgon", sigma);
  }
  if (r["azimuth_gon"]) {
    s->reference_azimuth_gon =
        check.NumberIn(r["azimuth_gon"], where + ".azimuth_gon", circle);
  }
  if (r["azimuth_sigma_mgon"]) {
    if (!s->reference_azimuth_gon) {
      check.Fail(r["azimuth_sigma_mgon"],
                 where + ".azimuth_sigma_mgon: given without azimuth_gon");
    }
    s->reference_azimuth_sigma_mgon = check.NumberIn(
        r["azimuth_sigma_mgon"], where + ".azimuth_sigma_mgon", sigma);
  }
  s->reference = ref;
}

// One station's mapping (null: an unknown station with nothing given).
void ReadStationKeys(const YamlCheck& check, const YAML::Node& v,
                     double site_height_m, StationSpec* s) {
  check.RequireMap(v, "station " + s->name);
  check.CheckKeys(v, "station " + s->name,
                  {"orientation_gon", "sigma_mgon", "reference", "position",
                   "grid_convergence_gon", "deflection_eta_arcsec"});
  if (v["grid_convergence_gon"]) {
    s->grid_convergence_gon = check.NumberIn(v["grid_convergence_gon"],
                                             s->name + ".grid_convergence_gon",
                                             Range::Closed(-10, 10, "gon"));
  }
  if (v["deflection_eta_arcsec"]) {
    s->deflection_eta_arcsec = check.NumberIn(
        v["deflection_eta_arcsec"], s->name + ".deflection_eta_arcsec",
        Range::Closed(-300, 300, "arc seconds"));
  }
  if (v["position"]) {
    s->position =
        ReadStationPosition(check, v["position"], s->name, site_height_m);
  }
  if (v["orientation_gon"]) {
    s->orientation_gon =
        check.NumberIn(v["orientation_gon"], s->name + ".orientation_gon",
                       Range::HalfOpen(0, 400, "gon"));
  }
  if (v["sigma_mgon"]) {
    if (!s->orientation_gon) {
      check.Fail(v["sigma_mgon"], s->name +
                                      ".sigma_mgon: given without "
                                      "orientation_gon (an unknown station "
                                      "has no prior)");
    }
    s->sigma_mgon = check.NumberIn(v["sigma_mgon"], s->name + ".sigma_mgon",
                                   Range::AtLeast(0, "mgon"));
  }
  if (v["reference"]) ReadStationReference(check, v["reference"], s);
}

void ReadStations(const YamlCheck& check, const YAML::Node& root, Campaign* c) {
  const YAML::Node stations = check.Required(root, "stations", "the campaign");
  if (!stations.IsMap() || stations.size() == 0) {
    check.Fail(stations,
               "stations: a mapping of station names to {orientation_gon, "
               "sigma_mgon} expected");
  }
  check.CheckUniqueKeys(stations, "stations");
  for (auto it = stations.begin(); it != stations.end(); ++it) {
    StationSpec s;
    s.name = check.String(it->first, "station name");
    s.yaml_line = it->first.Mark().line + 1;
    if (!YamlCheck::IsNull(it->second))
      ReadStationKeys(check, it->second, c->height_m, &s);
    c->stations.push_back(s);
  }
}

// frame.projection: a UTM zone, or transverse Mercator parameters.
void ReadProjection(const YamlCheck& check, const YAML::Node& p, FrameSpec* f) {
  const std::string where = "frame.projection";
  check.RequireMap(p, where);
  check.CheckKeys(p, where,
                  {"utm_zone", "hemisphere", "central_meridian_deg", "scale",
                   "false_easting_m", "false_northing_m"});
  f->projection = true;
  if (p["utm_zone"]) {
    for (const char* k : {"central_meridian_deg", "scale", "false_easting_m",
                          "false_northing_m"}) {
      if (p[k]) {
        check.Fail(p[k],
                   where + "." + k + ": not with utm_zone (UTM fixes it)");
      }
    }
    f->utm_zone = check.Integer(p["utm_zone"], where + ".utm_zone", 1, 60);
    f->central_meridian_deg = 6.0 * f->utm_zone - 183.0;
    f->scale = 0.9996;
    f->false_easting_m = 500000.0;
    if (p["hemisphere"]) {
      f->south = check.Choice(p["hemisphere"], where + ".hemisphere",
                              {"north", "south"}) == "south";
    }
    f->false_northing_m = f->south ? 10000000.0 : 0.0;
    return;
  }
  if (p["hemisphere"]) {
    check.Fail(p["hemisphere"], where + ".hemisphere: only with utm_zone");
  }
  f->central_meridian_deg = check.NumberIn(
      check.Required(p, "central_meridian_deg", where + " (or give utm_zone)"),
      where + ".central_meridian_deg", Range::Closed(-180, 360));
  if (p["scale"]) {
    f->scale =
        check.NumberIn(p["scale"], where + ".scale", Range::Closed(0.9, 1.1));
  }
  if (p["false_easting_m"]) {
    f->false_easting_m =
        check.Number(p["false_easting_m"], where + ".false_easting_m");
  }
  if (p["false_northing_m"]) {
    f->false_northing_m =
        check.Number(p["false_northing_m"], where + ".false_northing_m");
  }
}

// What the declared frame asks of one station (ReadFrame).
void CheckStationAgainstFrame(const YamlCheck& check, const FrameSpec& f,
                              const StationSpec& s) {
  const bool grid = f.type == FrameSpec::Type::kGrid;
  if (f.type != FrameSpec::Type::kNone && !s.position) {
    check.FailAtLine(s.yaml_line,
                     "station " + s.name + ": the declared frame '" +
                         FrameTypeName(f.type) +
                         "' needs the station's position (position: "
                         "{latitude_deg, longitude_deg} or {east_m, "
                         "north_m} or {easting_m, northing_m})");
  }
  if (s.position && s.position->grid && !(grid && f.projection)) {
    check.FailAtLine(s.position->yaml_line,
                     "station " + s.name +
                         ": easting_m/northing_m need a grid frame with a "
                         "projection (frame: {type: grid, projection: "
                         "{utm_zone: Z}})");
  }
  if (s.grid_convergence_gon && !(grid && !f.projection)) {
    check.FailAtLine(s.yaml_line,
                     "station " + s.name +
                         ".grid_convergence_gon: only with frame {type: "
                         "grid} without a projection (a projection gives "
                         "the convergence itself)");
  }
  if (grid && !f.projection && !s.grid_convergence_gon) {
    check.FailAtLine(s.yaml_line, "station " + s.name +
                                      ": frame grid without a projection needs "
                                      "grid_convergence_gon for every station");
  }
  const bool astro = f.type == FrameSpec::Type::kAstronomic;
  if (s.deflection_eta_arcsec.has_value() != astro) {
    check.FailAtLine(s.yaml_line,
                     "station " + s.name +
                         (astro ? ": frame astronomic needs "
                                  "deflection_eta_arcsec for every station"
                                : ".deflection_eta_arcsec: only with frame "
                                  "{type: astronomic}"));
  }
}

// The campaign's `frame` and what it asks of the stations: a declared
// frame needs a position for every station, grid coordinates need a
// projection, grid without one a convergence per station, astronomic an
// eta per station; the per-station keys only with their frame.
void ReadFrame(const YamlCheck& check, const YAML::Node& root, Campaign* c) {
  FrameSpec& f = c->frame;
  const YAML::Node n = root["frame"];
  if (n) {
    check.RequireMap(n, "frame");
    check.CheckKeys(n, "frame", {"type", "projection"});
    f.yaml_line = n.Mark().line + 1;
    const std::string type =
        check.Choice(check.Required(n, "type", "frame"), "frame.type",
                     {"grid", "geodetic", "astronomic"});
    f.type = type == "grid"       ? FrameSpec::Type::kGrid
             : type == "geodetic" ? FrameSpec::Type::kGeodetic
                                  : FrameSpec::Type::kAstronomic;
    if (n["projection"]) {
      if (f.type != FrameSpec::Type::kGrid) {
        check.Fail(n["projection"], "frame.projection: only with type grid");
      }
      ReadProjection(check, n["projection"], &f);
    }
  }
  for (const StationSpec& s : c->stations)
    CheckStationAgainstFrame(check, f, s);
}

// The lines of `resolved` that exclusions skip in set `set_name`.
std::set<int> SkippedLines(const std::vector<PendingExclusion>& pending,
                           const std::string& resolved,
                           const std::string& set_name) {
  std::set<int> lines;
  for (const PendingExclusion& p : pending) {
    if (p.x.kind == ExclusionKind::kReading && !p.x.time_s &&
        p.x.file == Normal(resolved) &&
        (p.x.set.empty() || p.x.set == set_name)) {
      lines.insert(p.x.line);
    }
  }
  return lines;
}

// {file, station, periods}: the GSI entry's keys.
void ReadTpsEntryKeys(const YamlCheck& check, const YAML::Node& t,
                      const std::string& where, TpsFileSpec* f) {
  check.CheckKeys(t, where + ".tps entry", {"file", "station", "periods"});
  if (t["station"])
    f->station = check.String(t["station"], where + ".tps station");
  if (t["periods"]) {
    const YAML::Node p = t["periods"];
    if (!p.IsSequence()) {
      check.Fail(p, where +
                        ".tps periods: a list of 1-based static periods "
                        "expected");
    }
    for (const YAML::Node& k : p) {
      f->periods.push_back(
          check.Integer(k, where + ".tps period", 1, 1000000000));
    }
  }
}

// A GSI file: its station named, its periods one per reading.
void ReadGsiFile(const YamlCheck& check, const YAML::Node& t,
                 const YAML::Node& file_node, const std::string& where,
                 std::set<int> skip_lines, TpsFileSpec* f) {
  f->gsi = true;
  if (f->station.empty()) {
    check.Fail(file_node, where + ": the GSI file '" + f->path_as_written +
                              "' does not name its station; write {file: " +
                              f->path_as_written + ", station: NAME}");
  }
  GsiReadOptions o;
  o.station = f->station;
  o.skip_lines = std::move(skip_lines);
  if (!o.skip_lines.empty() && !f->periods.empty()) {
    check.Fail(t["periods"],
               where + ": " + f->path_as_written +
                   " has both periods and an excluded reading; leave the "
                   "excluded reading's period out of the list");
  }
  f->readings = ReadLeicaGsi(f->path, o);
  if (f->periods.empty()) return;
  if (f->periods.size() != f->readings.size()) {
    check.Fail(t["periods"],
               where + ": periods gives " + std::to_string(f->periods.size()) +
                   " entries but " + f->path_as_written + " holds " +
                   std::to_string(f->readings.size()) +
                   " readings; one 1-based static period per reading "
                   "expected");
  }
  for (size_t k = 0; k < f->readings.size(); ++k)
    f->readings[k].period = f->periods[k];
}

// One entry of a set's tps: a file name or {file, station, periods}; the
// file is read (TPS text or GSI), its stations must be listed.
TpsFileSpec ReadTpsEntry(const YamlCheck& check, const YAML::Node& t,
                         const std::string& where, const Campaign& c,
                         const SetSpec& s,
                         const std::vector<PendingExclusion>& pending) {
  TpsFileSpec f;
  f.yaml_line = t.Mark().line + 1;
  YAML::Node file_node;
  file_node.reset(t);
  if (t.IsMap()) {
    ReadTpsEntryKeys(check, t, where, &f);
    file_node.reset(check.Required(t, "file", where + ".tps entry"));
  } else if (!t.IsScalar()) {
    check.Fail(t, where +
                      ".tps: a file name or {file, station, periods} "
                      "expected");
  }
  f.path_as_written = check.String(file_node, where + ".tps file");
  f.path = ExistingFile(check, file_node, where + ".tps file", c.folder);
  const FileKind kind = DetectFileKind(f.path);
  if (kind == FileKind::kGsi8 || kind == FileKind::kGsi16) {
    ReadGsiFile(check, t, file_node, where,
                SkippedLines(pending, f.path, s.name), &f);
  } else if (kind == FileKind::kTpsText) {
    if (!f.station.empty() || !f.periods.empty()) {
      check.Fail(t, where + ": '" + f.path_as_written +
                        "' is a TPS text file, which names the station and "
                        "time of each reading itself; 'station' and "
                        "'periods' are for GSI files");
    }
    f.readings = ReadTpsText(f.path, SkippedLines(pending, f.path, s.name));
  } else {
    check.Fail(file_node,
               where + ".tps: '" + f.path_as_written + "' is " +
                   (kind == FileKind::kUnknown
                        ? std::string("neither TPS text (lines 'station "
                                      "time_s hz_gon [v_gon [face]]') nor "
                                      "Leica GSI (lines of words like "
                                      "'21.324+0006256123'); see "
                                      "docs/formats.md")
                        : std::string(FileKindName(kind)) +
                              ", not TPS text or Leica GSI"));
  }
  for (const TpsReading& r : f.readings) {
    if (c.FindStation(r.station) == nullptr) {
      std::vector<std::string> names;
      for (const StationSpec& st : c.stations) names.push_back(st.name);
      check.Fail(file_node,
                 where + ": station '" + r.station + "' of " + r.source_file +
                     ":" + std::to_string(r.source_line) +
                     " is not listed under 'stations' (" + Names(names) + ")");
    }
  }
  return f;
}

// One set (not excluded): its log, offset, static intervals and TPS files.
void ReadSetFiles(const YamlCheck& check, const YAML::Node& sn,
                  const Campaign& c,
                  const std::vector<PendingExclusion>& pending, SetSpec* s) {
  const std::string where = "set " + s->name;
  const YAML::Node imu_node = check.Required(sn, "imu", where);
  s->imu_path = ExistingFile(check, imu_node, where + ".imu", c.folder);
  const FileKind imu_kind = DetectFileKind(s->imu_path);
  if (!IsImuLog(imu_kind)) {
    check.Fail(imu_node, where + ".imu: '" + imu_node.Scalar() + "' is " +
                             FileKindName(imu_kind) +
                             ", not a KVH CSV or binary log");
  }
  if (sn["tps_time_offset_s"]) {
    s->tps_time_offset_s =
        check.Number(sn["tps_time_offset_s"], where + ".tps_time_offset_s");
  }
  if (sn["static_intervals"]) {
    const YAML::Node si = sn["static_intervals"];
    if (si.IsScalar() && si.Scalar() == "auto") {
      s->static_intervals_auto = true;
    } else {
      s->static_intervals =
          ReadIntervals(check, si, where + ".static_intervals");
    }
  }
  const YAML::Node tps = check.Required(sn, "tps", where);
  std::vector<YAML::Node> entries;
  if (tps.IsSequence()) {
    for (const YAML::Node& t : tps) entries.push_back(t);
    if (entries.empty())
      check.Fail(tps, where + ".tps: at least one TPS file expected");
  } else {
    entries.push_back(tps);
  }
  for (const YAML::Node& t : entries)
    s->tps.push_back(ReadTpsEntry(check, t, where, c, *s, pending));
}

// sets: the list (checked by the caller, before the exclusions).
void ReadSets(const YamlCheck& check, const YAML::Node& sets,
              const std::vector<PendingExclusion>& pending, Campaign* c) {
  std::set<std::string> set_names;
  for (const YAML::Node& sn : sets) {
    check.RequireMap(sn, "set");
    check.CheckKeys(
        sn, "a set",
        {"name", "imu", "tps", "tps_time_offset_s", "static_intervals"});
    SetSpec s;
    s.yaml_line = sn.Mark().line + 1;
    s.name = check.String(check.Required(sn, "name", "a set"), "set name");
    if (!set_names.insert(s.name).second)
      check.Fail(sn["name"], "set name '" + s.name + "' appears twice");
    for (const PendingExclusion& p : pending)
      if (p.x.kind == ExclusionKind::kSet && p.x.set == s.name)
        s.excluded = true;
    // Excluded: nothing of it is read (its files may be broken).
    if (!s.excluded) ReadSetFiles(check, sn, *c, pending, &s);
    c->sets.push_back(std::move(s));
  }
}

// An exclusion by FILE:LINE: the set whose TPS file it is.
void ResolveExcludedLine(const YamlCheck& check, const Campaign& c,
                         PendingExclusion* p) {
  Exclusion& x = p->x;
  std::vector<const SetSpec*> owners;
  for (const SetSpec& s : c.sets)
    for (const TpsFileSpec& f : s.tps)
      if (Normal(f.path) == x.file && (x.set.empty() || s.name == x.set) &&
          (owners.empty() || owners.back() != &s))
        owners.push_back(&s);
  if (owners.size() > 1) {
    std::vector<std::string> names;
    for (const SetSpec* o : owners) names.push_back(o->name);
    check.Fail(p->node["reading"],
               "exclude reading: '" + x.file_as_written +
                   "' is a TPS file of several sets (" + Names(names) +
                   "); give the set too: {set: NAME, reading: ...}");
  }
  if (owners.empty()) {
    check.Fail(p->node["reading"],
               "exclude reading: '" + x.file_as_written +
                   "' is not a TPS file of " +
                   (x.set.empty() ? std::string("any set") : "set " + x.set) +
                   " (write the file as under the set's tps)");
  }
  x.set = owners.front()->name;
}

// An exclusion by station and time: the one reading it matches.
void ResolveExcludedTime(const YamlCheck& check, const SetSpec& set,
                         PendingExclusion* p) {
  Exclusion& x = p->x;
  std::vector<const TpsReading*> hits;
  for (const TpsFileSpec& f : set.tps)
    for (const TpsReading& r : f.readings)
      if (r.station == x.station && std::isfinite(r.time_s) &&
          std::fabs(r.time_s - *x.time_s) <= kExcludeTimeToleranceS)
        hits.push_back(&r);
  if (hits.size() != 1) {
    check.Fail(
        p->node["time_s"],
        "exclude time_s: " + std::to_string(hits.size()) +
            " readings of station " + x.station + " in set " + x.set +
            " within 0.5 s of this time (the file's own time, before "
            "tps_time_offset_s); exactly one expected" +
            (hits.size() > 1 ? "; give reading: FILE:LINE instead" : ""));
  }
  x.file = hits[0]->source_file;
  x.line = hits[0]->source_line;
  for (const TpsFileSpec& f : set.tps)
    if (f.path == x.file) x.file_as_written = f.path_as_written;
}

// Exclusions, now that sets and files are known.
void ResolveExclusions(const YamlCheck& check,
                       std::vector<PendingExclusion> pending, Campaign* c) {
  for (PendingExclusion& p : pending) {
    Exclusion& x = p.x;
    const SetSpec* set = nullptr;
    if (!x.set.empty()) {
      std::vector<std::string> names;
      for (const SetSpec& s : c->sets) {
        names.push_back(s.name);
        if (s.name == x.set) set = &s;
      }
      if (set == nullptr) {
        check.Fail(p.node["set"], "exclude set: no set '" + x.set +
                                      "' in the campaign (" + Names(names) +
                                      ")");
      }
    }
    if (!x.station.empty() && c->FindStation(x.station) == nullptr) {
      check.Fail(p.node["station"], "exclude station: '" + x.station +
                                        "' is not listed under 'stations'");
    }
    if (set != nullptr && set->excluded && x.kind != ExclusionKind::kSet) {
      check.Fail(p.node, "exclude entry: set " + x.set +
                             " is excluded as a whole already");
    }
    if (x.kind == ExclusionKind::kReading && !x.time_s) {
      ResolveExcludedLine(check, *c, &p);
    } else if (x.kind == ExclusionKind::kReading) {
      ResolveExcludedTime(check, *set, &p);
    }
    c->exclusions.push_back(x);
  }
}

// processing: {method, static_intervals, bias_drift, variance_components};
// nothing else.
void ReadProcessing(const YamlCheck& check, const YAML::Node& root,
                    ProcessingSpec* processing) {
  const YAML::Node p = root["processing"];
  if (!p) return;
  check.RequireMap(p, "processing");
  check.CheckKeys(p, "processing",
                  {"method", "static_intervals", "bias_drift",
                   "variance_components"});
  if (p["method"]) {
    const std::string m = check.Choice(p["method"], "processing.method",
                                       {"euler1d", "euler3d", "batch"});
    processing->method_given = true;
    ParseMethod(m, &processing->method);  // one of the three, checked above
  }
  if (const YAML::Node si = p["static_intervals"]) {
    if (si.IsScalar() && si.Scalar() == "auto") {
      processing->static_intervals_auto = true;
    } else {
      processing->static_intervals =
          ReadIntervals(check, si, "processing.static_intervals");
      processing->static_intervals_auto = false;
    }
  }
  if (p["bias_drift"]) {
    processing->bias_drift =
        check.Choice(p["bias_drift"], "processing.bias_drift",
                     {"auto", "constant", "gauss_markov"});
  }
  if (p["variance_components"]) {
    processing->variance_components =
        check.Bool(p["variance_components"], "processing.variance_components");
  }
}

}  // namespace

std::string Exclusion::Describe() const {
  char buf[64];
  switch (kind) {
    case ExclusionKind::kSet:
      return "set " + set;
    case ExclusionKind::kStation:
      return "set " + set + ", station " + station + " (all its readings)";
    case ExclusionKind::kReading:
      if (time_s && !station.empty()) {
        std::snprintf(buf, sizeof(buf), "%.3f", *time_s);
        return "set " + set + ", station " + station + " at " + buf + " s (" +
               file_as_written + ":" + std::to_string(line) + ")";
      }
      return file_as_written + ":" + std::to_string(line);
    case ExclusionKind::kImuSpan:
      std::snprintf(buf, sizeof(buf), "%.3f .. %.3f", t0_s, t1_s);
      return "set " + set + ", IMU log t = " + buf + " s";
  }
  return "?";
}

const char* FrameTypeName(FrameSpec::Type t) {
  switch (t) {
    case FrameSpec::Type::kNone:
      return "none";
    case FrameSpec::Type::kGrid:
      return "grid";
    case FrameSpec::Type::kGeodetic:
      return "geodetic";
    case FrameSpec::Type::kAstronomic:
      return "astronomic";
  }
  return "?";
}

GeodeticPosition Campaign::site() const {
  GeodeticPosition p;
  p.latitude_rad = DegToRad(latitude_deg);
  p.longitude_rad = DegToRad(longitude_deg);
  p.height_m = height_m;
  return p;
}

ImuReadOptions Campaign::ImuOptions() const {
  ImuReadOptions o;
  o.C_c_sensor = C_c_sensor;
  o.nominal_rate_hz = imu_rate_hz;
  o.rotation_format = rotation_format;
  return o;
}

const StationSpec* Campaign::FindStation(const std::string& name) const {
  for (const StationSpec& s : stations) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

Campaign LoadCampaign(const std::string& path) {
  const YamlCheck check(path);
  const YAML::Node loaded = LoadYamlFile(path, "campaign file");
  const YAML::Node& root = loaded;
  if (!root.IsMap())
    throw InputError(path, 1,
                     "a campaign mapping (name, site, imu, ...) expected");
  Campaign c;
  c.path = path;
  c.folder = fs::path(path).parent_path().string();
  if (c.folder.empty()) c.folder = ".";
  check.CheckKeys(root, "the campaign",
                  {"name", "site", "imu", "tps", "imu_to_gap1_offset_gon",
                   "imu_to_gap1_tilt_mgon", "calibration", "stations", "sets",
                   "processing", "exclude", "frame"});
  c.name = root["name"] ? check.String(root["name"], "name")
                        : fs::path(path).stem().string();
  ReadSite(check, root, &c);
  ReadImu(check, root, &c);
  ReadTpsAndMisalignment(check, root, &c);
  ReadStations(check, root, &c);
  ReadFrame(check, root, &c);
  const YAML::Node sets = check.Required(root, "sets", "the campaign");
  if (!sets.IsSequence() || sets.size() == 0) {
    check.Fail(sets, "sets: a list of sets ({name, imu, tps, ...}) expected");
  }
  std::vector<PendingExclusion> pending;
  if (root["exclude"])
    pending = ReadExclusions(check, root["exclude"], c.folder);
  ReadSets(check, sets, pending, &c);
  ResolveExclusions(check, std::move(pending), &c);
  ReadProcessing(check, root, &c.processing);
  return c;
}

}  // namespace azt
