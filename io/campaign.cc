#include "io/campaign.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>

#include "io/axis_remap.h"
#include "io/errors.h"
#include "io/file_kind.h"
#include "io/leica_gsi.h"
#include "io/tps_text.h"
#include "models/angle.h"

namespace azt {
namespace {

namespace fs = std::filesystem;

// Validation helpers bound to one campaign file: every failure names the
// file and the YAML position of the offending node (yaml-cpp marks are
// 0-based; InputError lines and columns are 1-based).
class Checker {
 public:
  explicit Checker(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const YAML::Node& at,
                         const std::string& message) const {
    const YAML::Mark m = at.Mark();
    if (m.is_null()) throw InputError(file_, 0, message);
    throw InputError(file_, m.line + 1, message, m.column + 1);
  }

  // Every key of map must be in valid; keys must be unique.
  void CheckKeys(const YAML::Node& map, const std::string& where,
                 const std::vector<std::string>& valid,
                 bool allow_others = false) const {
    std::set<std::string> seen;
    std::string previous_key, previous_value;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string key = it->first.Scalar();
      const bool digits =
          !key.empty() && key.find_first_not_of("0123456789") ==
                              std::string::npos;
      if (digits && it->second.IsNull() && !previous_value.empty() &&
          std::find(valid.begin(), valid.end(), key) == valid.end()) {
        Fail(it->first, "a decimal comma? '" + previous_key + ": " +
                            previous_value + "," + key +
                            "' reads as two entries, " + previous_key + ": " +
                            previous_value + " and '" + key +
                            "'; azt reads a decimal point: write " +
                            previous_key + ": " + previous_value + "." + key);
      }
      previous_key = key;
      previous_value.clear();
      if (it->second.IsScalar()) {
        double v = 0.0;
        const std::string& t = it->second.Scalar();
        const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
        if (r.ec == std::errc() && r.ptr == t.data() + t.size()) {
          previous_value = t;
        }
      }
      if (!seen.insert(key).second) {
        Fail(it->first, "key '" + key + "' appears twice in " + where);
      }
      if (!allow_others &&
          std::find(valid.begin(), valid.end(), key) == valid.end()) {
        std::string list;
        for (const std::string& v : valid)
          list += (list.empty() ? "" : ", ") + v;
        Fail(it->first,
             "unknown key '" + key + "' in " + where + "; valid keys: " + list);
      }
    }
  }

  void RequireMap(const YAML::Node& n, const std::string& what) const {
    if (!n.IsMap()) Fail(n, what + ": a mapping {key: value, ...} expected");
  }

  YAML::Node Required(const YAML::Node& map, const std::string& key,
                      const std::string& where) const {
    const YAML::Node n = map[key];
    if (!n) Fail(map, "missing required key '" + key + "' in " + where);
    return n;
  }

  double Number(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) Fail(n, what + ": a number expected");
    const std::string& s = n.Scalar();
    double v = 0.0;
    const char* b = s.data();
    const char* e = b + s.size();
    if (b < e && *b == '+') ++b;
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e || !std::isfinite(v)) {
      Fail(n, what + ": a finite number expected, got '" + s + "'" +
                  DecimalCommaHint(s));
    }
    return v;
  }

  // " (a decimal comma: write 37.12345)" when s is a number with a decimal
  // comma, else "".
  static std::string DecimalCommaHint(const std::string& s) {
    const size_t comma = s.find(',');
    if (comma == std::string::npos) return "";
    std::string dotted = s;
    dotted[comma] = '.';
    double v = 0.0;
    const auto r =
        std::from_chars(dotted.data(), dotted.data() + dotted.size(), v);
    if (r.ec != std::errc() || r.ptr != dotted.data() + dotted.size()) {
      return "";
    }
    return " (a decimal comma: azt reads a decimal point, write " + dotted +
           ")";
  }

  double NumberIn(const YAML::Node& n, const std::string& what, double lo,
                  double hi, bool lo_open, bool hi_open,
                  const std::string& range) const {
    const double v = Number(n, what);
    const bool ok =
        (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (!ok)
      Fail(n, what + ": a value in " + range + " expected, got " + n.Scalar());
    return v;
  }

  std::string String(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar() || n.Scalar().empty())
      Fail(n, what + ": a non-empty string expected");
    return n.Scalar();
  }

  // A number, or the word 'estimate' (nullopt).
  std::optional<double> NumberOrEstimate(const YAML::Node& n,
                                         const std::string& what) const {
    if (n.IsScalar() && n.Scalar() == "estimate") return std::nullopt;
    if (!n.IsScalar()) Fail(n, what + ": a number or 'estimate' expected");
    const std::string& s = n.Scalar();
    double v = 0.0;
    const char* b = s.data();
    const char* e = b + s.size();
    if (b < e && *b == '+') ++b;
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e || !std::isfinite(v)) {
      Fail(n, what + ": a number or 'estimate' expected, got '" + s + "'" +
                  DecimalCommaHint(s));
    }
    return v;
  }

  std::vector<StaticInterval> Intervals(const YAML::Node& n,
                                        const std::string& what) const {
    if (!n.IsSequence())
      Fail(n, what + ": 'auto' or a list of [t0_s, t1_s] expected");
    std::vector<StaticInterval> out;
    for (const YAML::Node& i : n) {
      if (!i.IsSequence() || i.size() != 2)
        Fail(i, what + ": [t0_s, t1_s] expected");
      StaticInterval s{Number(i[0], what + " t0_s"),
                       Number(i[1], what + " t1_s")};
      if (!(s.t1_s > s.t0_s)) Fail(i, what + ": t1_s must be after t0_s");
      if (!out.empty() && !(s.t0_s >= out.back().t1_s)) {
        Fail(i,
             what + ": intervals must be in time order and must not overlap");
      }
      out.push_back(s);
    }
    if (out.empty())
      Fail(n, what + ": at least one interval expected (or 'auto')");
    return out;
  }

  // Path relative to the campaign's folder; must exist as a regular file.
  std::string ExistingFile(const YAML::Node& n, const std::string& what,
                           const std::string& folder) const {
    const std::string written = String(n, what);
    const fs::path p = fs::path(written).is_absolute()
                           ? fs::path(written)
                           : fs::path(folder) / written;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
      Fail(n, what + ": file '" + written + "' does not exist (looked for " +
                  p.string() + "; paths are relative to the campaign file)");
    }
    return p.string();
  }

 private:
  std::string file_;
};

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

// An `exclude` entry as read, before the sets are known.
struct PendingExclusion {
  Exclusion x;
  YAML::Node node;
};

std::vector<PendingExclusion> ReadExclusions(const YAML::Node& list,
                                             const Checker& check,
                                             const std::string& folder) {
  std::vector<PendingExclusion> out;
  if (!list.IsSequence()) {
    check.Fail(list,
               "exclude: a list of {set, station, reading, time_s, "
               "imu_time_s, reason} entries expected");
  }
  for (const YAML::Node& n : list) {
    check.RequireMap(n, "exclude entry");
    check.CheckKeys(n, "an exclude entry",
                    {"set", "station", "reading", "time_s", "imu_time_s",
                     "reason"});
    PendingExclusion p;
    p.node.reset(n);
    Exclusion& x = p.x;
    x.yaml_line = n.Mark().line + 1;
    x.reason = check.String(check.Required(n, "reason", "an exclude entry"),
                            "exclude reason");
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
      if (!x.station.empty()) {
        check.Fail(n["station"],
                   "exclude entry: a reading by FILE:LINE needs no station");
      }
      x.kind = ExclusionKind::kReading;
      x.file_as_written = r.substr(0, colon);
      x.file = Normal(fs::path(x.file_as_written).is_absolute()
                          ? x.file_as_written
                          : (fs::path(folder) / x.file_as_written).string());
      x.line = line;
    } else if (has_time) {
      if (x.set.empty() || x.station.empty()) {
        check.Fail(n, "exclude entry: a reading by time_s needs set and "
                      "station");
      }
      const YAML::Node t = n["time_s"];
      double v = 0.0;
      if (t.IsScalar() && ParseClockTime(t.Scalar(), &v)) {
        x.time_s = v;
      } else {
        x.time_s = check.Number(t, "exclude time_s (seconds, or hh:mm:ss)");
      }
      x.kind = ExclusionKind::kReading;
    } else if (has_span) {
      if (x.set.empty()) {
        check.Fail(n, "exclude entry: a log span imu_time_s needs the set");
      }
      if (!x.station.empty()) {
        check.Fail(n["station"],
                   "exclude entry: a log span concerns the whole log; give "
                   "no station");
      }
      const YAML::Node span = n["imu_time_s"];
      if (!span.IsSequence() || span.size() != 2) {
        check.Fail(span, "exclude imu_time_s: [t0_s, t1_s] expected");
      }
      x.t0_s = check.Number(span[0], "exclude imu_time_s t0_s");
      x.t1_s = check.Number(span[1], "exclude imu_time_s t1_s");
      if (!(x.t1_s > x.t0_s)) {
        check.Fail(span, "exclude imu_time_s: t1_s must be after t0_s");
      }
      x.kind = ExclusionKind::kImuSpan;
    } else if (!x.station.empty()) {
      if (x.set.empty()) {
        check.Fail(n, "exclude entry: a station's readings are excluded per "
                      "set; give the set");
      }
      x.kind = ExclusionKind::kStation;
    } else {
      if (x.set.empty()) {
        check.Fail(n, "exclude entry: set, reading (FILE:LINE) expected");
      }
      x.kind = ExclusionKind::kSet;
    }
    out.push_back(p);
  }
  return out;
}

bool IsImuLog(FileKind k) {
  return k == FileKind::kKvhCsv || k == FileKind::kKvhBinaryA ||
         k == FileKind::kKvhBinaryB;
}


// position: {easting_m, northing_m, height_m}: grid coordinates in the
// frame's projection (ReadFrame checks that there is one).
void ReadGridPosition(const Checker& check, const YAML::Node& pn,
                      const std::string& what, double site_height_m,
                      StationPositionSpec* pos) {
  for (const char* k : {"east_m", "north_m", "up_m"}) {
    if (pn[k]) check.Fail(pn[k], what + "." + k + ": not with easting_m");
  }
  pos->easting_m =
      check.NumberIn(check.Required(pn, "easting_m", what), what + ".easting_m",
                     -1e8, 1e8, false, false, "[-1e8, 1e8] m");
  pos->northing_m = check.NumberIn(check.Required(pn, "northing_m", what),
                                   what + ".northing_m", -1e8, 1e8, false,
                                   false, "[-1e8, 1e8] m");
  pos->height_m = site_height_m;
  if (pn["height_m"]) {
    pos->height_m = check.NumberIn(pn["height_m"], what + ".height_m", -12000,
                                   12000, false, false, "[-12000, 12000] m");
  }
}

// A station's grid_convergence_gon and deflection_eta_arcsec (ReadFrame
// checks that the frame asks for them).
void ReadStationFrameKeys(const Checker& check, const YAML::Node& v,
                          StationSpec* s) {
  if (v["grid_convergence_gon"]) {
    s->grid_convergence_gon =
        check.NumberIn(v["grid_convergence_gon"],
                       s->name + ".grid_convergence_gon", -10, 10, false,
                       false, "[-10, 10] gon");
  }
  if (v["deflection_eta_arcsec"]) {
    s->deflection_eta_arcsec =
        check.NumberIn(v["deflection_eta_arcsec"],
                       s->name + ".deflection_eta_arcsec", -300, 300, false,
                       false, "[-300, 300] arc seconds");
  }
}

void ReadProjection(const Checker& check, const YAML::Node& p,
                    FrameSpec* f) {
  check.RequireMap(p, "frame.projection");
  check.CheckKeys(p, "frame.projection",
                  {"utm_zone", "hemisphere", "central_meridian_deg", "scale",
                   "false_easting_m", "false_northing_m"});
  f->projection = true;
  if (p["utm_zone"]) {
    for (const char* k : {"central_meridian_deg", "scale", "false_easting_m",
                          "false_northing_m"}) {
      if (p[k]) {
        check.Fail(p[k], std::string("frame.projection.") + k +
                             ": not with utm_zone (UTM fixes it)");
      }
    }
    const double z = check.NumberIn(p["utm_zone"], "frame.projection.utm_zone",
                                    1, 60, false, false, "[1, 60]");
    if (z != std::floor(z)) {
      check.Fail(p["utm_zone"], "frame.projection.utm_zone: an integer 1..60");
    }
    f->utm_zone = static_cast<int>(z);
    f->central_meridian_deg = 6.0 * f->utm_zone - 183.0;
    f->scale = 0.9996;
    f->false_easting_m = 500000.0;
    if (p["hemisphere"]) {
      const std::string h =
          check.String(p["hemisphere"], "frame.projection.hemisphere");
      if (h != "north" && h != "south") {
        check.Fail(p["hemisphere"],
                   "frame.projection.hemisphere: north or south expected");
      }
      f->south = h == "south";
    }
    f->false_northing_m = f->south ? 10000000.0 : 0.0;
    return;
  }
  if (p["hemisphere"]) {
    check.Fail(p["hemisphere"], "frame.projection.hemisphere: only with "
                                "utm_zone");
  }
  f->central_meridian_deg =
      check.NumberIn(check.Required(p, "central_meridian_deg",
                                    "frame.projection (or give utm_zone)"),
                     "frame.projection.central_meridian_deg", -180, 360, false,
                     false, "[-180, 360]");
  if (p["scale"]) {
    f->scale = check.NumberIn(p["scale"], "frame.projection.scale", 0.9, 1.1,
                              false, false, "[0.9, 1.1]");
  }
  if (p["false_easting_m"]) {
    f->false_easting_m =
        check.Number(p["false_easting_m"], "frame.projection.false_easting_m");
  }
  if (p["false_northing_m"]) {
    f->false_northing_m = check.Number(p["false_northing_m"],
                                       "frame.projection.false_northing_m");
  }
}

// The campaign's `frame` and what it asks of the stations: a declared
// frame needs a position for every station, grid coordinates need a
// projection, grid without one a convergence per station, astronomic an
// eta per station; the per-station keys only with their frame.
void ReadFrame(const Checker& check, const YAML::Node& root, Campaign* c) {
  FrameSpec& f = c->frame;
  const YAML::Node n = root["frame"];
  if (n) {
    check.RequireMap(n, "frame");
    check.CheckKeys(n, "frame", {"type", "projection"});
    f.yaml_line = n.Mark().line + 1;
    const YAML::Node t = check.Required(n, "type", "frame");
    const std::string type = check.String(t, "frame.type");
    if (type == "grid") {
      f.type = FrameSpec::Type::kGrid;
    } else if (type == "geodetic") {
      f.type = FrameSpec::Type::kGeodetic;
    } else if (type == "astronomic") {
      f.type = FrameSpec::Type::kAstronomic;
    } else {
      check.Fail(t, "frame.type: grid, geodetic or astronomic expected, got '" +
                        type + "'");
    }
    if (n["projection"]) {
      if (f.type != FrameSpec::Type::kGrid) {
        check.Fail(n["projection"], "frame.projection: only with type grid");
      }
      ReadProjection(check, n["projection"], &f);
    }
  }
  const bool grid = f.type == FrameSpec::Type::kGrid;
  for (const StationSpec& s : c->stations) {
    const std::string at = c->path;
    if (f.type != FrameSpec::Type::kNone && !s.position) {
      throw InputError(at, s.yaml_line,
                       "station " + s.name + ": the declared frame '" +
                           FrameTypeName(f.type) +
                           "' needs the station's position (position: "
                           "{latitude_deg, longitude_deg} or {east_m, "
                           "north_m} or {easting_m, northing_m})");
    }
    if (s.position && s.position->grid && !(grid && f.projection)) {
      throw InputError(at, s.position->yaml_line,
                       "station " + s.name +
                           ": easting_m/northing_m need a grid frame with a "
                           "projection (frame: {type: grid, projection: "
                           "{utm_zone: Z}})");
    }
    if (s.grid_convergence_gon && !(grid && !f.projection)) {
      throw InputError(at, s.yaml_line,
                       "station " + s.name +
                           ".grid_convergence_gon: only with frame {type: "
                           "grid} without a projection (a projection gives "
                           "the convergence itself)");
    }
    if (grid && !f.projection && !s.grid_convergence_gon) {
      throw InputError(at, s.yaml_line,
                       "station " + s.name +
                           ": frame grid without a projection needs "
                           "grid_convergence_gon for every station");
    }
    const bool astro = f.type == FrameSpec::Type::kAstronomic;
    if (s.deflection_eta_arcsec.has_value() != astro) {
      throw InputError(at, s.yaml_line,
                       "station " + s.name +
                           (astro ? ": frame astronomic needs "
                                    "deflection_eta_arcsec for every station"
                                  : ".deflection_eta_arcsec: only with "
                                    "frame {type: astronomic}"));
    }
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
        return "set " + set + ", station " + station + " at " + buf +
               " s (" + file_as_written + ":" + std::to_string(line) + ")";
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

const char* ProcessingMethodName(ProcessingMethod m) {
  switch (m) {
    case ProcessingMethod::kEuler1d:
      return "euler1d";
    case ProcessingMethod::kEuler3d:
      return "euler3d";
    case ProcessingMethod::kBatch:
      return "batch";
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
  Checker check(path);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw InputError(path, 0, "campaign file does not exist");
  YAML::Node loaded;
  try {
    loaded.reset(YAML::LoadFile(path));
  } catch (const YAML::ParserException& e) {
    throw InputError(path, e.mark.line + 1, "YAML syntax error: " + e.msg,
                     e.mark.column + 1);
  } catch (const YAML::Exception& e) {
    throw InputError(path, 0, std::string("cannot read YAML: ") + e.what());
  }
  // Read through a const node: yaml-cpp's non-const operator[] would add
  // keys, and Node assignment would rewrite the tree.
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

  const YAML::Node site = check.Required(root, "site", "the campaign");
  check.RequireMap(site, "site");
  check.CheckKeys(site, "site", {"latitude_deg", "longitude_deg", "height_m"});
  c.latitude_deg =
      check.NumberIn(check.Required(site, "latitude_deg", "site"),
                     "site.latitude_deg", -90, 90, false, false, "[-90, 90]");
  c.longitude_deg = check.NumberIn(
      check.Required(site, "longitude_deg", "site"), "site.longitude_deg", -180,
      360, false, false, "[-180, 360]");
  if (site["height_m"]) {
    c.height_m = check.NumberIn(site["height_m"], "site.height_m", -12000,
                                12000, false, false, "[-12000, 12000] m");
  }

  const YAML::Node imu = check.Required(root, "imu", "the campaign");
  check.RequireMap(imu, "imu");
  check.CheckKeys(imu, "imu",
                  {"arw_deg_per_h_per_sqrt_hz", "bias_instability_deg_per_h",
                   "bias_correlation_time_s", "bias_offset_deg_per_h",
                   "accel_noise_mg_per_sqrt_hz", "accel_bias_mg",
                   "gyro_scale_ppm", "rate_hz", "rotation_format", "axes"});
  const double inf = std::numeric_limits<double>::infinity();
  c.imu.arw_deg_per_h_per_sqrt_hz = check.NumberIn(
      check.Required(imu, "arw_deg_per_h_per_sqrt_hz", "imu"),
      "imu.arw_deg_per_h_per_sqrt_hz", 0, inf, true, true, "(0, inf)");
  c.imu.bias_instability_deg_per_h = check.NumberIn(
      check.Required(imu, "bias_instability_deg_per_h", "imu"),
      "imu.bias_instability_deg_per_h", 0, inf, false, true, "[0, inf)");
  const struct {
    const char* key;
    double* value;
  } optional_nonnegative[] = {
      {"bias_correlation_time_s", &c.imu.bias_correlation_time_s},
      {"bias_offset_deg_per_h", &c.imu.bias_offset_deg_per_h},
      {"accel_noise_mg_per_sqrt_hz", &c.imu.accel_noise_mg_per_sqrt_hz},
      {"accel_bias_mg", &c.imu.accel_bias_mg},
      {"gyro_scale_ppm", &c.imu.gyro_scale_ppm},
  };
  for (const auto& o : optional_nonnegative) {
    if (imu[o.key]) {
      *o.value = check.NumberIn(imu[o.key], std::string("imu.") + o.key, 0, inf,
                                false, true, "[0, inf)");
    }
  }
  if (imu["rate_hz"]) {
    c.imu_rate_hz = check.NumberIn(imu["rate_hz"], "imu.rate_hz", 0, inf, true,
                                   true, "(0, inf) Hz");
  }
  if (imu["rotation_format"]) {
    const std::string f =
        check.String(imu["rotation_format"], "imu.rotation_format");
    if (f == "rate") {
      c.rotation_format = RotationFormat::kRate;
    } else if (f == "delta") {
      c.rotation_format = RotationFormat::kDelta;
    } else {
      check.Fail(
          imu["rotation_format"],
          "imu.rotation_format: 'rate' or 'delta' expected, got '" + f + "'");
    }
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
    if (!ParseAxisRemap(names, &c.C_c_sensor, &error)) check.Fail(axes, error);
  }

  if (root["tps"]) {
    const YAML::Node tps = root["tps"];
    check.RequireMap(tps, "tps");
    check.CheckKeys(tps, "tps", {"ac_sigma_mgon"});
    if (tps["ac_sigma_mgon"]) {
      c.ac_sigma_mgon =
          check.NumberIn(tps["ac_sigma_mgon"], "tps.ac_sigma_mgon", 0, inf,
                         true, true, "(0, inf) mgon");
    }
  }
  if (root["imu_to_gap1_offset_gon"] || !root["calibration"]) {
    c.imu_to_gap1_offset_gon = check.NumberOrEstimate(
        check.Required(root, "imu_to_gap1_offset_gon", "the campaign"),
        "imu_to_gap1_offset_gon");
    c.imu_to_gap1_offset_given = true;
  }
  c.imu_to_gap1_tilt_mgon = 0.0;
  if (root["imu_to_gap1_tilt_mgon"]) {
    c.imu_to_gap1_tilt_given = true;
    c.imu_to_gap1_tilt_mgon = check.NumberOrEstimate(
        root["imu_to_gap1_tilt_mgon"], "imu_to_gap1_tilt_mgon");
  }
  if (root["calibration"]) {
    c.calibration_path =
        check.ExistingFile(root["calibration"], "calibration", c.folder);
    c.calibration_line = root["calibration"].Mark().line + 1;
  }

  const YAML::Node stations = check.Required(root, "stations", "the campaign");
  if (!stations.IsMap() || stations.size() == 0) {
    check.Fail(stations,
               "stations: a mapping of station names to {orientation_gon, "
               "sigma_mgon} expected");
  }
  check.CheckKeys(stations, "stations", {}, /*allow_others=*/true);
  for (auto it = stations.begin(); it != stations.end(); ++it) {
    StationSpec s;
    s.name = check.String(it->first, "station name");
    s.yaml_line = it->first.Mark().line + 1;
    const YAML::Node v = it->second;
    if (!v.IsNull()) {
      check.RequireMap(v, "station " + s.name);
      check.CheckKeys(v, "station " + s.name,
                      {"orientation_gon", "sigma_mgon", "reference",
                       "position", "grid_convergence_gon",
                       "deflection_eta_arcsec"});
      ReadStationFrameKeys(check, v, &s);
      if (v["position"]) {
        const YAML::Node pn = v["position"];
        const std::string what = s.name + ".position";
        check.RequireMap(pn, what);
        check.CheckKeys(pn, what,
                        {"latitude_deg", "longitude_deg", "height_m",
                         "east_m", "north_m", "up_m", "easting_m",
                         "northing_m"});
        StationPositionSpec pos;
        pos.yaml_line = pn.Mark().line + 1;
        const bool geodetic = pn["latitude_deg"] || pn["longitude_deg"];
        const bool enu = pn["east_m"] || pn["north_m"] || pn["up_m"];
        const bool grid = pn["easting_m"] || pn["northing_m"];
        if (int(geodetic) + int(enu) + int(grid) != 1) {
          check.Fail(pn, what +
                             ": either {latitude_deg, longitude_deg, "
                             "height_m} or local offsets from the site "
                             "{east_m, north_m, up_m}, or grid coordinates "
                             "{easting_m, northing_m, height_m} in the "
                             "frame's projection expected");
        }
        pos.geodetic = geodetic;
        pos.grid = grid;
        if (grid) {
          ReadGridPosition(check, pn, what, c.height_m, &pos);
        } else if (geodetic) {
          pos.latitude_deg = check.NumberIn(
              check.Required(pn, "latitude_deg", what), what + ".latitude_deg",
              -90, 90, false, false, "[-90, 90]");
          pos.longitude_deg = check.NumberIn(
              check.Required(pn, "longitude_deg", what),
              what + ".longitude_deg", -180, 360, false, false, "[-180, 360]");
          pos.height_m = c.height_m;
          if (pn["height_m"]) {
            pos.height_m =
                check.NumberIn(pn["height_m"], what + ".height_m", -12000,
                               12000, false, false, "[-12000, 12000] m");
          }
        } else {
          if (pn["height_m"]) {
            check.Fail(pn["height_m"],
                       what + ".height_m: with local offsets give up_m");
          }
          // Offsets beyond 100 km are no longer "a station near the site".
          const struct {
            const char* key;
            double* value;
          } offsets[] = {{"east_m", &pos.east_m},
                         {"north_m", &pos.north_m},
                         {"up_m", &pos.up_m}};
          for (const auto& o : offsets) {
            if (pn[o.key]) {
              *o.value = check.NumberIn(pn[o.key], what + "." + o.key, -1e5,
                                        1e5, false, false, "[-1e5, 1e5] m");
            }
          }
        }
        s.position = pos;
      }
      if (v["orientation_gon"]) {
        s.orientation_gon =
            check.NumberIn(v["orientation_gon"], s.name + ".orientation_gon", 0,
                           400, false, true, "[0, 400) gon");
      }
      if (v["sigma_mgon"]) {
        if (!s.orientation_gon) {
          check.Fail(v["sigma_mgon"],
                     s.name +
                         ".sigma_mgon: given without orientation_gon "
                         "(an unknown station has no prior)");
        }
        s.sigma_mgon = check.NumberIn(v["sigma_mgon"], s.name + ".sigma_mgon",
                                      0, inf, false, true, "[0, inf) mgon");
      }
      if (v["reference"]) {
        const YAML::Node r = v["reference"];
        const std::string where = s.name + ".reference";
        if (!r.IsMap()) {
          check.Fail(r, where +
                            ": {target: POINT, hz_gon: READING} expected (the "
                            "Hz reading from " +
                            s.name + " to a network point)");
        }
        check.CheckKeys(r, where, {"target", "hz_gon", "sigma_mgon",
                                   "azimuth_gon", "azimuth_sigma_mgon"});
        StationReference ref;
        ref.yaml_line = r.Mark().line + 1;
        ref.target =
            check.String(check.Required(r, "target", where), where + ".target");
        if (ref.target == s.name) {
          check.Fail(r["target"], where +
                                      ".target: a point other than the "
                                      "station itself expected");
        }
        if (ref.target.find_first_of(" \t\"'<>&,") != std::string::npos) {
          check.Fail(r["target"],
                     where +
                         ".target: a point name without blanks, quotes, "
                         "commas or <>& expected, got '" +
                         ref.target + "'");
        }
        ref.hz_gon = check.NumberIn(check.Required(r, "hz_gon", where),
                                    where + ".hz_gon", 0, 400, false, true,
                                    "[0, 400) gon");
        if (r["sigma_mgon"]) {
          ref.sigma_mgon =
              check.NumberIn(r["sigma_mgon"], where + ".sigma_mgon", 0, inf,
                             false, true, "[0, inf) mgon");
        }
        if (r["azimuth_gon"]) {
          s.reference_azimuth_gon =
              check.NumberIn(r["azimuth_gon"], where + ".azimuth_gon", 0, 400,
                             false, true, "[0, 400) gon");
        }
        if (r["azimuth_sigma_mgon"]) {
          if (!s.reference_azimuth_gon) {
            check.Fail(r["azimuth_sigma_mgon"],
                       where + ".azimuth_sigma_mgon: given without azimuth_gon");
          }
          s.reference_azimuth_sigma_mgon = check.NumberIn(
              r["azimuth_sigma_mgon"], where + ".azimuth_sigma_mgon", 0, inf,
              false, true, "[0, inf) mgon");
        }
        s.reference = ref;
      }
    }
    c.stations.push_back(s);
  }

  ReadFrame(check, root, &c);

  const YAML::Node sets = check.Required(root, "sets", "the campaign");
  if (!sets.IsSequence() || sets.size() == 0) {
    check.Fail(sets, "sets: a list of sets ({name, imu, tps, ...}) expected");
  }
  std::vector<PendingExclusion> pending;
  if (root["exclude"]) pending = ReadExclusions(root["exclude"], check, c.folder);
  auto set_excluded = [&](const std::string& name) {
    for (const PendingExclusion& p : pending)
      if (p.x.kind == ExclusionKind::kSet && p.x.set == name) return true;
    return false;
  };
  auto skip_lines_of = [&](const std::string& resolved,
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
  };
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
    if (set_excluded(s.name)) {
      // Excluded: nothing of it is read (its files may be broken).
      s.excluded = true;
      c.sets.push_back(std::move(s));
      continue;
    }
    const std::string where = "set " + s.name;
    const YAML::Node imu_node = check.Required(sn, "imu", where);
    s.imu_path = check.ExistingFile(imu_node, where + ".imu", c.folder);
    const FileKind imu_kind = DetectFileKind(s.imu_path);
    if (!IsImuLog(imu_kind)) {
      check.Fail(imu_node, where + ".imu: '" + imu_node.Scalar() + "' is " +
                               FileKindName(imu_kind) +
                               ", not a KVH CSV or binary log");
    }
    if (sn["tps_time_offset_s"]) {
      s.tps_time_offset_s =
          check.Number(sn["tps_time_offset_s"], where + ".tps_time_offset_s");
    }
    if (sn["static_intervals"]) {
      const YAML::Node si = sn["static_intervals"];
      if (si.IsScalar() && si.Scalar() == "auto") {
        s.static_intervals_auto = true;
      } else {
        s.static_intervals = check.Intervals(si, where + ".static_intervals");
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
    for (const YAML::Node& t : entries) {
      TpsFileSpec f;
      f.yaml_line = t.Mark().line + 1;
      YAML::Node file_node;
      file_node.reset(t);
      if (t.IsMap()) {
        check.CheckKeys(t, where + ".tps entry",
                        {"file", "station", "periods"});
        file_node.reset(check.Required(t, "file", where + ".tps entry"));
        if (t["station"])
          f.station = check.String(t["station"], where + ".tps station");
        if (t["periods"]) {
          const YAML::Node p = t["periods"];
          if (!p.IsSequence())
            check.Fail(
                p,
                where +
                    ".tps periods: a list of 1-based static periods expected");
          for (const YAML::Node& k : p) {
            const double v = check.NumberIn(k, where + ".tps period", 1, 1e9,
                                            false, false, "1, 2, ...");
            if (v != std::floor(v))
              check.Fail(k, where + ".tps period: an integer expected");
            f.periods.push_back(static_cast<int>(v));
          }
        }
      } else if (!t.IsScalar()) {
        check.Fail(
            t,
            where + ".tps: a file name or {file, station, periods} expected");
      }
      f.path_as_written = check.String(file_node, where + ".tps file");
      f.path = check.ExistingFile(file_node, where + ".tps file", c.folder);
      const FileKind kind = DetectFileKind(f.path);
      if (kind == FileKind::kGsi8 || kind == FileKind::kGsi16) {
        f.gsi = true;
        if (f.station.empty()) {
          check.Fail(file_node,
                     where + ": the GSI file '" + f.path_as_written +
                         "' does not name its station; write {file: " +
                         f.path_as_written + ", station: NAME}");
        }
        GsiReadOptions o;
        o.station = f.station;
        o.skip_lines = skip_lines_of(f.path, s.name);
        if (!o.skip_lines.empty() && !f.periods.empty()) {
          check.Fail(t["periods"],
                     where + ": " + f.path_as_written +
                         " has both periods and an excluded reading; leave "
                         "the excluded reading's period out of the list");
        }
        f.readings = ReadLeicaGsi(f.path, o);
        if (!f.periods.empty()) {
          if (f.periods.size() != f.readings.size()) {
            check.Fail(t["periods"], where + ": periods gives " +
                                         std::to_string(f.periods.size()) +
                                         " entries but " + f.path_as_written +
                                         " holds " +
                                         std::to_string(f.readings.size()) +
                                         " readings; one 1-based static period "
                                         "per reading expected");
          }
          for (size_t k = 0; k < f.readings.size(); ++k)
            f.readings[k].period = f.periods[k];
        }
      } else if (kind == FileKind::kTpsText) {
        if (!f.station.empty() || !f.periods.empty()) {
          check.Fail(
              t,
              where + ": '" + f.path_as_written +
                  "' is a TPS text file, which names the station and time of "
                  "each "
                  "reading itself; 'station' and 'periods' are for GSI files");
        }
        f.readings = ReadTpsText(f.path, skip_lines_of(f.path, s.name));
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
          std::string list;
          for (const StationSpec& st : c.stations)
            list += (list.empty() ? "" : ", ") + st.name;
          check.Fail(file_node,
                     where + ": station '" + r.station + "' of " +
                         r.source_file + ":" + std::to_string(r.source_line) +
                         " is not listed under 'stations' (" + list + ")");
        }
      }
      s.tps.push_back(std::move(f));
    }
    c.sets.push_back(std::move(s));
  }

  // Exclusions, now that sets and files are known.
  for (PendingExclusion& p : pending) {
    Exclusion& x = p.x;
    const SetSpec* set = nullptr;
    if (!x.set.empty()) {
      for (const SetSpec& s : c.sets)
        if (s.name == x.set) set = &s;
      if (set == nullptr) {
        std::string list;
        for (const SetSpec& s : c.sets) list += (list.empty() ? "" : ", ") + s.name;
        check.Fail(p.node["set"], "exclude set: no set '" + x.set +
                                      "' in the campaign (" + list + ")");
      }
    }
    if (!x.station.empty() && c.FindStation(x.station) == nullptr) {
      check.Fail(p.node["station"], "exclude station: '" + x.station +
                                        "' is not listed under 'stations'");
    }
    if (set != nullptr && set->excluded && x.kind != ExclusionKind::kSet) {
      check.Fail(p.node, "exclude entry: set " + x.set +
                             " is excluded as a whole already");
    }
    if (x.kind == ExclusionKind::kReading && !x.time_s) {
      std::vector<const SetSpec*> owners;
      for (const SetSpec& s : c.sets)
        for (const TpsFileSpec& f : s.tps)
          if (Normal(f.path) == x.file && (x.set.empty() || s.name == x.set) &&
              (owners.empty() || owners.back() != &s))
            owners.push_back(&s);
      if (owners.size() > 1) {
        std::string list;
        for (const SetSpec* o : owners)
          list += (list.empty() ? "" : ", ") + o->name;
        check.Fail(p.node["reading"],
                   "exclude reading: '" + x.file_as_written +
                       "' is a TPS file of several sets (" + list +
                       "); give the set too: {set: NAME, reading: ...}");
      }
      const SetSpec* owner = owners.empty() ? nullptr : owners.front();
      if (owner == nullptr) {
        check.Fail(p.node["reading"],
                   "exclude reading: '" + x.file_as_written +
                       "' is not a TPS file of " +
                       (x.set.empty() ? std::string("any set")
                                      : "set " + x.set) +
                       " (write the file as under the set's tps)");
      }
      x.set = owner->name;
    } else if (x.kind == ExclusionKind::kReading) {
      std::vector<const TpsReading*> hits;
      for (const TpsFileSpec& f : set->tps)
        for (const TpsReading& r : f.readings)
          if (r.station == x.station && std::isfinite(r.time_s) &&
              std::fabs(r.time_s - *x.time_s) <= kExcludeTimeToleranceS)
            hits.push_back(&r);
      if (hits.size() != 1) {
        check.Fail(p.node["time_s"],
                   "exclude time_s: " + std::to_string(hits.size()) +
                       " readings of station " + x.station + " in set " +
                       x.set + " within 0.5 s of this time (the file's own "
                       "time, before tps_time_offset_s); exactly one expected" +
                       (hits.size() > 1 ? "; give reading: FILE:LINE instead"
                                        : ""));
      }
      x.file = hits[0]->source_file;
      x.line = hits[0]->source_line;
      for (const TpsFileSpec& f : set->tps)
        if (f.path == x.file) x.file_as_written = f.path_as_written;
    }
    c.exclusions.push_back(x);
  }

  if (root["processing"]) {
    const YAML::Node p = root["processing"];
    check.RequireMap(p, "processing");
    check.CheckKeys(p, "processing", {}, /*allow_others=*/true);
    for (auto it = p.begin(); it != p.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (key == "method") {
        const std::string m = check.String(it->second, "processing.method");
        c.processing.method_given = true;
        if (m == "euler1d") {
          c.processing.method = ProcessingMethod::kEuler1d;
        } else if (m == "euler3d") {
          c.processing.method = ProcessingMethod::kEuler3d;
        } else if (m == "batch") {
          c.processing.method = ProcessingMethod::kBatch;
        } else {
          check.Fail(
              it->second,
              "processing.method: euler1d, euler3d or batch expected, got '" +
                  m + "'");
        }
      } else if (key == "static_intervals") {
        if (it->second.IsScalar() && it->second.Scalar() == "auto") {
          c.processing.static_intervals_auto = true;
        } else {
          c.processing.static_intervals =
              check.Intervals(it->second, "processing.static_intervals");
          c.processing.static_intervals_auto = false;
        }
      } else if (key == "bias_drift") {
        const std::string b = check.String(it->second, "processing.bias_drift");
        if (b != "auto" && b != "constant" && b != "gauss_markov") {
          check.Fail(it->second,
                     "processing.bias_drift: auto, constant or gauss_markov "
                     "expected, got '" + b + "'");
        }
        c.processing.bias_drift = b;
      } else {
        c.processing.extra[key] = it->second;
      }
    }
  }
  return c;
}

}  // namespace azt
